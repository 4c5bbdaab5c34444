"""The ascent equations of motion in plain numpy, for explicit integration.

Used to build the initial guess (a simulated guided ascent) and to re-integrate the optimal
controls after a solve. Same physics as :class:`lvmdo.ode.AscentODE` (thesis Eqs 4.1, 4.2,
4.9, 4.15–4.16, 4.21, 4.41), written independently so the re-simulation also checks the
collocation model.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from lvmdo.constants import G0, MU_EARTH, OMEGA_EARTH, R_EQUATOR

OMEGA_VEC = np.array([0.0, 0.0, OMEGA_EARTH])


def exponential_density(rho0: float, scale_height: float):
    def density(h):
        if np.ndim(h) == 0:
            return rho0 * math.exp(-h / scale_height)
        return rho0 * np.exp(-np.asarray(h) / scale_height)

    return density


def nrlmsis_table(environment, launch):
    """The NRLMSISE-00 corridor table of the study (built once per parameter set)."""
    import math as _m

    return _nrlmsis_cached(environment.date, _m.degrees(launch.latitude), _m.degrees(launch.longitude),
                           environment.f107, environment.f107a, environment.ap)


@lru_cache(maxsize=8)
def _nrlmsis_cached(date, lat, lon, f107, f107a, ap):
    from lvmdo.atmosphere.nrlmsis_table import build_nrlmsis_table

    return build_nrlmsis_table(date, lat, lon, f107, f107a, ap)


def _vector_model(environment, launch):
    """The study's tabulated atmosphere as a vectorised h -> (rho, p, ...) function, or None."""
    if environment.atmosphere == "nrlmsis":
        return _shared_cached(nrlmsis_table(environment, launch).evaluate)
    if environment.atmosphere == "us76":
        from lvmdo.atmosphere.us76 import us76

        return _shared_cached(us76)
    return None


_CACHED = {}


def _shared_cached(model):
    """One :func:`_last_scalar_cached` wrapper per model function, shared by ρ(h), p(h), a(h)."""
    key = (getattr(model, "__self__", None) and id(model.__self__), getattr(model, "__func__", model))
    if key not in _CACHED:
        _CACHED[key] = (model, _last_scalar_cached(model))  # holds model: the id stays unique
    return _CACHED[key][1]


def _last_scalar_cached(model):
    """``model`` that remembers its last scalar call: one right-hand side of the equations of
    motion asks for ρ, p and the speed of sound at the same h (three calls, one evaluation)."""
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
    """A numpy ρ(h) for the study's atmosphere (same model the ODE uses)."""
    model = _vector_model(environment, launch)
    if model is not None:
        return _column(model, 0)
    return exponential_density(environment.rho0, environment.scale_height)


def pressure_function(environment, launch=None):
    model = _vector_model(environment, launch)
    if model is not None:
        return _column(model, 1)
    from lvmdo.constants import P0_SEA_LEVEL

    H = environment.scale_height
    return lambda h: P0_SEA_LEVEL * np.exp(-np.asarray(h) / H)


def sos_function(environment, launch=None):
    """Speed of sound a(h) (m/s) of the study's atmosphere, as the ODE's atmosphere component."""
    model = _vector_model(environment, launch)
    if model is not None:
        return _column(model, 3)
    from lvmdo.constants import GAMMA_AIR, R_AIR, T0_SEA_LEVEL

    a0 = math.sqrt(GAMMA_AIR * R_AIR * T0_SEA_LEVEL)
    return lambda h: a0


@dataclass(frozen=True)
class PhaseForces:
    """What one phase needs to evaluate forces: propulsion and aero constants."""

    thrust_vac: float
    mdot: float
    exit_area: float
    cd: float
    s_ref: float
    aero: bool
    pressure_corrected: bool = False
    #: solid-motor thrust table of one unit (T_vac(t_phase)), units burning, vacuum Isp (s)
    table: object = None
    table_units: int = 0
    isp: float = 0.0
    #: C_D(Mach) table (replaces cd) and speed of sound a(h)
    cd_table: object = None
    sos: object = None
    #: piecewise-linear T_vac(t_phase) of a designed solid stage (total), replaces thrust_vac
    thrust_shape: object = None


def gravity(r: np.ndarray) -> np.ndarray:
    """Newtonian gravity −μ r/|r|³ (Eq 4.21); r of shape (3,) or (n, 3)."""
    rn = np.linalg.norm(r, axis=-1, keepdims=True)
    return -MU_EARTH * r / rn**3


def relative_velocity(r, v):
    """v − ω×r for a single state (Eq 4.16), written out (np.cross is slow for one vector)."""
    return np.array([v[0] + OMEGA_EARTH * r[1], v[1] - OMEGA_EARTH * r[0], v[2]])


def vacuum_thrust(forces: PhaseForces, t_phase: float) -> tuple[float, float]:
    """(T_vac, ṁ) of a phase ``t_phase`` s after its start: its thrust table, its piecewise-linear
    thrust (Sec 5.2.1) or constants (Eq 4.9)."""
    if forces.table is not None:
        thrust = forces.table_units * float(forces.table(t_phase))
        return thrust, thrust / (forces.isp * G0)
    if forces.thrust_shape is not None:
        thrust = float(forces.thrust_shape(t_phase))
        return thrust, thrust / (forces.isp * G0)
    return forces.thrust_vac, forces.mdot


def state_derivative(r, v, m, u, forces: PhaseForces, density, pressure, earth_radius=R_EQUATOR, t_phase=0.0):
    """(ṙ, v̇, ṁ) for one state (r, v, m) and unit thrust direction u (Eqs 4.1, 4.2, 4.9);
    ``t_phase`` (s since the phase start) reads a thrust table."""
    rn = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
    h = rn - earth_radius
    thrust, mdot = vacuum_thrust(forces, t_phase)
    if forces.pressure_corrected and thrust > 0:
        thrust = max(thrust - float(pressure(h)) * forces.exit_area, 0.0)
    acc = (-MU_EARTH / rn**3) * r + (thrust / m) * u
    if forces.aero and (forces.cd > 0 or forces.cd_table is not None):
        v_rel = relative_velocity(r, v)
        vr = math.sqrt(v_rel[0] ** 2 + v_rel[1] ** 2 + v_rel[2] ** 2)
        cd = forces.cd if forces.cd_table is None else float(forces.cd_table(vr / forces.sos(h)))
        acc = acc - (0.5 * float(density(h)) * cd * forces.s_ref * vr / m) * v_rel
    return v, acc, -mdot


def phase_forces(study, plan) -> list[PhaseForces]:
    """The numpy force models of every phase of a flight plan (guess and re-simulation)."""
    from lvmdo.trajectory.builder import phase_aero

    sos = sos_function(study.environment, study.launch)
    corrected = any(p.exit_area > 0 for p in plan.phases)
    out = []
    for p, spec in zip(plan.phases, study.phases):
        cd, s_ref, table = phase_aero(study, spec)
        out.append(PhaseForces(p.thrust_vac, p.mdot, p.exit_area, cd, s_ref, spec.aero, pressure_corrected=corrected,
                               table=p.table, table_units=p.table_units, isp=p.isp, cd_table=table, sos=sos,
                               thrust_shape=getattr(p, "thrust_shape", None)))
    return out

