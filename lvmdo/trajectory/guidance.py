"""Steering laws of the guided-ascent guess (:mod:`lvmdo.trajectory.guess`), vectorised over the
candidate flights that the kick search flies together.

Every function takes n states as rows — positions r, velocities v (n, 3), masses m (n,) — and
returns n thrust directions (n, 3): the pitch-over / gravity turn of the lower phases, the
velocity-to-be-gained steering of the guided burns onto a target orbit (:class:`TargetOrbit`) and
the turn toward the air-relative velocity that keeps α and qα inside the phase's limits.
"""
from __future__ import annotations

import copy
import math

import numpy as np

from lvmdo.constants import MU_EARTH
from lvmdo.ode.earth_relative import relative_velocity
from lvmdo.trajectory.targets import target_elements, transfer_radii

VERTICAL_TIME = 10.0  # s of vertical rise before the kick
KICK_TIME = 10.0  # s over which the kick is applied
#: s of vertical rise before a pitch-over flown at the α limit (a first phase with α / qα limits):
#: the turn rate T sin α / (m v) is what the limit allows, so the pitch-over must start at low speed
#: (measured on Vega PEO: 4 s falls over for kicks ≥ 15°, 7 s lofts the ascent to a 500 km Z9 cut-off)
PITCH_OVER_TIME = 5.0


def norm(x):
    """|x| of vectors x (..., 3)."""
    return np.sqrt((x * x).sum(-1))


def unit(x):
    """x / |x| of vectors x (..., 3); a zero vector stays zero."""
    n = norm(x)
    return x / np.where(n > 0, n, 1.0)[..., None]


def dot(a, b):
    """a · b of vectors (..., 3), row by row."""
    return (a * b).sum(-1)


class TargetOrbit:
    """Target orbit geometry for steering: plane normal, periapsis direction, p, e."""

    def __init__(self, study, r0):
        a, e, inc, raan, argp = target_elements(study.target)
        self.a, self.e = a, e
        self.p = a * (1 - e * e)
        lat = study.launch.latitude
        rhat = unit(r0)
        if inc is not None and raan is not None:
            self.n = np.array([math.sin(raan) * math.sin(inc), -math.cos(raan) * math.sin(inc), math.cos(inc)])
        else:
            # plane through the site with the launch azimuth of Eq A.5 (northbound ascending launch)
            i = inc if inc is not None else abs(lat)
            s = np.clip(math.cos(i) / max(math.cos(lat), 1e-9), -1.0, 1.0)
            az = math.asin(s)
            east = unit(np.cross([0.0, 0.0, 1.0], rhat))
            north = np.cross(rhat, east)
            d = math.cos(az) * north + math.sin(az) * east
            self.n = unit(np.cross(rhat, d))
        nx, ny, nz = self.n
        self._cross_t = np.array([[0.0, nz, -ny], [-nz, 0.0, nx], [ny, -nx, 0.0]])  # n × r = r @ _cross_t
        if argp is not None and inc is not None and raan is not None and e > 1e-6:
            node = np.array([math.cos(raan), math.sin(raan), 0.0])
            self.pdir = math.cos(argp) * node + math.sin(argp) * np.cross(self.n, node)
        else:
            self.pdir = None  # free periapsis: inject at periapsis wherever the vehicle is

    def downrange(self, r):
        """The in-plane horizontal direction n × r / |n × r| at positions r (3,) or (n, 3)."""
        return unit(r @ self._cross_t)

    def desired(self, r):
        """Target radius and velocity at the in-plane direction of r (3,)."""
        rp = r - np.dot(r, self.n) * self.n
        er = unit(rp)
        if self.pdir is None:
            radius = self.p / (1 + self.e)
            speed = math.sqrt(MU_EARTH / self.p) * (1 + self.e)
            return radius, speed * unit(np.cross(self.n, er))
        q = np.cross(self.n, self.pdir)
        theta = math.atan2(np.dot(er, q), np.dot(er, self.pdir))
        radius = self.p / (1 + self.e * math.cos(theta))
        k = math.sqrt(MU_EARTH / self.p)
        return radius, k * (-math.sin(theta) * self.pdir + (self.e + math.cos(theta)) * q)

    @property
    def energy(self):
        return -MU_EARTH / (2 * self.a)

    def with_radii(self, r_p: float, r_a: float) -> "TargetOrbit":
        """The orbit of periapsis / apoapsis radii ``r_p``, ``r_a`` in the same plane, periapsis free
        (a transfer orbit, Eqs 4.99–4.100)."""
        out = copy.copy(self)
        out.a, out.e = 0.5 * (r_p + r_a), (r_a - r_p) / (r_a + r_p)
        out.p, out.pdir = out.a * (1 - out.e * out.e), None
        return out


