"""The ascent ODE as one component: the physics functions composed by the chain rule.

:func:`evaluate` evaluates every quantity of the 3-DOF ascent (thesis Sec 4.1.1) at n nodes from
the physics functions of each discipline, with their per-node Jacobians w.r.t. the inputs
(:mod:`lvmdo.ode._chain`):

    r, v ─► h (earth_relative.altitude)          ─► ρ, p, T, a (atmosphere_function(model))
         ─► v_rel = v − ω×r, |v_rel| (Eq 4.16)    ─► q (Eq 4.37), M (Eq 4.17), q̇ = q|v_rel| (Eq 4.39)
    r    ─► g (gravity_acceleration, Eq 4.21 / J2)   C_D = C_D(M) (table), the input cd, or the
         zero-lift build-up C_A0(M, ρ, |v_rel|, T; body geometry) with S_ref = π d_max²/4 of the body
         (lvmdo.aero.buildup; the geometry a static input, designed)
    T_vac (input | thrust table at t_phase − t_ign | piecewise-linear knots at t_phase/t_duration)
         ─► T = T_vac (− p A_e, Eq 4.7), ṁ = −T_vac/(Isp g0) (Eq 4.9)
    D = −½ρ C_D S |v_rel| v_rel (Eq 4.15) ─► v̇ = g + (T u + D)/m (Eq 4.2), (T − |D|)/m (Eq 4.38)
    u ─► α (regularised total angle), qα, |u| (Eq 4.36), the α / qα polygon projections.

:class:`AscentODEComp` is the Dymos ODE of a phase in one component (its partials are the Jets'
Jacobians, block-sparse per node, the pattern derived from structure by ``evaluate(jac=PATTERN)``);
the numpy right-hand side of the guess and the re-simulation (:func:`rates`) calls the same
:func:`evaluate` without derivatives.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import openmdao.api as om

from lvmdo.aero.buildup import BodyGeometry, zero_lift_drag
from lvmdo.aero.cd_table import CdTable
from lvmdo.aero.drag import drag_force
from lvmdo.aero.dynamic_pressure import dynamic_pressure
from lvmdo.aero.flight_conditions import heat_flux, mach_number
from lvmdo.atmosphere import atmosphere_function, density_scaled, pressure_function
from lvmdo.constants import ALPHA_EPS_VREL, EXP_SCALE_HEIGHT, OMEGA_EARTH, R_EQUATOR, RHO0_SEA_LEVEL
from lvmdo.numerics import POLYGON_SIDES, polygon_directions
from lvmdo.ode._chain import PATTERN, Constant, Jet, independent, lin, static
from lvmdo.ode.angle_of_attack import angle_of_attack
from lvmdo.ode.axial_accel import axial_acceleration
from lvmdo.ode.earth_relative import altitude, relative_velocity, rotation_matrix, vector_norm, wind_velocity
from lvmdo.ode.eom import acceleration
from lvmdo.ode.gravity import gravity_acceleration
from lvmdo.ode.path_terms import alpha_polygon
from lvmdo.propulsion.thrust import thrust_and_mass_flow
from lvmdo.propulsion.thrust_shape import piecewise_linear_thrust
from lvmdo.propulsion.thrust_table import ThrustTable

#: name -> (units, width per node or None = k of the polygon, description) of every output
OUTPUTS = {
    "h": ("m", 1, "altitude"),
    "v_rel": ("m/s", 3, "air-relative velocity (ECI axes)"),
    "v_rel_mag": ("m/s", 1, "air-relative speed"),
    "g": ("m/s**2", 3, "gravitational acceleration"),
    "rho": ("kg/m**3", 1, "air density"),
    "p": ("Pa", 1, "static pressure"),
    "T": ("K", 1, "temperature"),
    "sos": ("m/s", 1, "speed of sound"),
    "q": ("Pa", 1, "dynamic pressure"),
    "mach": (None, 1, "Mach number"),
    "heat_flux": ("W/m**2", 1, "aerothermal heat flux"),
    "cd": (None, 1, "drag coefficient"),
    "drag": ("N", 3, "drag force vector"),
    "drag_mag": ("N", 1, "drag force magnitude"),
    "thrust_vac": ("N", 1, "vacuum thrust"),
    "thrust": ("N", 1, "actual thrust magnitude"),
    "m_dot": ("kg/s", 1, "mass rate (negative)"),
    "v_dot": ("m/s**2", 3, "ECI acceleration"),
    "axial_accel": ("m/s**2", 1, "axial acceleration"),
    "alpha": ("rad", 1, "total angle of attack"),
    "q_alpha": ("Pa*rad", 1, "q * alpha"),
    "u_norm": (None, 1, "|u|"),
    "alpha_proj": (None, None, "fade x alpha polygon projections"),
    "q_alpha_proj": ("Pa", None, "q x alpha polygon projections"),
}
#: what a Dymos phase reads: rates, timeseries, path constraints
PHASE_OUTPUTS = ("h", "v_rel_mag", "rho", "q", "mach", "heat_flux", "thrust", "m_dot", "v_dot",
                 "axial_accel", "alpha", "q_alpha", "u_norm", "alpha_proj", "q_alpha_proj")
#: name -> (units, width, description) of the inputs (width None: the number of knots)
INPUTS = {
    "r": ("m", 3, "ECI position"), "v": ("m/s", 3, "ECI velocity"), "m": ("kg", 1, "vehicle mass"),
    "u": (None, 3, "thrust direction (ECI)"), "thrust_vac": ("N", 1, "vacuum thrust"),
    "isp": ("s", 1, "(vacuum) specific impulse"), "exit_area": ("m**2", 1, "total nozzle exit area"),
    "cd": (None, 1, "drag coefficient"), "s_ref": ("m**2", 1, "aerodynamic reference area"),
    "t_phase": ("s", 1, "time since the phase start"),
}
STATIC_INPUTS = {
    "ignition_time": ("s", "mission time of the motor's ignition"),
    "t_duration": ("s", "phase duration = burn time"),
    "thrust_knots": ("N", "vacuum thrust at tau_k = k/n"),
    "body_geometry": ("m", "body section lengths and diameters (BodyGeometry.parameter_names() without "
                      "the nozzle exit area)"),
}


@dataclass(frozen=True)
class AscentModel:
    """The options of an ascent ODE (see :class:`lvmdo.ode.AscentODE`)."""

    atmosphere: str = "exponential"
    atmosphere_table: object = None
    thrust_table: object = None
    thrust_units: int = 1
    thrust_knots: int | None = None
    cd_table: object = None
    gravity: str = "spherical"
    aero: bool = True
    thrust_model: str = "vacuum_fixed"
    earth_radius: float = R_EQUATOR
    #: 'spherical' (h = |r| − earth_radius) or 'geodetic' (height above the WGS-84 ellipsoid)
    altitude: str = "spherical"
    omega_earth: float = OMEGA_EARTH
    exp_rho0: float = RHO0_SEA_LEVEL
    exp_scale_height: float = EXP_SCALE_HEIGHT
    alpha_limits: bool = True
    alpha_eps: float = ALPHA_EPS_VREL
    polygon_sides: int = POLYGON_SIDES
    blend_speed: float = 10.0
    #: drag from geometry: the body's layout (lvmdo.aero.buildup.BodyGeometry; its values are only the
    #: default of the static input ``body_geometry``) and whether the motor burns (jet-on base drag)
    body: BodyGeometry | None = None
    jet_on: bool = False
    #: a dispersed atmosphere: density times this (lvmdo.atmosphere.density_scaled)
    density_scale: float = 1.0
    #: a horizontal wind (m/s) blowing toward this azimuth (rad from north; lvmdo.ode.earth_relative.wind_velocity)
    wind_speed: float = 0.0
    wind_toward: float = 0.0
    _atm: object = field(init=False, repr=False, compare=False)
    _pressure: object = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if self.thrust_table is not None and self.thrust_knots is not None:
            raise ValueError("AscentODE: thrust_table and thrust_knots are exclusive")
        if self.body is not None and self.cd_table is not None:
            raise ValueError("AscentODE: body (drag from geometry) and cd_table are exclusive")
        tab = self.thrust_table
        if tab is not None and not hasattr(tab, "evaluate"):
            object.__setattr__(self, "thrust_table", ThrustTable(*tab))
        cd = self.cd_table
        if cd is not None and not hasattr(cd, "evaluate"):
            object.__setattr__(self, "cd_table", CdTable(*cd))
        object.__setattr__(self, "_atm", density_scaled(atmosphere_function(
            self.atmosphere, self.atmosphere_table, self.exp_rho0, self.exp_scale_height), self.density_scale))
        object.__setattr__(self, "_pressure", pressure_function(self.atmosphere, self.atmosphere_table,
                                                                self.exp_rho0, self.exp_scale_height))

    @property
    def pressure_corrected(self) -> bool:
        return self.thrust_model == "pressure_corrected"

    @property
    def needs_exit_area(self) -> bool:
        """The nozzle exit area is an input: the pressure-corrected thrust, or the jet-on base drag."""
        return self.pressure_corrected or (self.aero and self.body is not None and self.jet_on)

    @property
    def body_defaults(self) -> np.ndarray:
        """The default ``body_geometry`` (the body's values without the nozzle exit area)."""
        return np.asarray(self.body.values()[:-1], float)

    def height(self, r):
        """Altitude (m) of positions r (n, 3) or (3,) over the model's Earth (the atmosphere's h)."""
        rr = np.reshape(np.asarray(r, float), (-1, 3))
        h = altitude(rr, self.altitude, self.earth_radius, jac=False)[0]
        return float(h[0]) if np.ndim(r) == 1 else h

    def input_names(self) -> list[str]:
        names = ["r", "v", "m", "u", "isp"]
        if self.thrust_table is not None:
            names += ["t_phase", "ignition_time"]
        elif self.thrust_knots is not None:
            names += ["t_phase", "t_duration", "thrust_knots"]
        else:
            names.append("thrust_vac")
        if self.needs_exit_area:
            names.append("exit_area")
        if self.aero and self.body is not None:
            names.append("body_geometry")
        elif self.aero:
            names += ([] if self.cd_table is not None else ["cd"]) + ["s_ref"]
        return names

    def output_names(self, extra: bool = False) -> list[str]:
        names = list(OUTPUTS if extra else PHASE_OUTPUTS)
        drop = set()
        if not self.alpha_limits:
            drop |= {"alpha_proj", "q_alpha_proj"}
        if not self.aero:
            drop |= {"cd", "drag", "drag_mag"}
        elif self.cd_table is None and self.body is None:
            drop.add("cd")
        if self.thrust_table is None and self.thrust_knots is None:
            drop.add("thrust_vac")
        return [n for n in names if n not in drop]


def evaluate(model: AscentModel, x: dict, jac: bool = True, floor_thrust: bool = False,
             rates_only: bool = False) -> dict:
    """Every quantity of the ascent at n nodes as Jets (values (n, k), Jacobians w.r.t. the
    inputs ``x`` if ``jac``). ``x``: r, v, u (n, 3); m, isp, … (n,); static inputs (m,).
    ``jac=PATTERN`` (:mod:`lvmdo.ode._chain`): the Jacobians' structural block patterns, valid at
    every input (the values ``x`` only need to be evaluable).

    ``floor_thrust`` (numpy right-hand side only): the pressure-corrected thrust of a burning
    motor is not negative, T = max(T_vac − p A_e, 0) for T_vac > 0 (a tail-off at low altitude);
    ``rates_only``: stop after v̇ and ṁ (no axial acceleration, α, |u|, polygon terms).
    """
    r, v, u = x["r"], x["v"], x["u"]
    n = r.shape[0]
    R, V, U = independent("r", r, jac), independent("v", v, jac), independent("u", u, jac)
    M = independent("m", x["m"], jac)
    m = x["m"]
    one = np.ones(n) if jac else None
    q_ = {}

    h, dh_dr = altitude(r, model.altitude, model.earth_radius, jac)
    q_["h"] = H = lin(h, (dh_dr[:, None, :] if jac else None, R))
    g, dg = gravity_acceleration(r, model.gravity, jac=jac)
    q_["g"] = G = lin(g, (dg, R))
    if rates_only and not model.aero:
        # the rates without aerodynamics read no air-relative velocity, and of the atmosphere only
        # the pressure of the pressure-corrected thrust (Eq 4.7): the same values, fewer evaluations
        if model.pressure_corrected:
            p, dp = model._pressure(h)
            q_["p"] = P = lin(p, (dp, H))
    else:
        v_rel = relative_velocity(r, v, model.omega_earth)
        terms = [(one, V), (Constant(rotation_matrix(model.omega_earth)[None]), R)]
        if model.wind_speed != 0.0:  # the air moves with the wind: v_rel = v − ω × r − w(r)
            w, dw = wind_velocity(r, model.wind_speed, model.wind_toward, jac is True)
            v_rel = v_rel - w
            terms.append((-dw if jac is True else np.ones((1, 3, 3)), R))
        q_["v_rel"] = VREL = lin(v_rel, *terms) if jac else Jet(v_rel)
        vm, dvm = vector_norm(v_rel, jac)
        q_["v_rel_mag"] = VM = lin(vm, (dvm[:, None, :] if jac else None, VREL))

        rho, p, temp, sos, drho, dp, dtemp, dsos = model._atm(h)
        q_["rho"] = RHO = lin(rho, (drho, H))
        q_["p"] = P = lin(p, (dp, H))
        if not rates_only or model.body is not None:
            q_["T"] = TEMP = lin(temp, (dtemp, H))
        q_["sos"] = SOS = lin(sos, (dsos, H))
        if not rates_only:
            q, dq_drho, dq_dvm = dynamic_pressure(rho, vm)
            q_["q"] = Q = lin(q, (dq_drho, RHO), (dq_dvm, VM))
            qdot, dqd_dq, dqd_dvm = heat_flux(q, vm)
            q_["heat_flux"] = lin(qdot, (dqd_dq, Q), (dqd_dvm, VM))
        if not rates_only or model.cd_table is not None or model.body is not None:  # C_D(M)
            mach, dm_dvm, dm_dsos = mach_number(vm, sos)
            q_["mach"] = MACH = lin(mach, (dm_dvm, VM), (dm_dsos, SOS))

    drag = DRAG = DMAG = drag_mag = None
    if model.aero:
        if model.body is not None:
            CD, S = _buildup_drag(model, x, mach, rho, vm, temp, MACH, RHO, VM, TEMP, n, jac)
            q_["cd"] = CD
            s_ref = S.val[:, 0]
            cd = CD.val[:, 0]
        elif model.cd_table is not None:
            cd, dcd = model.cd_table.evaluate(mach)
            q_["cd"] = CD = lin(cd, (dcd, MACH))
        else:
            cd = x["cd"]
            CD = independent("cd", cd, jac)
        if model.body is None:
            s_ref = x["s_ref"]
            S = independent("s_ref", s_ref, jac)
        drag, drag_mag, dd = drag_force(rho, cd, s_ref, vm, v_rel, jac)
        if jac:
            q_["drag"] = DRAG = lin(drag, (dd["rho"][0], RHO), (dd["cd"][0], CD), (dd["s_ref"][0], S),
                                    (dd["v_rel_mag"][0], VM), (dd["v_rel"][0], VREL))
            q_["drag_mag"] = DMAG = lin(drag_mag, (dd["rho"][1], RHO), (dd["cd"][1], CD), (dd["s_ref"][1], S),
                                        (dd["v_rel_mag"][1], VM))
        else:
            q_["drag"], q_["drag_mag"] = DRAG, DMAG = Jet(drag), Jet(drag_mag[:, None])

    TV = _vacuum_thrust(model, x, n, jac)
    if "thrust_vac" not in x:
        q_["thrust_vac"] = TV
    t_vac = TV.val[:, 0]
    ISP = independent("isp", x["isp"], jac)
    if model.pressure_corrected:
        area = x["exit_area"]
        thrust, m_dot, dmd_dtv, dmd_disp = thrust_and_mass_flow(t_vac, x["isp"], p, area)
        if floor_thrust:
            thrust = np.where(t_vac > 0, np.maximum(thrust, 0.0), t_vac)
        THR = lin(thrust, (one, TV), (-area, P), (-p, independent("exit_area", area, jac))) if jac \
            else Jet(thrust[:, None])
    else:
        thrust, m_dot, dmd_dtv, dmd_disp = thrust_and_mass_flow(t_vac, x["isp"])
        THR = TV
    q_["thrust"] = THR
    q_["m_dot"] = lin(m_dot, (dmd_dtv, TV), (dmd_disp, ISP))

    v_dot, force = acceleration(g, thrust, u, m, drag)
    if jac:
        terms = [(one, G), (u / m[:, None], THR), (thrust / m, U), (-force / (m ** 2)[:, None], M)]
        if DRAG is not None:
            terms.append((1.0 / m, DRAG))
        q_["v_dot"] = lin(v_dot, *terms)
    else:
        q_["v_dot"] = Jet(v_dot)
    if rates_only:
        return q_
    ax, dax_dt, dax_dm, dax_dd = axial_acceleration(thrust, m, drag_mag)
    terms = [(dax_dt, THR), (dax_dm, M)] + ([(dax_dd, DMAG)] if DMAG is not None else [])
    q_["axial_accel"] = lin(ax, *terms)

    alpha, da_du, da_dv = angle_of_attack(u, v_rel, model.alpha_eps, jac)
    q_["alpha"] = ALPHA = lin(alpha, (da_du[:, None, :] if jac else None, U), (da_dv[:, None, :] if jac else None, VREL))
    q_["q_alpha"] = lin(q * alpha, (alpha, Q), (q, ALPHA))
    un, dun = vector_norm(u, jac)
    q_["u_norm"] = lin(un, (dun[:, None, :] if jac else None, U))
    if model.alpha_limits:
        dirs = polygon_directions(model.polygon_sides)
        pp, w, dpp, dw = alpha_polygon(u, v_rel, r, v, dirs, model.blend_speed, jac)
        if jac:
            PP = lin(pp, (dpp["u"], U), (dpp["v_rel"], VREL), (dpp["r"], R), (dpp["v"], V))
            W = lin(w, (dw[:, None, :], VREL))
        else:
            PP, W = Jet(pp), Jet(w[:, None])
        q_["alpha_proj"] = lin(w[:, None] * pp, (w, PP), (pp, W))
        q_["q_alpha_proj"] = lin(q[:, None] * pp, (q, PP), (pp, Q))
    return q_


def _buildup_drag(model, x, mach, rho, vm, temp, MACH, RHO, VM, TEMP, n, jac):
    """(C_D, S_ref) Jets of the zero-lift build-up (lvmdo.aero.buildup) at the nodes: C_D on the
    flight conditions, the static body geometry and (jet on) the nozzle exit area; S_ref = π
    d_max²/4 on the body's diameters."""
    body = model.body
    geo = x["body_geometry"]
    jet_on = model.jet_on
    # the structural pattern is evaluated at default inputs: no exit area (within any base)
    area = x["exit_area"] if jet_on and jac is not PATTERN else np.zeros(n)
    values = list(geo) + [area]
    cd, parts, pd = zero_lift_drag(body, mach, rho, vm, temp, jet_on=jet_on, values=values, jac=bool(jac))
    if not jac:
        return Jet(cd[:, None]), Jet(parts["s_ref"][:, None])
    names = body.parameter_names()[:-1]
    G = static("body_geometry", geo, n, jac)
    dcd = pd["cd"]
    terms = [(dcd["mach"], MACH), (dcd["rho"], RHO), (dcd["v_rel_mag"], VM), (dcd["T"], TEMP),
             (np.stack([dcd[p] for p in names], axis=1)[:, None, :], G)]
    if jet_on:
        terms.append((dcd["nozzle_exit_area"], independent("exit_area", area, jac)))
    ds = pd["s_ref"]
    S = lin(parts["s_ref"], (np.stack([ds[p] for p in names], axis=1)[:, None, :], G))
    return lin(cd, *terms), S


def _vacuum_thrust(model: AscentModel, x: dict, n: int, jac: bool) -> Jet:
    if model.thrust_table is not None:
        t_ign = x.get("ignition_time", np.zeros(1))
        val, der = model.thrust_table.evaluate(x["t_phase"] - t_ign[0])
        k = float(model.thrust_units)
        return lin(k * val, (k * der, independent("t_phase", x["t_phase"], jac)),
                   (-k * der[:, None], static("ignition_time", t_ign, n, jac)))
    if model.thrust_knots is not None:
        val, d_t, d_tb, d_k = piecewise_linear_thrust(x["t_phase"], x["t_duration"][0], x["thrust_knots"])
        return lin(val, (d_t, independent("t_phase", x["t_phase"], jac)),
                   (d_tb[:, None], static("t_duration", x["t_duration"], n, jac)),
                   (d_k[:, None, :], static("thrust_knots", x["thrust_knots"], n, jac)))
    return independent("thrust_vac", x["thrust_vac"], jac)


def rates(model: AscentModel, r, v, m, u, isp, thrust_vac=None, t_phase=0.0, **params):
    """(v̇ (3,), ṁ) of one state for explicit integration (guess, re-simulation): the same
    :func:`evaluate` at one node, no derivatives, pressure-corrected thrust floored at 0."""
    v_dot, m_dot = rates_nodes(model, np.reshape(r, (1, 3)), np.reshape(v, (1, 3)), m, np.reshape(u, (1, 3)), isp,
                               thrust_vac, t_phase, **params)
    return v_dot[0], float(m_dot[0])


def rates_nodes(model: AscentModel, r, v, m, u, isp, thrust_vac=None, t_phase=0.0, rates_only=True, **params):
    """(v̇ (n, 3), ṁ (n,)) of n states r, v, u (n, 3) at once (the guess flies its candidate kicks
    together): :func:`evaluate` at n nodes, no derivatives, pressure-corrected thrust floored at 0.
    Scalars and (1,) node inputs (m, isp, thrust_vac, t_phase, exit_area, cd, s_ref) are spread over
    the n nodes; the static inputs (thrust_knots, t_duration, ignition_time) are passed as they are.
    ``rates_only=False``: every quantity of :func:`evaluate` instead (the Jets of q, axial
    acceleration, α … along a flown history)."""
    n = r.shape[0]
    x = {"r": r, "v": v, "u": u}
    node = {"m": m, "isp": isp, "t_phase": t_phase, **({} if thrust_vac is None else {"thrust_vac": thrust_vac})}
    for k, val in params.items():
        if k in STATIC_INPUTS:
            x[k] = val if isinstance(val, np.ndarray) and val.ndim == 1 else np.reshape(np.asarray(val, float), (-1,))
        else:
            node[k] = val
    for k, val in node.items():
        val = np.asarray(val, float)
        x[k] = val if val.shape == (n,) else np.full(n, val.flat[0])
    out = evaluate(model, x, jac=False, floor_thrust=True, rates_only=rates_only)
    if not rates_only:
        return out
    return out["v_dot"].val, out["m_dot"].val[:, 0]


class AscentODEComp(om.ExplicitComponent):
    """The ascent ODE of :func:`evaluate` as one component, vectorised over ``num_nodes``.

    Options: ``num_nodes``, ``model`` (:class:`AscentModel`), ``extra_outputs`` (also the
    intermediate quantities g, v_rel, p, T, sos, drag, … — not needed by a phase).
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int)
        self.options.declare("model", types=AscentModel)
        self.options.declare("extra_outputs", default=False, types=bool)

    def setup(self):
        nn = self.options["num_nodes"]
        model = self.options["model"]
        self._inputs = model.input_names()
        self._outputs = model.output_names(self.options["extra_outputs"])
        n_knots = (model.thrust_knots or 0) + 1
        for name in self._inputs:
            if name in STATIC_INPUTS:
                units, desc = STATIC_INPUTS[name]
                self.add_input(name, val=_default(name, nn, n_knots, model), units=units, desc=desc)
            else:
                units, k, desc = INPUTS[name]
                shape = (nn, 3) if k == 3 else (nn,)
                self.add_input(name, val=_default(name, nn), shape=shape, units=units, desc=desc)
        k_poly = model.polygon_sides // 2
        for name in self._outputs:
            units, k, desc = OUTPUTS[name]
            k = k_poly if k is None else k
            self.add_output(name, shape=(nn, k) if k > 1 else (nn,), units=units, desc=desc)
        # sparsity from structure: evaluate's pattern mode composes which terms depend on which
        # inputs (every data-dependent local derivative full for its shape, model constants such as
        # the Earth-rotation matrix with their zeros), so an entry that vanishes at some inputs (a
        # thrust table's slope after burnout, dC_D/dM beyond the table, dT/dh above the NRLMSISE-00
        # table) is still declared; the values of the one node evaluated do not matter
        structure = evaluate(model, {name: _default(name, 1, n_knots, model) for name in self._inputs}, jac=PATTERN)
        self._pattern = {}
        for out in self._outputs:
            for wrt, mask in structure[out].d.items():
                if wrt not in self._inputs or not mask.any():
                    continue
                _, k, m = mask.shape
                a, b = np.nonzero(mask[0])
                node = np.repeat(np.arange(nn), len(a))
                rows = node * k + np.tile(a, nn)
                cols = np.tile(b, nn) + (0 if wrt in STATIC_INPUTS else node * m)
                self.declare_partials(out, wrt, rows=rows, cols=cols)
                self._pattern[out, wrt] = (a, b)

    def _x(self, inputs):
        return {name: inputs[name] for name in self._inputs}

    def compute(self, inputs, outputs):
        # IPOPT linearizes (almost) every point it evaluates (Vega PEO: 1754 of 1862 ODE runs), so
        # the values are computed with their Jacobians and these are kept for compute_partials at
        # the same inputs: one evaluation per point instead of two (not under complex step)
        x = self._x(inputs)
        real = not any(np.iscomplexobj(val) for val in x.values())
        q = evaluate(self.options["model"], x, jac=real)
        self._last = ({k: np.array(v) for k, v in x.items()}, q) if real else None
        for name in self._outputs:
            outputs[name] = q[name].val.reshape(outputs[name].shape)

    def compute_partials(self, inputs, partials):
        x = self._x(inputs)
        last = getattr(self, "_last", None)
        if last is not None and all(np.array_equal(last[0][k], v) for k, v in x.items()):
            q = last[1]
        else:
            q = evaluate(self.options["model"], x, jac=True)
        for (out, wrt), (a, b) in self._pattern.items():
            partials[out, wrt] = q[out].d[wrt][:, a, b].ravel()


def _default(name, nn, n_knots=2, model=None):
    """Plausible input values (also those of the structural pattern's evaluation): an ascending
    vehicle off the pad; the static inputs' (m,) values (``n_knots`` thrust knots, the model's
    body geometry)."""
    if name == "body_geometry":
        return model.body_defaults
    if name == "ignition_time":
        return np.zeros(1)
    if name == "thrust_knots":
        return np.ones(n_knots)
    if name in STATIC_INPUTS:
        return np.ones(1)
    if name == "r":
        return np.tile([R_EQUATOR + 1.0e4, 1.0e3, 2.0e3], (nn, 1))
    if name == "v":
        return np.tile([10.0, 500.0, 20.0], (nn, 1))
    if name == "u":
        return np.tile([1.0, 0.0, 0.0], (nn, 1))
    return np.ones(nn)
