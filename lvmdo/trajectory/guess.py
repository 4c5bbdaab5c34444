"""Initial guesses, generated from the study alone (the user gives none).

``guided_ascent`` (default) flies the vehicle in an explicit simulation: vertical rise, a
pitch-over kick in the target plane, a gravity turn through the lower phases, then
velocity-to-be-gained steering onto the target orbit in the last phase, stopping when the
orbit energy is reached. The kick angle is picked by a short search that maximises the
simulated final mass. ``linear`` is a straight line from the launch state to the target-orbit
state; ``thesis_constant`` is the thesis's constant guess (Sec 4.2.4), kept for comparison.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np

from lvmdo.constants import MU_EARTH, R_EQUATOR
from lvmdo.orbits.elements import rv_to_elements
from lvmdo.trajectory.dynamics import (altitude_function, density_function, phase_forces, relative_velocity,
                                      state_derivative, vacuum_thrust)
from lvmdo.trajectory.targets import target_elements, transfer_radii

VERTICAL_TIME = 10.0  # s of vertical rise before the kick
KICK_TIME = 10.0  # s over which the kick is applied
#: s of vertical rise before a pitch-over flown at the α limit (a first phase with α / qα limits):
#: the turn rate T sin α / (m v) is what the limit allows, so the pitch-over must start at low speed
#: (measured on Vega PEO: 4 s falls over for kicks ≥ 15°, 7 s lofts the ascent to a 500 km Z9 cut-off)
PITCH_OVER_TIME = 5.0
DT = 2.0  # s, RK4 step of the guess simulation in the atmosphere
DT_VACUUM = 8.0  # s, RK4 step outside it (no aero; steering held over the step)
#: kg of final mass a km of perigee short of the phase target costs in the kick search's ranking
PERIGEE_PENALTY = 10.0 / 1.0e3
#: kg of final mass a heat flux at the fairing jettison 100 % above its limit (Eq 4.80) costs
HEAT_PENALTY = 1.0e3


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
    s = min(max(a_r / max(thrust / m, 1e-9), -1.0), 1.0)
    return s * up + math.sqrt(1 - s * s) * horiz


def _limit_alpha(u, y, limits, density, height):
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
        q = 0.5 * float(density(height(r))) * speed * speed
        if q > 0:
            alpha_lim = min(alpha_lim, limits.q_alpha_max / q)
    alpha_lim *= 0.9  # inside the bound
    cos_a = min(max(float(np.dot(u, e_v)), -1.0), 1.0)
    alpha = math.acos(cos_a)
    if alpha <= alpha_lim:
        return u
    perp = u - cos_a * e_v
    n = np.linalg.norm(perp)
    if n < 1e-12:
        return e_v
    return math.cos(alpha_lim) * e_v + math.sin(alpha_lim) * perp / n


def heat_flux(y, density, height) -> float:
    """Free-molecular heat flux q v_rel = ρ v_rel³ / 2 (W/m², Eq 4.39) at state ``y``, ρ at the
    altitude ``height(r)`` over the study's Earth model."""
    speed = float(np.linalg.norm(relative_velocity(y[:3], y[3:6])))
    return 0.5 * float(density(height(y[:3]))) * speed**3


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


def simulate_guided_ascent(study, tp, kick: float, pitch_over: bool = False) -> tuple[list[PhaseHistory], float, bool]:
    """Fly the guidance law with pitch kick ``kick`` (rad); return histories, final mass, reached."""
    y = np.concatenate([tp.r0, tp.v0, [tp.plan.lift_off_mass]])
    out, reached = fly_phases(study, tp, y, 0.0, 0, kick, pitch_over)
    return out, float(out[-1].m[-1]), reached and len(out) == len(tp.plan.phases)


