"""Total aerodynamic heat load Q = ∫ q̇ dt ≤ Q_max (thesis Eq 4.40): component, quadrature, builder."""
from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest
from dymos.transcriptions.grid_data import RadauGrid
from numpy.polynomial import legendre as L
from partials_check import assert_partials

from lvmdo.catalog import read_study_dict
from lvmdo.study.loader import apply_overrides, validate_study
from lvmdo.trajectory.heat_load import HeatLoadComp, radau_heat_load

ROOT = Path(__file__).resolve().parents[2]
DELTA3 = ROOT / "studies" / "delta3_gto.toml"


def _study(*overrides):
    return validate_study(apply_overrides(read_study_dict(DELTA3), list(overrides)))


def _node_times(grid, t0, t1):
    """Times of a phase's nodes on [t0, t1] (phase tau in [-1, 1] mapped linearly)."""
    return t0 + 0.5 * (grid.node_ptau + 1.0) * (t1 - t0)


def _lgr(n):
    """n-point Legendre–Gauss–Radau nodes/weights on [-1, 1), written here independently of Dymos:
    x_0 = −1 and the roots of (P_{n−1} + P_n)/(1 + x); w_0 = 2/n², w_i = (1 − x_i)/(n P_{n−1}(x_i))²
    (Abramowitz & Stegun 25.4.31)."""
    c = np.zeros(n + 1)
    c[n - 1] = c[n] = 1.0
    roots = np.sort(np.real(L.legroots(c)))
    x = np.concatenate([[-1.0], roots[roots > -1.0 + 1e-12]])
    pn1 = L.legval(x, np.eye(n)[n - 1])
    w = (1.0 - x) / (n * pn1) ** 2
    w[0] = 2.0 / n**2
    return x, w


# A grid with uneven segments and mixed orders: the component must not assume either.
_ENDS = np.array([-1.0, -0.8, -0.3, 0.1, 1.0])
_ORDERS = [3, 5, 4, 3]


def _grid():
    return RadauGrid(num_segments=4, nodes_per_seg=np.array(_ORDERS) + 1, segment_ends=_ENDS, compressed=True)


def test_heat_load_partials():
    ga, gb = _grid(), RadauGrid(num_segments=3, nodes_per_seg=4, segment_ends=None, compressed=True)
    p = om.Problem(reports=None)
    p.model.add_subsystem("hl", HeatLoadComp(grids={"a": ga, "b": gb}), promotes=["*"])
    p.setup(force_alloc_complex=True)
    rng = np.random.default_rng(3)
    p.set_val("time_a", _node_times(ga, 2.0, 75.0))
    p.set_val("time_b", _node_times(gb, 75.0, 150.0))
    p.set_val("heat_flux_a", rng.uniform(1e5, 2e7, ga.num_nodes))
    p.set_val("heat_flux_b", rng.uniform(1e3, 1e6, gb.num_nodes))
    p.run_model()
    # Q is the sum of the phases' loads
    assert p.get_val("Q")[0] == pytest.approx(p.get_val("Q_a")[0] + p.get_val("Q_b")[0], rel=1e-14)
    # Q is linear in q̇ and bilinear in (t, q̇): complex step is exact to round-off, so the analytic
    # partials must match it to ~1e-10 relative
    assert_partials(p, method="cs", atol=1e-6, rtol=1e-10)


def test_quadrature_exact_for_polynomials_on_uneven_segments():
    """An n-point LGR rule integrates degree ≤ 2n − 2 exactly; the orders 3, 5, 4, 3 of the grid
    then integrate a degree-4 polynomial exactly on each segment (uneven segment lengths)."""
    g = _grid()
    t = _node_times(g, 10.0, 160.0)
    coef = np.array([3.0e5, -2.0e4, 8.0e2, -9.0, 0.03])  # q̇(t) = Σ c_k t^k, W/m²
    qd = np.polynomial.polynomial.polyval(t, coef)
    exact = np.diff(np.polynomial.polynomial.polyval([10.0, 160.0], np.polynomial.polynomial.polyint(coef)))[0]
    # analytic antiderivative; only round-off remains (measured 2e-15; a degree-5 term 1e-4 t^5,
    # beyond the order-3 segments' exactness, gives 5e-5, so the test discriminates)
    assert radau_heat_load(t, qd, g) == pytest.approx(exact, rel=1e-12)


