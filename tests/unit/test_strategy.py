"""[solve] strategy (lvmdo.trajectory.strategy): the relaxed study and the solution hand-over,
without NLP solves (the full two-step solve of Vega LETO is behind -m validation in
tests/validation/test_missions_validation.py)."""
from pathlib import Path

import numpy as np
import pytest

from lvmdo.catalog import read_study_dict
from lvmdo.study.loader import apply_overrides, validate_study

ROOT = Path(__file__).resolve().parents[2]


def _study(*overrides):
    data = read_study_dict(ROOT / "studies" / "vega_leto.toml")
    return validate_study(apply_overrides(data, list(overrides)))


def test_relaxed_study_drops_only_phase_path_constraints():
    from lvmdo.trajectory.strategy import relaxed_study

    st = _study("solve.strategy=relax_then_constrain")
    assert st.solve.strategy == "relax_then_constrain"
    rel = relaxed_study(st)
    assert all(ph.constraints.alpha_max is None and ph.constraints.q_alpha_max is None for ph in rel.phases)
    assert st.phases[0].constraints.alpha_max == pytest.approx(np.radians(5.0))  # original untouched
    # the fairing heat-flux limit (Eq 4.80), target and objective stay
    assert rel.vehicle.fairing_heat_flux_max == st.vehicle.fairing_heat_flux_max == pytest.approx(1135.0)
    assert rel.target == st.target and rel.objective == st.objective


def test_copy_design_values_hands_the_solution_over():
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import apply_guess
    from lvmdo.trajectory.strategy import copy_design_values, relaxed_study

    st = _study()
    a = build_trajectory_problem(relaxed_study(st))
    b = build_trajectory_problem(st)
    for tp in (a, b):
        tp.prob.final_setup()
    apply_guess(st, a, kind="linear")
    apply_guess(st, b, kind="guided_ascent")
    a.prob.set_val("payload.m_payload", 1234.5, units="kg")
    assert copy_design_values(a.prob, b.prob) == len(a.prob.driver._designvars)
    assert b.prob.get_val("payload.m_payload", units="kg")[0] == pytest.approx(1234.5)
    for name in ("traj.phases.p80.states:r", "traj.phases.avum.controls:u", "traj.phases.avum.t_duration"):
        assert np.array_equal(a.prob.get_val(name), b.prob.get_val(name))
    cons = " ".join(b.prob.model.get_constraints())
    assert "alpha_proj" in cons and "alpha_proj" not in " ".join(a.prob.model.get_constraints())


def test_unknown_strategy_rejected():
    from lvmdo.study.loader import StudyError

    with pytest.raises(StudyError):
        _study("solve.strategy=transfer_orbit_first")