def fly_phases(study, tp, y, t: float, k_first: int, kick: float = 0.0,
               pitch_over: bool = False) -> tuple[list[PhaseHistory], bool]:
    """Fly phases ``k_first``… from state ``y = (r, v, m)`` at time ``t`` (the mass before the
    phase's start); returns the histories and whether the last phase reached the target energy.

    Each guided burn aims at its phase target (:func:`phase_targets`); a burn that ends on an
    intermediate orbit (``[[phases]] orbit``) and has a free duration stops at that orbit's
    energy, as the last phase stops at the target's.
    """
    target = TargetOrbit(study, tp.r0)
    targets = phase_targets(study, target)
    density = density_function(study.environment, study.launch)
    height = altitude_function(study)
    forces = phase_forces(study, tp)
    out, reached = [], False
    last = len(tp.plan.phases) - 1
    r_ground = np.linalg.norm(tp.r0) - 1.0  # below the pad: crashed (the pad may sit below R_e)
    for k in range(k_first, last + 1):
        plan, fk, spec, aim = tp.plan.phases[k], forces[k], study.phases[k], targets[k]
        t_start = t
        t_end = t + plan.max_duration
        if plan.is_coast and plan.duration is None and not _ends_at_apogee(tp, k):
            t_end = t + plan.duration_bounds[0]  # separation coasts: shortest allowed
        # guidance in the last phase and in every exo-atmospheric burn after the first phase
        guided = k == last or (k > 0 and not plan.is_coast and not spec.aero)
        apogee_stop = _ends_at_apogee(tp, k)
        # a free coast that ends with the fairing jettison lasts until the heat flux is down to its
        # limit (Eq 4.80), within its bounds: the thesis's optimum ends it there (Tables 4.7, 4.11)
        q_fair = study.vehicle.fairing_heat_flux_max
        heat_stop = plan.is_coast and plan.duration is None and spec.jettison_fairing and q_fair is not None
        if heat_stop:
            t_end = t + plan.duration_bounds[1]
        energy_stop = plan.duration is None and not plan.is_coast and (k == last or spec.orbit is not None)
        r_target = aim.p / (1 + aim.e)

        def steer_free(tt, yy, t_start=t_start, fk=fk, guided=guided, r_target=r_target, aim=aim):
            r, v = yy[:3], yy[3:6]
            up = _unit(r)
            if guided:
                thrust, mdot = vacuum_thrust(fk, tt - t_start)
                return _radial_guidance(r, v, yy[6], max(thrust, 1.0), max(mdot, 1e-9),
                                        max(thrust, 1.0) / max(mdot, 1e-9), r_target, aim)
            if tt < (PITCH_OVER_TIME if pitch_over else VERTICAL_TIME):
                return up
            e_v = _unit(relative_velocity(r, v))
            if pitch_over:
                # fly at the α limit (_limit_alpha clips this to 0.9 α_max) until the air-relative
                # flight path is ``kick`` from vertical, then the gravity turn (α = 0)
                if math.acos(min(max(float(e_v @ up), -1.0), 1.0)) < kick:
                    return _unit(e_v + target.downrange(r))
                return e_v
            if tt < VERTICAL_TIME + KICK_TIME:
                ang = kick * (tt - VERTICAL_TIME) / KICK_TIME
                return math.cos(ang) * up + math.sin(ang) * target.downrange(r)
            return e_v

        def steer(tt, yy, limits=spec.constraints, steer_free=steer_free):
            return _limit_alpha(steer_free(tt, yy), yy, limits, density, height)

        ts, ys, us = [t], [y.copy()], [steer(t, y)]
        dt_phase = DT if spec.aero else DT_VACUUM
        if plan.is_coast:
            dt_phase = max(dt_phase, (t_end - t) / 200.0)
        reached = False
        while t < t_end - 1e-9:
            dt = min(dt_phase, t_end - t)
            t0 = t

            def f(yy, tau, t0=t0, fk=fk, steer=steer, t_start=t_start):
                u = steer(t0, yy)  # steering held over the step (as before), thrust table read at t
                rd, vd, md = state_derivative(yy[:3], yy[3:6], yy[6], u, fk, t_phase=t0 + tau - t_start)
                return np.concatenate([rd, vd, [md]])

            y = _rk4(f, y, dt)
            t += dt
            ts.append(t), ys.append(y.copy()), us.append(steer(t, y))
            if apogee_stop and t - t_start >= plan.duration_bounds[0] and np.dot(y[:3], y[3:6]) <= 0.0:
                break
            if heat_stop and t - t_start >= plan.duration_bounds[0] and heat_flux(y, density, height) <= q_fair:
                break
            if energy_stop:
                energy = 0.5 * np.dot(y[3:6], y[3:6]) - MU_EARTH / np.linalg.norm(y[:3])
                if energy >= aim.energy:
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
    return out, reached and len(out) == last + 1 - k_first


def has_alpha_limits(spec) -> bool:
    c = spec.constraints
    return c.alpha_max is not None or c.q_alpha_max is not None


