"""Real missions (thesis Sec 4.3-4.4): the automatic guess, the pipeline and one full solve (Vega
LETO on a coarse mesh) in the default run; full solves on the studies' meshes behind
``-m validation`` in tests/validation/test_missions_validation.py."""
import math
from pathlib import Path

import numpy as np
import pytest

from lvmdo.catalog import read_study_dict
from lvmdo.constants import R_EQUATOR
from lvmdo.study.loader import apply_overrides, validate_study

ROOT = Path(__file__).resolve().parents[2]


def _study(name, *overrides):
    return validate_study(apply_overrides(read_study_dict(ROOT / "studies" / f"{name}.toml"), list(overrides)))


def test_leto_guess_respects_alpha_limits():
    """The guided-ascent guess (no NLP): thesis phase timeline, and α / qα 10 % inside the limits of
    Eqs 4.81-4.82 (5 deg, 60 kPa deg) at every recorded node of the atmospheric phases: by
    construction, lvmdo.trajectory.guidance.limit_alpha clips the direction to 0.9 of the limit
    at each state it steers (the recorded u is steered at its node; only the steering's time is
    held over a 2 s RK4 step). Measured (recomputed with numpy, tests/guess_limits.py): max α
    4.5000 deg = 0.9 α_max (the P80 pitch-over at the clipped limit, t = 6 s), max qα 0.410 of
    60 kPa deg (the qα clip never binds in the guess)."""
    from guess_limits import alpha_maxima

    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import guided_ascent

    st = _study("vega_leto")
    tp = build_trajectory_problem(st)
    hist = guided_ascent(st, tp)
    assert [round(h.t[-1] - h.t[0], 6) for h in hist[:2]] == [106.7, 76.0]  # Table 4.7 fixed phases
    for k in (0, 1):  # the thesis's limits, Eqs 4.81-4.82
        c = st.phases[k].constraints
        assert (c.alpha_max, c.q_alpha_max) == pytest.approx((math.radians(5.0), 60e3 * math.pi / 180.0))
    a_frac, qa_frac = alpha_maxima(st, hist)
    # at the clipped limit, not above it: measured 0.9 (1 + 1.9e-15); acos roundoff at 4.5 deg ~2e-14
    assert a_frac == pytest.approx(0.9, rel=2e-13)
    assert qa_frac <= 0.9 * (1 + 1e-9)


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


#: a coarse Vega LETO mesh (segments per phase p80, z23, coast1, z9, coast2, avum; the study's
#: mesh is 12, 8, 3, 6, 2, 10) for the default test run
LETO_COARSE = tuple(f"phases.{k}.segments={n}" for k, n in enumerate((6, 4, 2, 3, 2, 5)))


def _leto_path_values(study, solution):
    """α, w sin α (w = V²/(V² + 10²), lvmdo.ode.path_terms.AlphaPolygonComp), qα, q sin α and
    the heat flux
    ½ρV³ recomputed at every node from the timeseries r, v, u with the numpy models of
    lvmdo.trajectory.dynamics (not the OpenMDAO components the NLP used)."""
    from lvmdo.trajectory.dynamics import density_function, relative_velocity

    density = density_function(study.environment, study.launch)
    out = {}
    for p in solution.phases:
        r, v, u = np.asarray(p["r"]), np.asarray(p["v"]), np.asarray(p["u"])
        vr = np.array([relative_velocity(ri, vi) for ri, vi in zip(r, v)])
        speed = np.linalg.norm(vr, axis=1)
        rho = np.array([density(np.linalg.norm(ri) - R_EQUATOR) for ri in r])
        q = 0.5 * rho * speed**2
        with np.errstate(invalid="ignore", divide="ignore"):
            cos_a = np.einsum("ij,ij->i", u, vr) / (np.linalg.norm(u, axis=1) * speed)
        alpha = np.arccos(np.clip(np.nan_to_num(cos_a, nan=1.0), -1.0, 1.0))
        w = speed**2 / (speed**2 + 10.0**2)
        out[p.name] = dict(speed=speed, alpha=alpha, sin_alpha_w=np.sin(alpha) * w, q_alpha=q * alpha,
                           q_sin_alpha=q * np.sin(alpha), heat_flux=q * speed)
    return out


