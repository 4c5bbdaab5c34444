"""Piecewise-linear thrust of a designed solid stage (thesis Sec. 5.2.1, Fig. 5.13)."""
import dymos as dm
import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo.constants import G0, R_EQUATOR
from lvmdo.ode import AscentODE
from lvmdo.propulsion.thrust_shape import PiecewiseLinearThrust, PiecewiseLinearThrustComp, piecewise_linear_thrust
from lvmdo.trajectory.dynamics import PhaseForces, vacuum_thrust

KNOTS = np.array([1.8e6, 2.6e6, 2.2e6, 1.5e6, 0.4e6])  # N, a Fig 5.13-like regressive profile
T_B = 96.0  # s


def test_values_match_independent_interpolation():
    # independent: numpy's linear interpolation on the knot times t_b k / n
    t = np.linspace(0.0, T_B, 1001)
    ref = np.interp(t, T_B * np.arange(5) / 4, KNOTS)
    val, *_ = piecewise_linear_thrust(t, T_B, KNOTS)
    np.testing.assert_allclose(val, ref, rtol=1e-13)
    shape = PiecewiseLinearThrust(KNOTS, T_B)
    np.testing.assert_allclose(shape.t, [0.0, 24.0, 48.0, 72.0, 96.0], rtol=1e-15)
    assert shape(T_B) == pytest.approx(KNOTS[-1], rel=1e-15)
    assert shape(T_B * (1 + 1e-15)) == pytest.approx(KNOTS[-1], rel=1e-12)  # round-off past the end


def test_derivatives_against_complex_step():
    t = np.array([0.3, 11.0, 30.0, 47.9, 50.0, 80.0, 95.5])  # no knot (kinks at 24, 48, 72 s)
    _, d_t, d_tb, d_k = piecewise_linear_thrust(t, T_B, KNOTS)
    h = 1e-30
    np.testing.assert_allclose(d_t, piecewise_linear_thrust(t + 1j * h, T_B, KNOTS)[0].imag / h, rtol=1e-12)
    np.testing.assert_allclose(d_tb, piecewise_linear_thrust(t, T_B + 1j * h, KNOTS)[0].imag / h, rtol=1e-12)
    for j in range(len(KNOTS)):
        dk = np.zeros(len(KNOTS), complex)
        dk[j] = 1j * h
        np.testing.assert_allclose(d_k[:, j], piecewise_linear_thrust(t, T_B, KNOTS + dk)[0].imag / h,
                                   rtol=1e-12, atol=1e-15)
    assert np.all(np.count_nonzero(d_k, axis=1) <= 2)


def test_total_impulse_is_trapezoid_sum():
    shape = PiecewiseLinearThrust(KNOTS, T_B)
    # trapezoid t_b/n (T_0/2 + T_1 + ... + T_{n-1} + T_n/2) by hand, vs a fine quadrature
    trap = T_B / 4 * (KNOTS[0] / 2 + KNOTS[1] + KNOTS[2] + KNOTS[3] + KNOTS[4] / 2)
    assert shape.total_impulse() == pytest.approx(trap, rel=1e-15)
    t = np.linspace(0.0, T_B, 400001)
    assert np.trapezoid(shape(t), t) == pytest.approx(trap, rel=1e-12)


def test_component_partials():
    nn = 9
    p = om.Problem()
    p.model.add_subsystem("c", PiecewiseLinearThrustComp(num_nodes=nn, segments=4), promotes=["*"])
    p.setup(force_alloc_complex=True)
    t = np.array([0.0, 5.0, 20.0, 30.0, 47.0, 55.0, 70.0, 90.0, 95.9])
    p.set_val("t_phase", t)
    p.set_val("t_duration", T_B)
    p.set_val("thrust_knots", KNOTS)
    p.run_model()
    np.testing.assert_allclose(p.get_val("thrust_vac"), np.interp(t, T_B * np.arange(5) / 4, KNOTS), rtol=1e-13)
    assert_partials(p, method="cs", atol=1e-6, rtol=1e-9)


