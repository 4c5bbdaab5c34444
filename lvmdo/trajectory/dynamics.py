"""The ascent physics of a study as numpy functions, for explicit integration.

Used to build the initial guess (a simulated guided ascent), to re-integrate the optimal
controls after a solve and for the separated stages' descents. There is no second copy of the
physics here: the right-hand side is :func:`lvmdo.ode.fused.evaluate` — the functions the
OpenMDAO ODE composes — at one node, with the model each phase's ODE was built with (read from
the phase, so the two cannot disagree). The re-simulation still checks the collocation: it
integrates the solved controls explicitly (DOP853) instead of satisfying the Radau defects.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from lvmdo.atmosphere import atmosphere_function, density_scaled
from lvmdo.atmosphere.exponential import exponential_atmosphere
from lvmdo.atmosphere.nrlmsis_table import build_nrlmsis_table
from lvmdo.constants import G0
from lvmdo.ode.earth_relative import (
    altitude,
    relative_velocity,  # noqa: F401  (v − ω×r of one state or many)
    wind_velocity,
)
from lvmdo.ode.fused import STATIC_INPUTS, AscentModel, rates, rates_nodes
from lvmdo.propulsion.thrust_shape import piecewise_linear_thrust


def nrlmsis_table(environment, launch):
    """The NRLMSISE-00 corridor table of the study (built once per parameter set)."""
    return _nrlmsis_cached(environment.date, math.degrees(launch.latitude), math.degrees(launch.longitude),
                           environment.f107, environment.f107a, environment.ap)


@lru_cache(maxsize=8)
def _nrlmsis_cached(date, lat, lon, f107, f107a, ap):
    return build_nrlmsis_table(date, lat, lon, f107, f107a, ap)


def wind_toward(environment) -> float:
    """The azimuth (rad from north) the study's wind blows toward: its meteorological direction + π."""
    return float(environment.wind_direction + math.pi)


def wind_function(environment):
    """r (3,) -> the wind velocity (m/s, ECI) of the study (None without wind): the ascent ODE's
    :func:`lvmdo.ode.earth_relative.wind_velocity`, for the stages' descents."""
    if environment.wind_speed == 0.0:
        return None
    speed, toward = float(environment.wind_speed), wind_toward(environment)
    return lambda r: wind_velocity(np.reshape(r, (1, 3)), speed, toward, jac=False)[0][0]


def altitude_model(study) -> str:
    """The altitude the atmosphere, q and heat flux see: the height above the Earth model of the
    launch site, 'geodetic' (WGS-84 ellipsoid) for ``site_definition = "geodetic_oblate"``,
    else 'spherical' (|r| − R_e, Eq 4.41)."""
    return "geodetic" if study.launch.site_definition == "geodetic_oblate" else "spherical"


def altitude_function(study):
    """h(r) (m) over the study's Earth model (:func:`altitude_model`): a float for one position
    (3,), an array (n,) for positions (n, 3)."""
    model = altitude_model(study)

    def height(r):
        if np.ndim(r) == 2:
            return altitude(r, model, jac=False)[0]
        return float(altitude(np.reshape(r, (1, 3)), model, jac=False)[0][0])

    return height


def atmosphere_model(environment, launch=None):
    """The study's atmosphere ``h -> (rho, p, T, sos, d/dh …)``, vectorised (the ODE's function,
    its density times ``density_scale``)."""
    table = nrlmsis_table(environment, launch) if environment.atmosphere == "nrlmsis" else None
    return density_scaled(atmosphere_function(environment.atmosphere, table, environment.rho0,
                                              environment.scale_height), environment.density_scale)


def exponential_density(rho0: float, scale_height: float):
    """ρ(h) of the exponential atmosphere (Eq 4.41)."""
    return lambda h: exponential_atmosphere(h, rho0, scale_height)[0]


_CACHED = {}


def _shared_cached(environment, launch):
    """One :func:`_last_scalar_cached` model per atmosphere, shared by ρ(h), p(h), a(h)."""
    table = nrlmsis_table(environment, launch) if environment.atmosphere == "nrlmsis" else None
    key = (environment.atmosphere, id(table), environment.rho0, environment.scale_height, environment.density_scale)
    if key not in _CACHED:
        _CACHED[key] = (table, _last_scalar_cached(atmosphere_model(environment, launch)))  # holds table
    return _CACHED[key][1]


def _last_scalar_cached(model):
    """``model`` that remembers its last scalar call: the guess asks for ρ, p and the speed of
    sound at the same h (three calls, one evaluation)."""
    last = {}

    def evaluate(h):
        if np.ndim(h):
            return model(h)
        key = float(h)
        if last.get("h") != key:
            last["h"], last["out"] = key, model(np.atleast_1d(key))
        return last["out"]

    return evaluate


def _column(model, k):
    """Column k of ``model(h)`` for a scalar h (as float) or an array h."""
    return lambda h: model(h)[k] if np.ndim(h) else float(model(h)[k][0])


def density_function(environment, launch=None):
    """A numpy ρ(h) for the study's atmosphere (the ODE's model)."""
    return _column(_shared_cached(environment, launch), 0)


def pressure_function(environment, launch=None):
    return _column(_shared_cached(environment, launch), 1)


def sos_function(environment, launch=None):
    """Speed of sound a(h) (m/s) of the study's atmosphere, as the ODE's atmosphere."""
    return _column(_shared_cached(environment, launch), 3)