def guided_ascent(study, tp) -> list[PhaseHistory]:
    """Pick the pitch kick by a coarse scan, then golden-section refinement, of the simulated
    final mass (among kicks that reach the target orbit energy, with the perigee shortfall
    charged at PERIGEE_PENALTY); a kick that does not reach it ranks by the energy reached.

    A first phase with α / qα limits (Eqs 4.81–4.82) flies its pitch-over at the limit until the
    flight path is ``kick`` from vertical (the ramp kick inside a 4.5° limit barely turns the
    vehicle: Vega PEO then lofts to ~700 km at Z9 cut-off and never reaches orbit).
    """
    pitch_over = has_alpha_limits(study.phases[0])
    target = TargetOrbit(study, tp.r0)
    aim = phase_targets(study, target)[-1]
    r_p_aim = aim.a * (1 - aim.e)
    q_fair = study.vehicle.fairing_heat_flux_max
    k_fair = next((k for k, ph in enumerate(study.phases) if ph.jettison_fairing), None)
    density = density_function(study.environment, study.launch)
    height = altitude_function(study)

    def heat_excess(hist):
        if q_fair is None or k_fair is None or len(hist) <= k_fair:
            return 0.0
        h = hist[k_fair]
        return max(heat_flux(np.concatenate([h.r[-1], h.v[-1]]), density, height) / q_fair - 1.0, 0.0)

    def score(kick):
        hist, m_final, reached = simulate_guided_ascent(study, tp, kick, pitch_over)
        m_final -= HEAT_PENALTY * heat_excess(hist)
        last = hist[-1]
        r, v = last.r[-1], last.v[-1]
        energy = 0.5 * np.dot(v, v) - MU_EARTH / np.linalg.norm(r)
        if not reached:
            return energy, hist
        el = rv_to_elements(r, v)
        r_p = el.a * (1 - el.e)
        # reaching the orbit energy ranks first, then the final mass less the perigee shortfall
        return 1e12 + m_final - PERIGEE_PENALTY * max(r_p_aim - r_p, 0.0), hist

    lo, hi = math.radians(0.5), math.radians(45.0)
    grid = np.linspace(lo, hi, 9)
    scored = [(*score(x), x) for x in grid]
    top = max(scored, key=lambda z: z[0])
    if top[0] < 1e12 and np.linalg.norm(top[1][-1].r[-1]) < np.linalg.norm(tp.r0):
        # no kick up to 45° reaches the orbit energy and the best falls back to the ground: a
        # high-T/W vehicle with short burns and no coasts (the designed Vega of thesis Sec 5.1.3
        # lofts to ~500 km at 45°) needs a flatter ascent; scan on up to 80°. (Taurus reaches no
        # energy either but ends ~1700 km up: its guess is left as it was, 52 IPOPT iterations
        # against 71 from the extended scan)
        extra = np.linspace(math.radians(50.0), math.radians(80.0), 7)
        grid = np.concatenate([grid, extra])
        scored += [(*score(x), x) for x in extra]
    i = max(range(len(grid)), key=lambda j: scored[j][0])
    best = scored[i]
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    g = (math.sqrt(5) - 1) / 2
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    (s1, h1), (s2, h2) = score(x1), score(x2)
    for _ in range(5):
        best = max([best, (s1, h1, x1), (s2, h2, x2)], key=lambda z: z[0])
        if s1 > s2:
            hi, x2, s2, h2 = x2, x1, s1, h1
            x1 = hi - g * (hi - lo)
            s1, h1 = score(x1)
        else:
            lo, x1, s1, h1 = x1, x2, s2, h2
            x2 = lo + g * (hi - lo)
            s2, h2 = score(x2)
    best = max([best, (s1, h1, x1), (s2, h2, x2)], key=lambda z: z[0])
    return best[1]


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
    for k, hist in enumerate(histories):
        set_phase_guess(tp, k, hist)
    # every guess history starts at the launch state, so the first phase's fixed initial
    # state is r0, v0 (Eqs 4.27–4.28)
    return histories


def set_phase_guess(tp, k: int, hist: PhaseHistory) -> None:
    """Write one phase's history (time, r, v, m, u) into phase ``k`` of the problem."""
    plan, phase = tp.plan.phases[k], tp.phase(tp.phase_names[k])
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