def test_quadrature_on_exponential_atmosphere_ascent():
    """A realistic heat pulse: vertical ascent at constant acceleration a through an exponential
    atmosphere (ρ0 = 1.225 kg/m³, H = 7.2 km, Eq 4.41), h = a t²/2, v = a t, q̇ = ρ v³/2 (Eq 4.39).
    Analytic: Q(T) = ρ0 a H² [1 − (1 + S) e^{−S}], S = a T²/(2H) (substitute s = a t²/(2H))."""
    rho0, H, a, T = 1.225, 7200.0, 20.0, 150.0  # q̇ peaks at 3.9e7 W/m², t = √(3H/a) ≈ 33 s
    S = a * T**2 / (2 * H)
    exact = rho0 * a * H**2 * (1.0 - (1.0 + S) * np.exp(-S))

    def qdot(t):
        return 0.5 * rho0 * np.exp(-0.5 * a * t**2 / H) * (a * t) ** 3

    # Delta III's default mesh (10 segments, order 3) on uneven segments
    ends = np.array([-1.0, -0.9, -0.75, -0.6, -0.45, -0.3, -0.1, 0.15, 0.4, 0.7, 1.0])
    g = RadauGrid(num_segments=10, nodes_per_seg=4, segment_ends=ends, compressed=True)
    t = _node_times(g, 0.0, T)
    err_lgr = abs(radau_heat_load(t, qdot(t), g) / exact - 1.0)
    err_trap = abs(np.trapezoid(qdot(t), t) / exact - 1.0)
    # measured: LGR 1.6e-5, trapezoid over the same nodes 1.5e-3 relative
    assert err_lgr < 5e-5
    assert err_lgr < err_trap / 10.0


def _delta3_at_guess(*overrides):
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import apply_guess

    st = _study(*overrides)
    tp = build_trajectory_problem(st)
    apply_guess(st, tp)
    tp.prob.run_model()
    return st, tp


def test_delta3_heat_load_constraint_at_guess():
    from lvmdo.post.solution import extract_solution
    from lvmdo.trajectory.heat_load import heat_load_summary

    limit = 1.0e9
    st, tp = _delta3_at_guess(f"vehicle.heat_load_max=[{limit},'J/m**2']")
    prob = tp.prob
    cons = prob.model.get_constraints()
    assert "heat_load.Q" in cons
    assert cons["heat_load.Q"]["upper"] == pytest.approx(limit, rel=1e-12)
    Q = prob.get_val("heat_load.Q", units="J/m**2")[0]
    # independent quadrature of the timeseries: LGR weights from _lgr (not Dymos), segments found
    # from the node layout (Delta III: 10 segments x (3 LGR nodes + end node) per phase); the node
    # times must sit at the LGR points of their segment for these weights to apply
    x, w = _lgr(3)
    q_lgr, q_trap = 0.0, 0.0
    for name in tp.phase_names:  # every Delta III phase has aero
        t = prob.get_val(f"traj.{name}.timeseries.time", units="s")[:, 0]
        qd = prob.get_val(f"traj.{name}.timeseries.heat_flux", units="W/m**2")[:, 0]
        for seg_t, seg_q in zip(t.reshape(-1, 4), qd.reshape(-1, 4)):
            h = seg_t[-1] - seg_t[0]
            assert seg_t[:3] == pytest.approx(seg_t[0] + 0.5 * (x + 1.0) * h, rel=1e-12, abs=1e-9)
            q_lgr += 0.5 * h * np.dot(w, seg_q[:3])
        q_trap += np.trapezoid(qd, t)
    assert Q == pytest.approx(q_lgr, rel=1e-12)  # same rule, independent weights: round-off only
    # the trapezoid over the same nodes is second order: measured 4.7e-4 relative at the guess
    # (Q = 1084.61 MJ/m^2; a 40-segment mesh gives 1084.60 MJ/m^2 for LGR)
    assert Q == pytest.approx(q_trap, rel=1e-3)
    # the run summary integrates the extracted solution with the same rule
    summ = heat_load_summary(st, tp, extract_solution(tp))
    assert summ["Q"] == pytest.approx(Q, rel=1e-12) and summ["limit"] == limit
    assert sum(summ["phases"].values()) == pytest.approx(Q, rel=1e-12)