@dataclass(frozen=True)
class PhaseForces:
    """One phase's physics: the :class:`lvmdo.ode.fused.AscentModel` of its ODE and the values of
    its parameters (constant thrust and mass flow, Isp, exit area, C_D, S_ref, thrust knots)."""

    model: object
    thrust_vac: float = 0.0
    mdot: float = 0.0
    isp: float = 1.0
    exit_area: float = 0.0
    cd: float = 0.0
    s_ref: float = 0.0
    #: piecewise-linear thrust: knot values (N) and the burn time (s)
    knots: object = None
    burn_time: float = 0.0
    #: drag from geometry: the body_geometry values (m) of the phase's body
    body: object = None

    @cached_property
    def params(self) -> dict:
        """The model's other inputs at one node, as arrays (built once)."""
        m = self.model
        out = {"exit_area": self.exit_area} if m.needs_exit_area else {}
        if m.aero and m.body is not None:
            out["body_geometry"] = self.body
        elif m.aero:
            out["s_ref"] = self.s_ref
            if m.cd_table is None:
                out["cd"] = self.cd
        if m.thrust_knots is not None:
            out.update(thrust_knots=self.knots, t_duration=self.burn_time)
        return {k: np.reshape(np.asarray(v, float), (-1,)) for k, v in out.items()}

    def node_inputs(self, n: int) -> dict:
        """The constant inputs of n nodes (Isp, T_vac of constant thrust, :attr:`params`) as (n,)
        arrays, kept per n (the guess evaluates its flights at a few n many times)."""
        cache = self.__dict__.setdefault("_node_inputs", {})
        if n not in cache:
            thrust = _thrust_input(self)
            vals = {"isp": self.isp, **({} if thrust is None else {"thrust_vac": thrust})}
            cache[n] = {k: np.full(n, float(v)) for k, v in vals.items()}
            cache[n].update({k: v if k in STATIC_INPUTS else np.full(n, v[0]) for k, v in self.params.items()})
        return cache[n]


def vacuum_thrust(forces: PhaseForces, t_phase):
    """(T_vac, ṁ) of a phase ``t_phase`` s after its start: its thrust table, its piecewise-linear
    thrust (Sec 5.2.1) or constants (Eq 4.9); floats for a float ``t_phase``, arrays for an array."""
    m = forces.model
    if m.thrust_table is not None:
        thrust = m.thrust_units * m.thrust_table(t_phase)
    elif m.thrust_knots is not None:
        thrust = piecewise_linear_thrust(t_phase, forces.burn_time, forces.knots)[0]
    else:
        return forces.thrust_vac, forces.mdot
    thrust = float(thrust) if np.ndim(t_phase) == 0 else np.asarray(thrust, float)
    return thrust, thrust / (forces.isp * G0)


def _thrust_input(forces: PhaseForces):
    """The constant T_vac input of the phase's model, or None (thrust table or knots at t_phase)."""
    m = forces.model
    return None if m.thrust_table is not None or m.thrust_knots is not None else forces.thrust_vac


def state_derivative(r, v, m, u, forces: PhaseForces, t_phase=0.0):
    """(ṙ, v̇, ṁ) for one state (r, v, m) and thrust direction u (Eqs 4.1, 4.2, 4.9):
    :func:`lvmdo.ode.fused.rates` of the phase's model; ``t_phase`` (s since the phase start)
    reads a thrust table or the thrust knots."""
    v_dot, m_dot = rates(forces.model, r, v, m, u, forces.isp, _thrust_input(forces), t_phase, **forces.params)
    return v, v_dot, m_dot


def state_derivatives(y, u, forces: PhaseForces, t_phase=0.0):
    """ẏ (n, 7) of n states y = (r, v, m) (n, 7) with thrust directions u (n, 3) at once: the same
    :func:`lvmdo.ode.fused.evaluate` at n nodes (:func:`lvmdo.ode.fused.rates_nodes`)."""
    v_dot, m_dot = rates_nodes(forces.model, y[:, :3], y[:, 3:6], y[:, 6], u, t_phase=t_phase,
                               **forces.node_inputs(len(y)))
    return np.concatenate([y[:, 3:6], v_dot, m_dot[:, None]], axis=1)


def phase_forces(study, tp) -> list[PhaseForces]:
    """The numpy force models of every phase of a built problem: each phase's ODE model and
    parameter values, read from the Dymos phase (guess and re-simulation)."""
    out = []
    for name, plan in zip(tp.phase_names, tp.plan.phases):
        phase = tp.phase(name)
        kw = dict(phase.options["ode_init_kwargs"])
        kw.pop("extra_outputs", None)
        kw["alpha_limits"] = False  # the rates only
        par = phase.parameter_options

        def val(key, default=0.0):
            return float(np.ravel(par[key]["val"])[0]) if key in par else default

        shape = getattr(plan, "thrust_shape", None)
        out.append(PhaseForces(AscentModel(**kw), thrust_vac=val("thrust_vac", plan.thrust_vac), mdot=plan.mdot,
                               isp=val("isp", plan.isp), exit_area=val("exit_area"), cd=val("cd"),
                               s_ref=val("s_ref"),
                               # the plan's knots: a design replaces the plan by the optimal vehicle's
                               # (the parameter option's val is only its initial value)
                               knots=None if shape is None else np.asarray(shape.knots, float),
                               burn_time=0.0 if shape is None else shape.burn_time,
                               body=None if plan.body is None else np.asarray(plan.body.values()[:-1], float)))
    return out