def test_ascent_ode_option_partials():
    nn = 6
    p = om.Problem()
    p.model.add_subsystem("ode", AscentODE(num_nodes=nn, thrust_knots=4, thrust_model="pressure_corrected"),
                          promotes=["*"])
    p.setup(force_alloc_complex=True)
    rng = np.random.default_rng(7)
    p.set_val("r", np.array([R_EQUATOR + 2e4, 1e4, 3e5]) + rng.normal(scale=1e4, size=(nn, 3)))
    p.set_val("v", np.array([100.0, 600.0, 300.0]) + rng.normal(scale=50.0, size=(nn, 3)))
    p.set_val("u", rng.normal(size=(nn, 3)))
    p.set_val("m", rng.uniform(5e4, 1e5, nn))
    p.set_val("t_phase", [1.0, 15.0, 33.0, 50.0, 77.0, 94.0])
    p.set_val("t_duration", T_B)
    p.set_val("thrust_knots", KNOTS)
    p.set_val("isp", np.full(nn, 280.0))
    p.set_val("exit_area", np.full(nn, 2.0))
    p.set_val("cd", np.full(nn, 0.4))
    p.set_val("s_ref", np.full(nn, 7.0))
    p.run_model()
    t_ref = np.interp([1.0, 15.0, 33.0, 50.0, 77.0, 94.0], T_B * np.arange(5) / 4, KNOTS)
    np.testing.assert_allclose(p.get_val("thrust_vac"), t_ref, rtol=1e-13)
    # Eq 4.9 with the vacuum thrust
    np.testing.assert_allclose(p.get_val("m_dot"), -t_ref / (280.0 * G0), rtol=1e-13)
    data = assert_partials(p, method="cs", atol=1e-6, rtol=1e-9)
    assert ("thrust_vac", "thrust_knots") in data["ode.ode"] and ("m_dot", "t_duration") in data["ode.ode"]
    with pytest.raises(ValueError, match="exclusive"):
        q = om.Problem()
        q.model.add_subsystem("ode", AscentODE(num_nodes=2, thrust_knots=2, thrust_table=([0, 1], [1, 1])))
        q.setup()


def _factory_phase(shape, isp, m0):
    """The phase factory's burn phase (segment ends at the knots, trajectory.phases.segment_ends)."""
    from lvmdo.trajectory.phases import PhaseSettings, burn_phase
    from lvmdo.vehicle.sequence import PhasePlan

    plan = PhasePlan("p1", 0.0, 0.0, isp, 0.0, T_B, (T_B, T_B), 0.0, thrust_shape=shape)
    settings = PhaseSettings(segments=4, order=3, atmosphere="exponential", gravity="spherical", aero=False,
                             rho0=1.225, scale_height=7200.0, thrust_model="vacuum_fixed",
                             earth_radius=R_EQUATOR, mass_ref=1e5, cd=0.0, s_ref=0.0)
    return burn_phase(plan, settings, first=True, aero=False, m_bounds=(m0, 1e3))


def _uniform_phase(shape, isp, m0, segments=3):
    """The same ODE wiring by hand on uniform segments (ends at 1/3, 2/3: not on the knots)."""
    phase = dm.Phase(ode_class=AscentODE, ode_init_kwargs=dict(thrust_knots=shape.segments, aero=False),
                     transcription=dm.Radau(num_segments=segments, order=3, compressed=True))
    phase.set_time_options(fix_initial=True, fix_duration=True, units="s", time_phase_targets=["t_phase"],
                           t_duration_targets=["t_duration"])
    phase.add_state("r", shape=(3,), units="m", rate_source="v", fix_initial=True)
    phase.add_state("v", shape=(3,), units="m/s", rate_source="v_dot", fix_initial=True)
    phase.add_state("m", units="kg", rate_source="m_dot", fix_initial=True)
    phase.add_control("u", shape=(3,), units=None, opt=False)
    phase.add_parameter("thrust_knots", val=shape.knots, shape=(shape.segments + 1,), units="N",
                        opt=False, static_target=True)
    for name, val, units in (("isp", isp, "s"), ("exit_area", 0.0, "m**2")):
        phase.add_parameter(name, val=val, units=units, opt=False, static_target=False)
    phase.add_timeseries_output("thrust")
    return phase


