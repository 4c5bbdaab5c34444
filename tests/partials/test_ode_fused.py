"""The fused ascent ODE (lvmdo.ode.fused.AscentODEComp): partials against complex step for every
option, and values / total derivatives equal to the per-discipline components' group."""
import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo.aero.buildup import BodyGeometry, Section, zero_lift_drag
from lvmdo.atmosphere.nrlmsis_table import NRLMSISTable
from lvmdo.constants import OMEGA_EARTH, R_EQUATOR
from lvmdo.ode import AscentODE
from lvmdo.propulsion.motors import load_motor

NN = 5
# a synthetic corridor table (NRLMSISE-00 layout): exponential-like density, smooth temperature
_H = np.arange(0.0, 200.0e3 + 1.0, 2.0e3)
NRL = NRLMSISTable(_H, 1.2 * np.exp(-_H / 7.5e3), 288.0 - 60.0 * np.sin(_H / 4.0e4) ** 2,
                   "2026-01-01T00:00", 5.2, -52.8, 150.0, 150.0, 15.0)
P80 = load_motor("P80FW").table

OPTIONS = {
    "default": {},
    "j2_pressure": {"gravity": "j2", "thrust_model": "pressure_corrected"},
    "no_aero": {"aero": False},
    "no_alpha_limits": {"alpha_limits": False, "atmosphere": "us76"},
    "cd_table_us76": {"cd_table": ([0.0, 0.8, 1.1, 2.0, 5.0], [0.3, 0.35, 0.6, 0.45, 0.3]),
                      "atmosphere": "us76", "thrust_model": "pressure_corrected"},
    "thrust_table": {"thrust_table": P80, "thrust_units": 2, "thrust_model": "pressure_corrected",
                     "atmosphere": "nrlmsis", "atmosphere_table": NRL},
    "thrust_knots": {"thrust_knots": 3, "thrust_model": "pressure_corrected"},
    "geodetic": {"altitude": "geodetic", "atmosphere": "us76", "thrust_model": "pressure_corrected"},
}


def _inputs(opts, nn=NN, seed=7):
    rng = np.random.default_rng(seed)
    up = rng.normal(size=(nn, 3))
    up /= np.linalg.norm(up, axis=1, keepdims=True)
    r = up * (R_EQUATOR + rng.uniform(2e3, 9e4, nn))[:, None]
    x = {"r": r, "v": np.cross([0, 0, OMEGA_EARTH], r) + rng.normal(scale=800.0, size=(nn, 3)),
         "u": rng.normal(size=(nn, 3)), "m": rng.uniform(5e4, 2e5, nn), "isp": rng.uniform(260, 300, nn)}
    if "thrust_table" in opts or "thrust_knots" in opts:
        x["t_phase"] = rng.uniform(1.0, 100.0, nn)
        if "thrust_knots" in opts:
            x["t_duration"] = np.array([105.0])
            x["thrust_knots"] = rng.uniform(5e5, 3e6, opts["thrust_knots"] + 1)
        else:
            x["ignition_time"] = np.array([0.5])
    else:
        x["thrust_vac"] = rng.uniform(1e6, 4e6, nn)
    if opts.get("thrust_model") == "pressure_corrected":
        x["exit_area"] = rng.uniform(1.0, 4.0, nn)
    if opts.get("aero", True):
        x["s_ref"] = rng.uniform(3.0, 12.0, nn)
        if "cd_table" not in opts:
            x["cd"] = rng.uniform(0.2, 0.8, nn)
    return x


def _problem(opts, fused=True, extra=True):
    p = om.Problem(reports=None)
    p.model.add_subsystem("ode", AscentODE(num_nodes=NN, fused=fused, extra_outputs=extra, **opts), promotes=["*"])
    p.setup(force_alloc_complex=True)
    for k, v in _inputs(opts).items():
        p.set_val(k, v)
    p.run_model()
    return p


@pytest.mark.parametrize("name", list(OPTIONS))
def test_fused_partials_complex_step(name):
    p = _problem(OPTIONS[name], extra=True)
    data = assert_partials(p, method="cs", atol=1e-8, rtol=1e-8)
    assert len(data["ode.ode"]) > 20  # one component with all the outputs' partials


