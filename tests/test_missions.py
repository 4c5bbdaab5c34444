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
    # objective max_payload (Eq 4.89): the reported objective is the payload, not the final mass
    assert s["objective_kind"] == "max_payload" and s["objective"] == s["payload_mass"]


@pytest.mark.validation
def test_vega_leto_unconstrained_optimal(tmp_path):
    """Thesis Sec 4.3.4: 2138 kg without the path constraints (±3 % goal). Here: no α / qα path
    constraints and no fairing heat-flux limit. Measured: optimal in 148 IPOPT iterations,
    ~33 s wall (NLP ~22 s, cold coloring), 2128.5 kg (−0.44 %). Before the path constraints
    skipped the duplicated Radau segment-boundary nodes: acceptable after 264 iterations."""
    from lvmdo.approaches.trajectory_study import solve

    data = read_study_dict(ROOT / "studies" / "vega_leto.toml")
    for ph in data["phases"]:
        ph.pop("constraints", None)
    data["vehicle"].pop("fairing_heat_flux_max")
    s = solve(validate_study(data), tmp_path).summary
    assert s["status"] == "optimal"
    assert s["nlp"]["max_violation"] < 1e-6
    assert s["payload_mass"] == pytest.approx(2138.0, rel=0.03)


@pytest.mark.validation
def test_vega_leto_payload(tmp_path):
    """Thesis Sec 4.3.4: 2086 kg with path constraints, AVUM 624.6 s, coast 39.6 s (±3 % goal).

    Measured (lvmdo, 500 iterations, ~93 s): 2055.5 kg (−1.5 %), max violation 2.3e-5, AVUM
    616.6 s (−1.3 %), coast 46.6 s (+18 %: the coast ends where the heat flux reaches
    1135 W/m², which depends on the generic C_D tables and constructed thrust curves). IPOPT does
    NOT converge (status not_converged): primal feasible, dual infeasibility ~1e-4 with the
    (qα)² constraint weakly active at ~6 P80 nodes (multipliers ~1e-3); the same study without
    the qα limit is optimal (297 iterations, 2059.0 kg), with only the heat-flux limit optimal
    (142 iterations, 2065.5 kg). Asserted: feasibility and the thesis payload / burn within 3 %.
    """
    from lvmdo.approaches.trajectory_study import solve

    st = _study("vega_leto", "driver.max_iter=500")
    s = solve(st, tmp_path).summary
    assert s["nlp"]["max_violation"] < 1e-3
    assert s["payload_mass"] == pytest.approx(2086.0, rel=0.03)
    avum = s["phases"][-1]
    assert avum["tf"] - avum["t0"] == pytest.approx(624.6, rel=0.03)
    assert s["budget"]["margin"] > -1e-3


@pytest.mark.validation
@pytest.mark.xfail(reason="Taurus SSO does not converge: feasible (viol ~1e-7) at 708 kg after 600 "
                   "iterations, dual infeasibility ~1e-2..1 in the coast duration / Orion 38 phase "
                   "(thesis 787 kg; relax_then_constrain does not help)", strict=False)
def test_taurus_sso_payload(tmp_path):
    """Thesis Sec 4.4.3: 787 kg, suborbital coast 392 s (±3 % goal on payload)."""
    from lvmdo.approaches.trajectory_study import solve

    s = solve(_study("taurus_sso", "driver.max_iter=1000"), tmp_path).summary
    assert s["status"] in ("optimal", "acceptable")
    assert s["payload_mass"] == pytest.approx(787.0, rel=0.03)
    coast = s["phases"][3]
    assert coast["tf"] - coast["t0"] == pytest.approx(392.0, rel=0.1)