def test_vega_leto_coarse_mesh_solve(tmp_path):
    """Vega LETO with all its path constraints (Eqs 4.80-4.83) solved on a coarse mesh, in the
    default run. Measured (2 cores shared with other jobs; α / qα as octagons; motor tail-offs
    ending at the phase ends): 2093.9 kg, +0.4 % of
    the thesis's 2086 kg (the study's mesh gives 2112.3 kg), separation coast 38.8 s (thesis 39.6);
    the re-simulation misses the coarse mesh's final state by ~2.8 km / 5 m/s (not asserted).
    Asserted: converged, payload within the thesis goal of 3 %, and w sin α, q sin α, qα and the
    fairing heat flux re-checked at every node from the timeseries r, v, u with the numpy models.
    Measured (this tree, 2026-12-18; optimal in 194 iterations, 2093.91 kg): largest excess over
    the limits q sin α +2.9e-9, heat flux +1.8e-10, w sin α -8.1e-8 (relative), so 3e-8 allowed;
    qα +7.5e-5 (8e-4 allowed); budget margin -3.5e-8 kg (-5e-7 kg allowed)."""
    from lvmdo.approaches.trajectory_study import solve

    st = _study("vega_leto", *LETO_COARSE)
    res = solve(st, tmp_path)
    s = res.summary
    assert s["status"] in ("optimal", "acceptable"), s["nlp"]["message"]
    assert s["nlp"]["max_violation"] < 1e-6
    assert s["payload_mass"] == pytest.approx(2086.0, rel=0.03)
    assert s["budget"]["margin"] > -5e-7
    vals = _leto_path_values(st, res.data["solution"])
    a5, qa60 = math.radians(5.0), 60e3 * math.pi / 180.0
    for name in ("p80", "z23"):  # Eqs 4.81-4.82
        v = vals[name]
        # the octagons imply w sin α ≤ sin α_max and q sin α ≤ (qα)_max (AlphaPolygonComp)
        assert np.all(v["sin_alpha_w"] <= math.sin(a5) * (1 + 3e-8)), name
        fast = v["speed"] > 50.0  # w > 0.96: the plain angle is held too
        assert np.all(v["alpha"][fast] <= math.asin(math.sin(a5) / 0.96)), name
        assert np.all(v["q_sin_alpha"] <= qa60 * (1 + 3e-8)), name
        # q α itself exceeds q sin α by α²/6 at most (α ≤ 5.2°: 0.14 %); measured +7.5e-5
        assert np.all(v["q_alpha"] <= qa60 * (1 + 8e-4)), name
    for name in ("z9", "avum"):  # Eq 4.83
        assert np.all(vals[name]["sin_alpha_w"] <= math.sin(math.radians(15.0)) * (1 + 3e-8)), name
    assert np.all(vals["z9"]["heat_flux"] <= 1135.0 * (1 + 3e-8))  # Eq 4.80, after the jettison


def test_taurus_sso_payload(tmp_path):
    """Thesis Sec 4.4.3 (Tables 4.20-4.22): 787 kg (±3 % goal), suborbital coast 392 s to the
    nonapsidal Orion 38 burn, 556 km circular ± 2 km, 97.6 deg. In the default run (~20 s).

    Measured (2 shared cores, Dec 2026): optimal in 52 iterations, NLP ~8 s; 804.07 kg (+2.2 %);
    coast 452.2 s (+15 %: the payload is flat in it — forcing 392 s costs 7.2 kg — and drag off,
    p·A_e off or no heat-flux limit each make it longer, so the thesis's Datcom C_D tables and
    real thrust shapes, figures only, are the likely cause); max q 117.6 kPa (thesis ~120).
    Before the Taurus thrust tables ended their tail-off at the thesis's phase ends (commit
    92a77ca) 1028 kg of Castor 120 and 155 kg of Orion 50SG propellant were jettisoned unburnt:
    708.2 kg (−10 %). Before the polygon form of the circular target (EccentricityPolygonComp /
    ApsisPolygonComp): not converged after 500 iterations."""
    from lvmdo.approaches.trajectory_study import solve
    from lvmdo.orbits.elements import rv_to_elements

    st = _study("taurus_sso")
    res = solve(st, tmp_path)
    s = res.summary
    assert s["status"] == "optimal", s["nlp"]["message"]
    assert s["nlp"]["max_violation"] < 1e-6
    assert s["payload_mass"] == pytest.approx(787.0, rel=0.03)
    coast = s["phases"][3]
    assert coast["tf"] - coast["t0"] == pytest.approx(392.0, rel=0.2)  # +15 % measured, see above
    last = res.data["solution"].phases[-1]
    el = rv_to_elements(last["r"][-1], last["v"][-1])  # independent of the NLP's components
    for r in (el.a * (1 - el.e), el.a * (1 + el.e)):  # Eqs 4.106-4.108 with ± 2 km
        assert abs(r - R_EQUATOR - 556e3) <= 2e3 * (1 + 1e-4)
    assert math.degrees(el.inc) == pytest.approx(97.6, abs=1e-10)  # measured 5.8e-12 deg (2026-12-18)