@pytest.mark.parametrize("name", list(OPTIONS))
def test_fused_equals_component_group(name):
    """Same physics functions assembled two ways: values and totals agree to round-off."""
    opts = OPTIONS[name]
    fused, group = _problem(opts, fused=True), _problem(opts, fused=False)
    outs = ["v_dot", "m_dot", "h", "v_rel_mag", "rho", "q", "mach", "heat_flux", "thrust", "axial_accel",
            "alpha", "q_alpha", "u_norm"]
    if opts.get("alpha_limits", True):
        outs += ["alpha_proj", "q_alpha_proj"]
    for k in outs:
        np.testing.assert_allclose(fused.get_val(k), group.get_val(k), rtol=1e-12, atol=1e-12, err_msg=k)
    wrt = [k for k in _inputs(opts) if k != "ignition_time"]
    j_f = fused.compute_totals(of=outs, wrt=wrt)
    j_g = group.compute_totals(of=outs, wrt=wrt)
    for key, ref in j_g.items():
        scale = max(np.max(np.abs(ref)), 1e-30)
        assert np.max(np.abs(j_f[key] - ref)) <= 1e-11 * scale, key


def test_phase_outputs_only_without_extras():
    p = _problem({}, extra=False)
    names = {n for n, _ in p.model.ode.ode.list_outputs(out_stream=None)}
    assert "v_dot" in names and "alpha_proj" in names and "drag" not in names and "g" not in names


@pytest.mark.parametrize("name, opts", list(OPTIONS.items()) + [
    ("vacuum_pressure_nrlmsis", {"aero": False, "thrust_model": "pressure_corrected", "atmosphere": "nrlmsis",
                                 "atmosphere_table": NRL, "thrust_table": P80}),
    ("vacuum_pressure_us76", {"aero": False, "thrust_model": "pressure_corrected", "atmosphere": "us76"}),
    ("vacuum_pressure_exponential", {"aero": False, "thrust_model": "pressure_corrected"})])
def test_rates_only_equal_full_evaluation(name, opts):
    """The numpy right-hand side (evaluate with rates_only, and rates_nodes) skips what the rates do
    not read (a phase without aerodynamics evaluates only the pressure of the atmosphere): v̇ and ṁ
    are bit for bit those of the full evaluation, and the pressure-only atmosphere
    (lvmdo.atmosphere.pressure_function) equals the full model's p, dp/dh."""
    from lvmdo.atmosphere import atmosphere_function, pressure_function
    from lvmdo.ode.fused import AscentModel, evaluate, rates_nodes

    model = AscentModel(**opts)
    x = _inputs(opts)
    full = evaluate(model, x, jac=False)
    lean = evaluate(model, x, jac=False, rates_only=True)
    for key in ("v_dot", "m_dot"):
        np.testing.assert_array_equal(lean[key].val, full[key].val)
    kw = {k: v for k, v in x.items() if k not in ("r", "v", "m", "u", "isp", "thrust_vac", "t_phase")}
    v_dot, m_dot = rates_nodes(model, x["r"], x["v"], x["m"], x["u"], x["isp"], x.get("thrust_vac"),
                               x.get("t_phase", 0.0), **kw)
    np.testing.assert_allclose(v_dot, full["v_dot"].val, rtol=1e-15, atol=0)  # floor only for T < 0
    h = np.linspace(-1.0e3, 1.1e6, 301)
    args = (model.atmosphere, model.atmosphere_table, model.exp_rho0, model.exp_scale_height)
    ref, got = atmosphere_function(*args)(h), pressure_function(*args)(h)
    np.testing.assert_array_equal(got[0], ref[1])
    np.testing.assert_array_equal(got[1], ref[5])


# drag from geometry (issue 22): Vega-like body, nose first (the layout of tests/unit/test_aero_buildup.py)
BODY = BodyGeometry((Section("fairing", "nose", 4.0, 2.6, "cone"), Section("fairing_cyl", "cylinder", 3.1),
                     Section("boattail", "transition", 0.8, 1.9), Section("upper", "cylinder", 9.1),
                     Section("flare", "transition", 2.0, 3.0), Section("p80", "cylinder", 11.0)))
BODY_OPTIONS = {
    "body_jet_on": {"body": BODY, "jet_on": True, "thrust_model": "pressure_corrected", "atmosphere": "us76"},
    "body_jet_on_vacuum_thrust": {"body": BODY, "jet_on": True},
    "body_coast": {"body": BODY, "atmosphere": "nrlmsis", "atmosphere_table": NRL},
}