def test_heat_load_skips_phases_without_aero_and_absent_without_limit():
    _, tp = _delta3_at_guess()
    assert "heat_load.Q" not in tp.prob.model.get_constraints()  # no limit: no component
    with pytest.raises(KeyError):
        tp.prob.get_val("heat_load.Q")
    _, tp = _delta3_at_guess("vehicle.heat_load_max=[2e9,'J/m**2']", "phases.3.aero=false")
    prob = tp.prob
    # the upper-stage phase (aero = false) is not summed: Q is the first three phases' loads
    parts = [prob.get_val(f"heat_load.Q_{n}")[0] for n in ("boost6", "boost3", "core")]
    assert prob.get_val("heat_load.Q")[0] == pytest.approx(sum(parts), rel=1e-14)
    with pytest.raises(KeyError):
        prob.get_val("heat_load.Q_upper")


def _resimulated_heat_load(study, result) -> float:
    """Q of the explicit DOP853 re-integration of the solved controls (lvmdo.post.resimulate):
    q̇ = ½ ρ(h) |v − ω×r|³ (Eq 4.39) from its states, integrated by a cubic spline through its steps;
    an integral computed without the collocation nodes, weights or ODE components."""
    from scipy.interpolate import CubicSpline

    from lvmdo.constants import OMEGA_EARTH, R_EQUATOR
    from lvmdo.trajectory.dynamics import density_function

    density = density_function(study.environment, study.launch)
    total = 0.0
    for (_name, t, y), spec in zip(result.data["resimulation"]["histories"], study.phases):
        if not spec.aero:
            continue
        r, v = y[:, :3], y[:, 3:6]
        v_rel = v - np.cross([0.0, 0.0, OMEGA_EARTH], r)
        qd = 0.5 * density(np.linalg.norm(r, axis=1) - R_EQUATOR) * np.linalg.norm(v_rel, axis=1) ** 3
        total += CubicSpline(t, qd).integrate(t[0], t[-1])
    return total


@pytest.mark.validation
def test_delta3_binding_heat_load(tmp_path):
    """Delta III with Q ≤ 90 % of the unconstrained optimum's Q.

    Measured (IPOPT, default mesh, ~70 s for both solves): unconstrained optimal in 41 iterations,
    7529.703 kg, Q = 3014.532 MJ/m^2 (the boosters' phases carry 98.6 %); Q_max = 0.9 Q =
    2713.078 MJ/m^2: optimal in 29 iterations, Q = Q_max (1 + 8e-9), final mass 7527.480 kg
    (−2.22 kg). The re-simulated trajectory's Q differs by ≤ 3e-6 relative (−2.6e-6 / −2.4e-6 in
    this run; it moves from run to run with DOP853's step placement): that is the reference's own
    error (a spline through the integrator's steps at rtol 1e-10); at rtol 1e-12 it agrees with
    the LGR quadrature to 1.2e-7.
    """
    from lvmdo.approaches.trajectory_study import solve

    for d in ("base", "limited"):
        (tmp_path / d).mkdir()
    base = solve(_study(), tmp_path / "base")
    assert base.status == "optimal"
    q0 = base.summary["heat_load"]["Q"]
    # the summary's LGR quadrature of the collocation against the re-simulated trajectory's integral
    assert q0 == pytest.approx(_resimulated_heat_load(_study(), base), rel=1e-5)
    limit = 0.9 * q0
    st = _study(f"vehicle.heat_load_max=[{limit!r},'J/m**2']")
    res = solve(st, tmp_path / "limited")
    assert res.status == "optimal"
    q = res.summary["heat_load"]["Q"]
    assert q <= limit * (1.0 + 1e-6)  # IPOPT tol 1e-6 on the constraint scaled by Q_max
    assert q == pytest.approx(limit, rel=1e-6)  # binding
    assert q == pytest.approx(_resimulated_heat_load(st, res), rel=1e-5)
    assert res.summary["final_mass"] < base.summary["final_mass"]  # a binding limit costs mass
