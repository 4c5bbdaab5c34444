"""Real missions (thesis Sec 4.3-4.4): the automatic guess and the pipeline in the default run,
full solves behind ``-m validation`` (run: pytest -m validation tests/test_missions.py)."""
import math
from pathlib import Path

import numpy as np
import pytest

from lvmdo.constants import R_EQUATOR
from lvmdo.study.loader import apply_overrides, read_study_dict, validate_study

ROOT = Path(__file__).resolve().parents[1]


def _study(name, *overrides):
    return validate_study(apply_overrides(read_study_dict(ROOT / "studies" / f"{name}.toml"), list(overrides)))


def test_leto_guess_respects_alpha_limits():
    """The guided-ascent guess (no NLP): thesis phase timeline, and α / qα inside the limits of
    Eqs 4.81-4.82 in the atmospheric phases (10 % inside, by construction of the steering)."""
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.dynamics import density_function, relative_velocity
    from lvmdo.trajectory.guess import guided_ascent

    st = _study("vega_leto")
    tp = build_trajectory_problem(st)
    hist = guided_ascent(st, tp)
    assert [round(h.t[-1] - h.t[0], 6) for h in hist[:2]] == [106.7, 76.0]  # Table 4.7 fixed phases
    density = density_function(st.environment, st.launch)
    for h in hist[:2]:
        for r, v, u in zip(h.r[1:], h.v[1:], h.u[1:]):
            vr = relative_velocity(r, v)
            speed = np.linalg.norm(vr)
            if speed < 1.0:
                continue
            alpha = math.acos(np.clip(u @ vr / speed, -1, 1))
            q = 0.5 * density(np.linalg.norm(r) - R_EQUATOR) * speed**2
            assert alpha <= math.radians(5) * (1 + 1e-6) + 0.05  # 5 deg (Eq 4.81); u held over a 2 s step
            assert q * alpha <= 60e3 * math.pi / 180 * 1.5  # 60 kPa deg (Eq 4.82), same step allowance


def test_leto_pipeline_summary_contract(tmp_path):
    """A few IPOPT iterations through solve(): status not_converged, budget, impacts, payload."""
    from lvmdo.approaches.trajectory_study import solve

    st = _study("vega_leto", "driver.max_iter=3")
    res = solve(st, tmp_path)
    s = res.summary
    assert res.status == "not_converged"
    assert s["nlp"]["iterations"] == 3
    b = s["budget"]
    assert b["m_load"] == 577.0 and b["m_unusable"] == pytest.approx(28.85)  # Table 4.9: 5 % of 577 kg
    # corrections + deorbit + unusable + available = load (Eq 4.91 bookkeeping)
    assert b["m_corrections"] + b["m_deorbit"] + b["m_unusable"] + b["m_available"] == pytest.approx(577.0)
    assert [p["stage"] for p in s["impact_points"]] == ["P80", "Z23", "Z9"]
    assert s["glom"] == pytest.approx(s["payload_mass"] + res.data["problem"].plan.vehicle_mass)


@pytest.mark.validation
def test_vega_leto_payload(tmp_path):
    """Thesis Sec 4.3.4: 2086 kg with path constraints, AVUM 624.6 s, coast 39.6 s (±3 % goal).

    Measured (lvmdo, 1000 iterations, ~3.3 min): 2055.6 kg (−1.5 %), AVUM 616.6 s (−1.3 %),
    coast 46.6 s (+18 %: the coast ends where the heat flux reaches 1135 W/m², which depends on
    the generic C_D tables and constructed thrust curves). IPOPT reaches primal feasibility
    but not its dual tolerance, so the status is not_converged; asserted: feasibility and the
    thesis payload / burn within 3 %.
    """
    from lvmdo.approaches.trajectory_study import solve

    st = _study("vega_leto", "driver.max_iter=1000")
    s = solve(st, tmp_path).summary
    assert s["nlp"]["max_violation"] < 1e-3
    assert s["payload_mass"] == pytest.approx(2086.0, rel=0.03)
    avum = s["phases"][-1]
    assert avum["tf"] - avum["t0"] == pytest.approx(624.6, rel=0.03)
    assert s["budget"]["margin"] > -1e-3


@pytest.mark.validation
@pytest.mark.xfail(reason="Taurus SSO does not converge yet: IPOPT stalls with the q·alpha path "
                   "constraint violated in the Castor 120 phase (unconstrained: 700 kg, thesis 787 kg)",
                   strict=False)
def test_taurus_sso_payload(tmp_path):
    """Thesis Sec 4.4.3: 787 kg, suborbital coast 392 s (±3 % goal on payload)."""
    from lvmdo.approaches.trajectory_study import solve

    s = solve(_study("taurus_sso", "driver.max_iter=1000"), tmp_path).summary
    assert s["status"] in ("optimal", "acceptable")
    assert s["payload_mass"] == pytest.approx(787.0, rel=0.03)
    coast = s["phases"][3]
    assert coast["tf"] - coast["t0"] == pytest.approx(392.0, rel=0.1)
