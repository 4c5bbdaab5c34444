"""The ascent equations of motion in plain numpy, for explicit integration.

Used to build the initial guess (a simulated guided ascent) and to re-integrate the optimal
controls after a solve. Same physics as :class:`lvmdo.ode.AscentODE` (thesis Eqs 4.1, 4.2,
4.9, 4.15–4.16, 4.21, 4.41), written independently so the re-simulation also checks the
collocation model.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvmdo.constants import G0, MU_EARTH, OMEGA_EARTH, R_EQUATOR

OMEGA_VEC = np.array([0.0, 0.0, OMEGA_EARTH])


def exponential_density(rho0: float, scale_height: float):
    def density(h):
        return rho0 * np.exp(-np.asarray(h) / scale_height)

    return density


def density_function(environment):
    """A numpy ρ(h) for the study's atmosphere (same model the ODE uses)."""
    if environment.atmosphere == "us76":
        from lvmdo.atmosphere.us76 import us76_density

        return us76_density
    return exponential_density(environment.rho0, environment.scale_height)


def pressure_function(environment):
    if environment.atmosphere == "us76":
        from lvmdo.atmosphere.us76 import us76_pressure

        return us76_pressure
    from lvmdo.constants import P0_SEA_LEVEL

    H = environment.scale_height
    return lambda h: P0_SEA_LEVEL * np.exp(-np.asarray(h) / H)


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


def gravity(r: np.ndarray) -> np.ndarray:
    """Newtonian gravity −μ r/|r|³ (Eq 4.21); r of shape (3,) or (n, 3)."""
    rn = np.linalg.norm(r, axis=-1, keepdims=True)
    return -MU_EARTH * r / rn**3


def state_derivative(r, v, m, u, forces: PhaseForces, density, pressure, earth_radius=R_EQUATOR):
    """(ṙ, v̇, ṁ) for state (r, v, m) and unit thrust direction u."""
    h = np.linalg.norm(r) - earth_radius
    thrust = forces.thrust_vac
    if forces.pressure_corrected and thrust > 0:
        thrust = max(thrust - pressure(h) * forces.exit_area, 0.0)
    acc = gravity(r) + thrust * u / m
    if forces.aero and forces.cd > 0:
        v_rel = v - np.cross(OMEGA_VEC, r)
        acc = acc - 0.5 * density(h) * forces.cd * forces.s_ref * np.linalg.norm(v_rel) * v_rel / m
    return v, acc, -forces.mdot


def relative_velocity(r, v):
    return v - np.cross(OMEGA_VEC, r)


def isp_of(forces: PhaseForces) -> float:
    return forces.thrust_vac / (forces.mdot * G0) if forces.mdot > 0 else float("inf")
