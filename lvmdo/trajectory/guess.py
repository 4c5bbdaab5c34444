"""Initial guesses, generated from the study alone (the user gives none).

``guided_ascent`` (default) flies the vehicle in an explicit simulation: vertical rise, a
pitch-over kick in the target plane, a gravity turn through the lower phases, then
velocity-to-be-gained steering onto the target orbit in the last phase, stopping when the
orbit energy is reached. The kick angle is picked by a short search that maximises the
simulated final mass. ``linear`` is a straight line from the launch state to the target-orbit
state; ``thesis_constant`` is the thesis's constant guess (Sec 4.2.4), kept for comparison.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lvmdo.constants import MU_EARTH, R_EQUATOR
from lvmdo.trajectory.dynamics import (density_function, phase_forces, pressure_function, relative_velocity,
                                      state_derivative, vacuum_thrust)
from lvmdo.trajectory.targets import target_elements

VERTICAL_TIME = 10.0  # s of vertical rise before the kick
KICK_TIME = 10.0  # s over which the kick is applied
DT = 2.0  # s, RK4 step of the guess simulation


@dataclass
class PhaseHistory:
    t: np.ndarray
    r: np.ndarray
    v: np.ndarray
    m: np.ndarray
    u: np.ndarray


def _unit(x):
    n = math.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
    return x / n if n > 0 else x


def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


class TargetOrbit:
    """Target orbit geometry for steering: plane normal, periapsis direction, p, e."""

    def __init__(self, study, r0):
        a, e, inc, raan, argp = target_elements(study.target)
        self.a, self.e = a, e
        self.p = a * (1 - e * e)
        lat = study.launch.latitude
        rhat = _unit(r0)
        if inc is not None and raan is not None:
            self.n = np.array([math.sin(raan) * math.sin(inc), -math.cos(raan) * math.sin(inc), math.cos(inc)])
        else:
            # plane through the site with the launch azimuth of Eq A.5 (northbound ascending launch)
            i = inc if inc is not None else abs(lat)
            s = np.clip(math.cos(i) / max(math.cos(lat), 1e-9), -1.0, 1.0)
            az = math.asin(s)
            east = _unit(np.cross([0.0, 0.0, 1.0], rhat))
            north = np.cross(rhat, east)
            d = math.cos(az) * north + math.sin(az) * east
            self.n = _unit(np.cross(rhat, d))
        if argp is not None and inc is not None and raan is not None and e > 1e-6:
            node = np.array([math.cos(raan), math.sin(raan), 0.0])
            self.pdir = math.cos(argp) * node + math.sin(argp) * np.cross(self.n, node)
        else:
            self.pdir = None  # free periapsis: inject at periapsis wherever the vehicle is

    def downrange(self, r):
        return _unit(_cross(self.n, r))

    def desired(self, r):
        """Target radius and velocity at the in-plane direction of r."""
        rp = r - np.dot(r, self.n) * self.n
        er = _unit(rp)
        if self.pdir is None:
            radius = self.p / (1 + self.e)
            speed = math.sqrt(MU_EARTH / self.p) * (1 + self.e)
            return radius, speed * _unit(np.cross(self.n, er))
        q = np.cross(self.n, self.pdir)
        theta = math.atan2(np.dot(er, q), np.dot(er, self.pdir))
        radius = self.p / (1 + self.e * math.cos(theta))
        k = math.sqrt(MU_EARTH / self.p)
        return radius, k * (-math.sin(theta) * self.pdir + (self.e + math.cos(theta)) * q)

    @property
    def energy(self):
        return -MU_EARTH / (2 * self.a)


def _radial_guidance(r, v, m, thrust, mdot, isp_g0, r_target, target):
    """Upper-stage steering onto the target orbit's periapsis radius.

    Radial channel: the linear-acceleration law that reaches radius ``r_target`` with zero
    radial speed at the time-to-go (from the rocket equation on the missing speed); gravity
    minus centrifugal acceleration is added. The rest of the thrust is horizontal in the
    target plane. Flown until the target orbit energy is reached.
    """
    rn = np.linalg.norm(r)
    up = r / rn
    v_r = np.dot(v, up)
    horiz = target.downrange(r)
    v_h = np.dot(v, horiz)
    v_need = math.sqrt(max(2.0 * (target.energy + MU_EARTH / rn), 0.0))
    dv = max(v_need - np.linalg.norm(v), 0.0)
    tgo = max(m / mdot * (1.0 - math.exp(-dv / isp_g0)), 10.0) if mdot > 0 else 10.0
    a_kin = (6.0 * (r_target - rn) - 4.0 * v_r * tgo) / tgo**2
    a_r = a_kin + MU_EARTH / rn**2 - v_h**2 / rn
    s = float(np.clip(a_r / max(thrust / m, 1e-9), -1.0, 1.0))
    return s * up + math.sqrt(1 - s * s) * horiz


def _limit_alpha(u, y, limits, density):
    """Turn u toward the air-relative velocity so that α ≤ α_max and q α ≤ (q α)_max (the
    phase's path constraints, Eqs 4.81–4.83), so the guess starts feasible in them."""
    if limits is None or (limits.alpha_max is None and limits.q_alpha_max is None):
        return u
    r, v = y[:3], y[3:6]
    v_rel = relative_velocity(r, v)
    speed = float(np.linalg.norm(v_rel))
    if speed < 1.0:
        return u
    e_v = v_rel / speed
    alpha_lim = limits.alpha_max if limits.alpha_max is not None else math.pi
    if limits.q_alpha_max is not None:
        q = 0.5 * float(density(np.linalg.norm(r) - R_EQUATOR)) * speed * speed
        if q > 0:
            alpha_lim = min(alpha_lim, limits.q_alpha_max / q)
    alpha_lim *= 0.9  # inside the bound
    cos_a = float(np.clip(np.dot(u, e_v), -1.0, 1.0))
    alpha = math.acos(cos_a)
    if alpha <= alpha_lim:
        return u
    perp = u - cos_a * e_v
    n = np.linalg.norm(perp)
    if n < 1e-12:
        return e_v
    return math.cos(alpha_lim) * e_v + math.sin(alpha_lim) * perp / n


def _rk4(f, y, dt):
    """One RK4 step of y' = f(y, τ) with τ ∈ {0, dt/2, dt} the time into the step."""
    k1 = f(y, 0.0)
    k2 = f(y + 0.5 * dt * k1, 0.5 * dt)
    k3 = f(y + 0.5 * dt * k2, 0.5 * dt)
    k4 = f(y + dt * k3, dt)
    return y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def _ends_at_apogee(tp, k) -> bool:
    """A free coast followed by the last (guided) burn is flown to the apogee of its arc:
    the suborbital coast of a nonapsidal injection (Taurus) or a transfer-orbit coast."""
    plan = tp.plan.phases[k]
    return plan.is_coast and plan.duration is None and k == len(tp.plan.phases) - 2


def simulate_guided_ascent(study, tp, kick: float) -> tuple[list[PhaseHistory], float, bool]:
    """Fly the guidance law with pitch kick ``kick`` (rad); return histories, final mass, reached."""
    target = TargetOrbit(study, tp.r0)
    density = density_function(study.environment, study.launch)
    pressure = pressure_function(study.environment, study.launch)
    forces = phase_forces(study, tp.plan)
    y = np.concatenate([tp.r0, tp.v0, [tp.plan.lift_off_mass]])
    t, out, reached = 0.0, [], False
    last = len(tp.plan.phases) - 1
    r_ground = np.linalg.norm(tp.r0) - 1.0  # below the pad: crashed (the pad may sit below R_e)
    for k, (plan, fk) in enumerate(zip(tp.plan.phases, forces)):
        t_start = t
        t_end = t + plan.max_duration
        if plan.is_coast and plan.duration is None and not _ends_at_apogee(tp, k):
            t_end = t + plan.duration_bounds[0]  # separation coasts: shortest allowed
        # guidance in the last phase and in every exo-atmospheric burn after the first phase
        guided = k == last or (k > 0 and not plan.is_coast and not study.phases[k].aero)
        apogee_stop = _ends_at_apogee(tp, k)

        r_target = target.p / (1 + target.e)

        limits = study.phases[k].constraints

        def steer_free(tt, yy, t_start=t_start, fk=fk):
            r, v = yy[:3], yy[3:6]
            up = _unit(r)
            if guided:
                thrust, mdot = vacuum_thrust(fk, tt - t_start)
                return _radial_guidance(r, v, yy[6], max(thrust, 1.0), max(mdot, 1e-9),
                                        max(thrust, 1.0) / max(mdot, 1e-9), r_target, target)
            if tt < VERTICAL_TIME:
                return up
            if tt < VERTICAL_TIME + KICK_TIME:
                ang = kick * (tt - VERTICAL_TIME) / KICK_TIME
                return math.cos(ang) * up + math.sin(ang) * target.downrange(r)
            return _unit(relative_velocity(r, v))

        def steer(tt, yy, limits=limits, steer_free=steer_free):
            return _limit_alpha(steer_free(tt, yy), yy, limits, density)

        ts, ys, us = [t], [y.copy()], [steer(t, y)]
        while t < t_end - 1e-9:
            dt = min(DT, t_end - t)
            t0 = t

            def f(yy, tau):
                u = steer(t0, yy)  # steering held over the step (as before), thrust table read at t
                rd, vd, md = state_derivative(yy[:3], yy[3:6], yy[6], u, fk, density, pressure,
                                              t_phase=t0 + tau - t_start)
                return np.concatenate([rd, vd, [md]])

            y = _rk4(f, y, dt)
            t += dt
            ts.append(t), ys.append(y.copy()), us.append(steer(t, y))
            if apogee_stop and t - t_start >= plan.duration_bounds[0] and np.dot(y[:3], y[3:6]) <= 0.0:
                break
            if k == last and plan.duration is None:
                energy = 0.5 * np.dot(y[3:6], y[3:6]) - MU_EARTH / np.linalg.norm(y[:3])
                if energy >= target.energy:
                    reached = True
                    break
            if np.linalg.norm(y[:3]) < r_ground:
                break
        ys = np.array(ys)
        out.append(PhaseHistory(np.array(ts), ys[:, :3], ys[:, 3:6], ys[:, 6], np.array(us)))
        y = y.copy()
        y[6] -= plan.drop_mass
        if np.linalg.norm(y[:3]) < r_ground:
            break
    return out, float(out[-1].m[-1]), reached and len(out) == len(tp.plan.phases)


def guided_ascent(study, tp) -> list[PhaseHistory]:
    """Pick the pitch kick by golden-section search on the simulated final mass."""
    def score(kick):
        hist, m_final, reached = simulate_guided_ascent(study, tp, kick)
        last = hist[-1]
        energy = 0.5 * np.dot(last.v[-1], last.v[-1]) - MU_EARTH / np.linalg.norm(last.r[-1])
        # reaching the orbit energy ranks first, then the final mass; otherwise the energy reached
        return (1e12 + m_final if reached else energy), hist

    lo, hi = math.radians(0.5), math.radians(45.0)
    g = (math.sqrt(5) - 1) / 2
    best = None
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    s1, h1 = score(x1)
    s2, h2 = score(x2)
    best = max([(s1, x1, h1), (s2, x2, h2)], key=lambda z: z[0])
    for _ in range(8):
        if s1 > s2:
            hi, x2, s2, h2 = x2, x1, s1, h1
            x1 = hi - g * (hi - lo)
            s1, h1 = score(x1)
        else:
            lo, x1, s1, h1 = x1, x2, s2, h2
            x2 = lo + g * (hi - lo)
            s2, h2 = score(x2)
        best = max([best, (s1, x1, h1), (s2, x2, h2)], key=lambda z: z[0])
    return best[2]


def linear_guess(study, tp) -> list[PhaseHistory]:
    """Straight line in r and v from the launch state to the target orbit at periapsis."""
    target = TargetOrbit(study, tp.r0)
    dr = target.downrange(tp.r0)
    # periapsis state: where given, otherwise 30 deg downrange of the site in the plane
    if target.pdir is not None:
        er = target.pdir
    else:
        er = _unit(math.cos(math.radians(30)) * _unit(tp.r0) + math.sin(math.radians(30)) * dr)
    radius, v_f = target.desired(er * R_EQUATOR)
    r_f = radius * er
    return _straight(tp, tp.r0, tp.v0, r_f, v_f, u=_unit(v_f - tp.v0))


def thesis_constant_guess(study, tp) -> list[PhaseHistory]:
    """Thesis Sec 4.2.4: launch state in the first two phases, target state after; u = [0, 1, 0]."""
    target = TargetOrbit(study, tp.r0)
    er = target.pdir if target.pdir is not None else _unit(tp.r0)
    radius, v_f = target.desired(er * R_EQUATOR)
    out, t = [], 0.0
    m = tp.plan.lift_off_mass
    for k, plan in enumerate(tp.plan.phases):
        ts = np.array([t, t + plan.max_duration])
        r, v = (tp.r0, tp.v0) if k < 2 else (radius * er, v_f)
        m1 = m - plan.mdot * plan.max_duration
        out.append(PhaseHistory(ts, np.array([r, r]), np.array([v, v]), np.array([m, m1]),
                                np.array([[0.0, 1.0, 0.0]] * 2)))
        t, m = ts[-1], m1 - plan.drop_mass
    return out


def _straight(tp, r0, v0, r_f, v_f, u):
    total = sum(p.max_duration for p in tp.plan.phases)
    out, t, m = [], 0.0, tp.plan.lift_off_mass
    for plan in tp.plan.phases:
        ts = np.array([t, t + plan.max_duration])
        s = ts / total
        r = np.outer(1 - s, r0) + np.outer(s, r_f)
        v = np.outer(1 - s, v0) + np.outer(s, v_f)
        m1 = m - plan.mdot * plan.max_duration
        out.append(PhaseHistory(ts, r, v, np.array([m, m1]), np.array([u, u])))
        t, m = ts[-1], m1 - plan.drop_mass
    return out


GUESSES = {"guided_ascent": guided_ascent, "linear": linear_guess, "thesis_constant": thesis_constant_guess}


def apply_guess(study, tp, kind: str | None = None) -> list[PhaseHistory]:
    """Compute the guess of ``kind`` and write it into the problem's inputs."""
    kind = kind or study.guess.kind
    histories = GUESSES[kind](study, tp)
    for name, plan, hist in zip(tp.phase_names, tp.plan.phases, histories):
        phase = tp.phase(name)
        t0, t1 = float(hist.t[0]), float(hist.t[-1])
        duration = plan.duration if plan.duration is not None else float(np.clip(t1 - t0, *plan.duration_bounds))
        phase.set_time_val(initial=t0, duration=duration, units="s")
        tt = hist.t
        phase.set_state_val("r", hist.r, time_vals=tt, units="m")
        phase.set_state_val("v", hist.v, time_vals=tt, units="m/s")
        phase.set_state_val("m", hist.m, time_vals=tt, units="kg")
        if not plan.is_coast:
            u = hist.u / np.linalg.norm(hist.u, axis=1, keepdims=True)
            phase.set_control_val("u", u, time_vals=tt)
    # every guess history starts at the launch state, so the first phase's fixed initial
    # state is r0, v0 (Eqs 4.27–4.28)
    return histories