def phase_targets(study, target: TargetOrbit) -> list[TargetOrbit]:
    """The orbit each phase's guidance flies toward: the orbit of the first phase from this one on
    that has one (``[[phases]] orbit``, a transfer orbit), else the study's target. A transfer
    orbit with only a minimum perigee is aimed at that minimum (the thesis's first-step optimum,
    Sec 4.3.5, has its perigee there)."""
    out, nxt = [], target
    for spec in reversed(study.phases):
        if spec.orbit is not None:
            nxt = target.with_radii(*transfer_radii(spec.orbit, study.target))
        out.append(nxt)
    return list(reversed(out))


def radial_guidance(r, v, m, thrust, mdot, isp_g0, r_target, target):
    """Upper-stage steering onto the target orbit's periapsis radius, for states (n, 3) / (n,)
    (``mdot`` > 0: the caller floors it).

    Radial channel: the linear-acceleration law that reaches radius ``r_target`` with zero
    radial speed at the time-to-go (from the rocket equation on the missing speed); gravity
    minus centrifugal acceleration is added. The rest of the thrust is horizontal in the
    target plane. Flown until the target orbit energy is reached.
    """
    rn = norm(r)
    up = r / rn[:, None]
    v_r = dot(v, up)
    horiz = target.downrange(r)
    v_h = dot(v, horiz)
    v_need = np.sqrt(np.maximum(2.0 * (target.energy + MU_EARTH / rn), 0.0))
    dv = np.maximum(v_need - norm(v), 0.0)
    tgo = np.maximum(m / mdot * (1.0 - np.exp(-dv / isp_g0)), 10.0)  # mdot > 0
    a_kin = (6.0 * (r_target - rn) - 4.0 * v_r * tgo) / tgo**2
    a_r = a_kin + MU_EARTH / rn**2 - v_h**2 / rn
    s = np.minimum(np.maximum(a_r / np.maximum(thrust / m, 1e-9), -1.0), 1.0)
    return s[:, None] * up + np.sqrt(1 - s * s)[:, None] * horiz


def lower_stage_steering(t, r, v, kick, target, pitch_over: bool):
    """Vertical rise, pitch-over and gravity turn at mission times t (n,) for kicks (n,) (rad).

    Ramp kick: the thrust turns ``kick`` from vertical into the target plane over KICK_TIME s after
    VERTICAL_TIME s, then follows the air-relative velocity (α = 0). ``pitch_over``: after
    PITCH_OVER_TIME s the vehicle turns at the α limit (:func:`limit_alpha` clips the direction
    asked for here) until its air-relative flight path is ``kick`` from vertical, then the gravity
    turn.
    """
    up = unit(r)
    e_v = unit(relative_velocity(r, v))
    if pitch_over:
        path_angle = np.arccos(np.minimum(np.maximum(dot(e_v, up), -1.0), 1.0))
        u = np.where((path_angle < kick)[:, None], unit(e_v + target.downrange(r)), e_v)
    else:
        ang = kick * (t - VERTICAL_TIME) / KICK_TIME
        ramp = np.cos(ang)[:, None] * up + np.sin(ang)[:, None] * target.downrange(r)
        u = np.where((t < VERTICAL_TIME + KICK_TIME)[:, None], ramp, e_v)
    return np.where((t < (PITCH_OVER_TIME if pitch_over else VERTICAL_TIME))[:, None], up, u)


def limit_alpha(u, r, v, limits, density, height):
    """Turn the directions u (n, 3) toward the air-relative velocity so that α ≤ α_max and
    q α ≤ (q α)_max (the phase's path constraints, Eqs 4.81–4.83), so the guess starts feasible in
    them; ``density(height(r))`` is the study's ρ at positions r (n, 3)."""
    if limits is None or (limits.alpha_max is None and limits.q_alpha_max is None):
        return u
    v_rel = relative_velocity(r, v)
    speed = norm(v_rel)
    e_v = v_rel / np.where(speed > 0, speed, 1.0)[:, None]
    alpha_lim = np.full(len(u), limits.alpha_max if limits.alpha_max is not None else math.pi)
    if limits.q_alpha_max is not None:
        q = 0.5 * density(height(r)) * speed * speed
        alpha_lim = np.where(q > 0, np.minimum(alpha_lim, limits.q_alpha_max / np.where(q > 0, q, 1.0)), alpha_lim)
    alpha_lim = alpha_lim * 0.9  # inside the bound
    cos_a = np.minimum(np.maximum(dot(u, e_v), -1.0), 1.0)
    alpha = np.arccos(cos_a)
    perp = u - cos_a[:, None] * e_v
    n = norm(perp)
    turned = np.cos(alpha_lim)[:, None] * e_v + np.sin(alpha_lim)[:, None] * perp / np.where(n < 1e-12, 1.0, n)[:, None]
    turned = np.where((n < 1e-12)[:, None], e_v, turned)
    return np.where(((speed < 1.0) | (alpha <= alpha_lim))[:, None], u, turned)


def heat_flux(r, v, density, height):
    """Free-molecular heat flux q v_rel = ρ v_rel³ / 2 (W/m², Eq 4.39) at positions / velocities
    (n, 3), ρ at the altitude ``height(r)`` over the study's Earth model."""
    speed = norm(relative_velocity(r, v))
    return 0.5 * density(height(r)) * speed**3
