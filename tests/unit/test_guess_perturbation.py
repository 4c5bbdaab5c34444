"""``[guess] perturbation`` / ``seed`` (lvmdo.trajectory.guess.GuessPerturbation): the guess written
into the problem is the computed one times 1 + perturbation N(0, 1), value by value, the fixed launch
state and lift-off time kept; identical with perturbation 0 and reproducible with the seed. (Rejected
values: the ``guess.perturbation`` / ``guess.seed`` rows of tests/study_field_rows.py.)"""
import copy
import sys
from pathlib import Path

import numpy as np
import pytest

from lvmdo.study.loader import validate_study
from lvmdo.trajectory.builder import build_trajectory_problem
from lvmdo.trajectory.guess import apply_guess

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from study_field_rows import _tiny  # noqa: E402 - the small burn / coast / burn study of the field tests

NAMES = ("t_initial", "t_duration", "states:r", "states:v", "states:m", "controls:u")


def _study(perturbation=None, seed=None):
    data = copy.deepcopy(_TINY)
    if perturbation is not None:
        data["guess"] = {"perturbation": perturbation, **({} if seed is None else {"seed": seed})}
    return validate_study(data)


_TINY = _tiny()
for _ph in _TINY["phases"]:
    _ph["segments"] = 10  # ~800 guessed values: enough for the statistics below


@pytest.fixture(scope="module")
def tp():
    return build_trajectory_problem(_study())


def _written(tp, study):
    """Every value the guess writes (times, states and controls at the input nodes), per phase."""
    apply_guess(study, tp)
    return {(n, v): np.array(tp.phase(n).get_val(v)) for n in tp.phase_names for v in NAMES}


def test_zero_perturbation_writes_the_guess_unchanged(tp):
    nominal = _written(tp, _study())
    zero = _written(tp, _study(0.0, seed=5))
    for key in nominal:
        np.testing.assert_array_equal(zero[key], nominal[key], err_msg=str(key))


def test_perturbation_is_relative_noise_of_the_given_amplitude(tp):
    """Each free value is the nominal one times 1 + p z: the relative differences have mean ~0
    and standard deviation ~p (N(0, 1) draws; over ~800 values the sample s.d. is within 2.5 % (one s.d.)
    of p, the tolerance 15 %, 6 s.d.). Kept exactly: the first phase's fixed initial state (launch r, v
    and lift-off mass) and time, a fixed duration (b1, 90 s), and the coast's fixed u; the
    burns' u stays a unit vector."""
    p = 1.0e-3
    nominal = _written(tp, _study())
    noisy = _written(tp, _study(p, seed=11))
    rel = []
    for (name, var), x0 in nominal.items():
        x1 = noisy[name, var]
        fixed = var == "t_initial" and name == "b1" or var == "t_duration" and name == "b1" or \
            var == "controls:u" and name == "c"
        if fixed:
            np.testing.assert_array_equal(x1, x0, err_msg=f"{name} {var}")
            continue
        if var.startswith("states:") and name == "b1":  # the launch state (Eqs 4.27-4.28)
            np.testing.assert_array_equal(x1[0], x0[0], err_msg=f"{name} {var}")
            x0, x1 = x0[1:], x1[1:]
        if var == "controls:u":
            np.testing.assert_allclose(np.linalg.norm(x1, axis=1), 1.0, rtol=1e-12)
        nz = x0 != 0.0
        np.testing.assert_array_equal(x1[~nz], 0.0)  # relative noise keeps an exact zero
        rel.append((x1[nz] / x0[nz] - 1.0).ravel())
    rel = np.concatenate(rel)
    assert rel.size > 700
    # the u components are re-normalised: their relative change is not exactly p z, but of the same size
    assert np.std(rel) == pytest.approx(p, rel=0.15)
    assert abs(np.mean(rel)) < 5.0 * p / np.sqrt(rel.size)
    assert np.max(np.abs(rel)) < 6.0 * p  # ~800 normal draws stay within 6 s.d.


def test_the_seed_reproduces_the_start(tp):
    a = _written(tp, _study(1.0e-3, seed=2))
    b = _written(tp, _study(1.0e-3, seed=2))
    c = _written(tp, _study(1.0e-3, seed=3))
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=str(key))
    assert any(not np.array_equal(a[key], c[key]) for key in a)