def _body_problem(opts):
    p = om.Problem(reports=None)
    p.model.add_subsystem("ode", AscentODE(num_nodes=NN, extra_outputs=True, **opts), promotes=["*"])
    p.setup(force_alloc_complex=True)
    x = {k: v for k, v in _inputs(opts).items() if k not in ("cd", "s_ref")}
    x["body_geometry"] = np.array(BODY.values()[:-1]) * np.linspace(0.9, 1.1, len(BODY.values()) - 1)
    if opts.get("jet_on", False):
        x["exit_area"] = np.full(NN, 1.7)
    for k, v in x.items():
        p.set_val(k, v)
    p.run_model()
    return p, x


@pytest.mark.parametrize("name", list(BODY_OPTIONS))
def test_fused_body_partials_complex_step(name):
    """The build-up inside the fused ODE: every partial (flight state, body geometry, exit area)
    against complex step (the build-up answers a complex input with its forward-mode derivatives)."""
    p, _ = _body_problem(BODY_OPTIONS[name])
    data = assert_partials(p, method="cs", atol=1e-8, rtol=1e-8)
    assert ("cd", "body_geometry") in data["ode.ode"] and ("drag", "body_geometry") in data["ode.ode"]
    assert (("cd", "exit_area") in data["ode.ode"]) == BODY_OPTIONS[name].get("jet_on", False)


def test_fused_body_drag_is_the_buildup():
    """C_D and the drag of the ODE are lvmdo.aero.buildup.zero_lift_drag at the ODE's own flight
    conditions and D = ½ ρ C_D (π d_max²/4) |v_rel|² (Eq 4.15) with d_max the body's largest
    diameter, computed here by hand."""
    opts = BODY_OPTIONS["body_jet_on"]
    p, x = _body_problem(opts)
    geo = list(x["body_geometry"]) + [1.7]
    cd, _, _ = zero_lift_drag(BODY, p.get_val("mach"), p.get_val("rho"), p.get_val("v_rel_mag"), p.get_val("T"),
                              jet_on=True, values=geo)
    np.testing.assert_allclose(p.get_val("cd"), cd, rtol=1e-14)
    names = BODY.parameter_names()
    d_max = max(v for n, v in zip(names, geo) if n.endswith("_diameter"))
    drag = 0.5 * p.get_val("rho") * cd * (np.pi * d_max ** 2 / 4) * p.get_val("v_rel_mag") ** 2
    np.testing.assert_allclose(p.get_val("drag_mag").ravel(), drag, rtol=1e-12)


#: a dispersed atmosphere (issue 24): density x 1.07 and a 15 m/s wind blowing toward azimuth 1.2 rad
DISPERSED = {"density_scale": 1.07, "wind_speed": 15.0, "wind_toward": 1.2, "atmosphere": "us76",
             "cd_table": ([0.0, 0.8, 1.1, 2.0, 5.0], [0.3, 0.35, 0.6, 0.45, 0.3])}


def test_fused_wind_and_density_scale_partials_complex_step():
    p = _problem(DISPERSED, extra=True)
    assert_partials(p, method="cs", atol=1e-8, rtol=1e-8)


def test_fused_wind_and_density_scale_values():
    """v_rel = v − ω × r − w with w = 15 m/s (cos A ê_N + sin A ê_E), ê_E = (−sin λ, cos λ, 0) and
    ê_N = (−sin φ cos λ, −sin φ sin λ, cos φ) at the geocentric latitude φ and longitude λ of r
    (written out here, not lvmdo's cross products); ρ = 1.07 ρ_US76(h); q = ρ |v_rel|² / 2."""
    from lvmdo.atmosphere.us76 import us76_with_derivatives

    p = _problem(DISPERSED)
    x = _inputs(DISPERSED)
    r, v = x["r"], x["v"]
    lat = np.arcsin(r[:, 2] / np.linalg.norm(r, axis=1))
    lon = np.arctan2(r[:, 1], r[:, 0])
    east = np.stack([-np.sin(lon), np.cos(lon), 0 * lon], 1)
    north = np.stack([-np.sin(lat) * np.cos(lon), -np.sin(lat) * np.sin(lon), np.cos(lat)], 1)
    w = 15.0 * (np.cos(1.2) * north + np.sin(1.2) * east)
    v_rel = v - np.cross([0.0, 0.0, OMEGA_EARTH], r) - w
    np.testing.assert_allclose(p.get_val("v_rel"), v_rel, rtol=1e-12, atol=1e-9)
    rho = 1.07 * us76_with_derivatives(np.linalg.norm(r, axis=1) - R_EQUATOR)[0]
    np.testing.assert_allclose(p.get_val("rho"), rho, rtol=1e-12)
    np.testing.assert_allclose(p.get_val("q"), 0.5 * rho * (v_rel ** 2).sum(1), rtol=1e-12)