def _mass_defects(make_phase):
    """Radau collocation defects of m when the nodes hold the exact mass of the shaped burn.

    m(t) = m0 − ∫ T dt / (Isp g0) is piecewise quadratic with kinks at the knots; a Radau
    polynomial of order 3 on each segment whose ends are the knots reproduces it exactly.
    """
    isp, m0 = 280.0, 1.2e5
    shape = PiecewiseLinearThrust(KNOTS, T_B)
    phase = make_phase(shape, isp, m0)
    traj = dm.Trajectory()
    traj.add_phase("p1", phase)
    p = om.Problem()
    p.model.add_subsystem("traj", traj)
    p.setup()
    phase.set_time_val(initial=0.0, duration=T_B)
    grid = phase.options["transcription"].grid_data
    tsi = grid.subset_node_indices["state_input"]
    p.set_val("traj.p1.states:r", np.tile([R_EQUATOR, 0.0, 0.0], (len(tsi), 1)))
    p.set_val("traj.p1.controls:u", np.tile([1.0, 0.0, 0.0], (len(grid.subset_node_indices["control_input"]), 1)))
    p.run_model()
    t = p.get_val("traj.p1.timeseries.time")[:, 0]
    # independent: adaptive quadrature of the thrust up to every node time (kinks as break points)
    from scipy.integrate import quad

    impulse = np.array([quad(shape, 0.0, ti, points=shape.t[1:-1], epsabs=1e-6, epsrel=1e-12, limit=200)[0]
                        if ti > 0 else 0.0 for ti in t])
    m_exact = m0 - impulse / (isp * G0)
    p.set_val("traj.p1.states:m", m_exact[tsi][:, None])
    p.run_model()
    np.testing.assert_allclose(p.get_val("traj.p1.timeseries.thrust")[:, 0], shape(t), rtol=1e-12)
    defects = p.get_val("traj.p1.collocation_constraint.defects:m")
    return np.max(np.abs(defects)), m_exact[-1]


def test_radau_with_knot_segments_integrates_trapezoid_impulse():
    defect, m_end = _mass_defects(_factory_phase)
    trap = T_B / 4 * (KNOTS[0] / 2 + KNOTS[1:4].sum() + KNOTS[4] / 2)
    assert m_end == pytest.approx(1.2e5 - trap / (280.0 * G0), rel=1e-9)
    # the exact piecewise-quadratic mass satisfies the collocation (defects in kg) to round-off
    assert defect < 1e-6
    # segments not on the knots: the kinks fall inside segments and the collocation is not exact
    defect_off, _ = _mass_defects(_uniform_phase)
    assert defect_off > 1.0


def test_numpy_right_hand_side_reads_the_shape():
    shape = PiecewiseLinearThrust(KNOTS, T_B)
    from lvmdo.ode.fused import AscentModel
    from lvmdo.trajectory.dynamics import state_derivative

    forces = PhaseForces(AscentModel(thrust_knots=4, aero=False), isp=280.0, knots=KNOTS, burn_time=T_B)
    thrust, mdot = vacuum_thrust(forces, 36.0)
    assert thrust == pytest.approx(0.5 * (KNOTS[1] + KNOTS[2]), rel=1e-14)
    assert thrust == pytest.approx(float(shape(36.0)), rel=1e-14)  # the same shape as PiecewiseLinearThrust
    assert mdot == pytest.approx(thrust / (280.0 * G0), rel=1e-14)
    r, v, u = np.array([R_EQUATOR, 0.0, 0.0]), np.zeros(3), np.array([1.0, 0.0, 0.0])
    _, v_dot, m_dot = state_derivative(r, v, 1e5, u, forces, t_phase=36.0)
    assert m_dot == pytest.approx(-mdot, rel=1e-14)
    # Eq 4.2 without drag: g + T u / m
    assert v_dot[0] == pytest.approx(-3.986004e14 / R_EQUATOR**2 + thrust / 1e5, rel=1e-12)
