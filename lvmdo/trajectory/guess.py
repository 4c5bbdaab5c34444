"""Initial guesses, generated from the study alone (the user gives none).

``guided_ascent`` (default) flies the vehicle in an explicit simulation: vertical rise, a
pitch-over kick in the target plane, a gravity turn through the lower phases, then
velocity-to-be-gained steering onto the target orbit in the last phase, stopping when the
orbit energy is reached (the steering laws: :mod:`lvmdo.trajectory.guidance`). The kick angle is
picked by a short search that maximises the simulated final mass; the candidate kicks of the
search are flown together, as the nodes of one evaluation of the ascent ODE per RK4 stage
(:func:`fly_batch`). ``linear`` is a straight line from the launch state to the target-orbit
state; ``thesis_constant`` is the thesis's constant guess (Sec 4.2.4), kept for comparison.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lvmdo.constants import MU_EARTH, R_EQUATOR
from lvmdo.orbits.elements import rv_to_elements
from lvmdo.trajectory.dynamics import (
    altitude_function,
    density_function,
    phase_forces,
    state_derivatives,
    vacuum_thrust,
)
from lvmdo.trajectory.guidance import (
    TargetOrbit,
    dot,
    heat_flux,
    limit_alpha,
    lower_stage_steering,
    norm,
    phase_targets,
    radial_guidance,
    unit,
)

DT = 2.0  # s, RK4 step of the guess simulation in the atmosphere
DT_VACUUM = 8.0  # s, RK4 step outside it (no aero; steering held over the step)
#: kg of final mass a km of perigee short of the phase target costs in the kick search's ranking
PERIGEE_PENALTY = 10.0 / 1.0e3
#: kg of final mass a heat flux at the fairing jettison 100 % above its limit (Eq 4.80) costs
HEAT_PENALTY = 1.0e3
#: iterations of the golden-section refinement of the kick
GOLDEN_ITERATIONS = 5
GOLDEN = (math.sqrt(5) - 1) / 2


@dataclass
class PhaseHistory:
    t: np.ndarray
    r: np.ndarray
    v: np.ndarray
    m: np.ndarray
    u: np.ndarray


def _rk4(f, y, dt):
    """One RK4 step of y' = f(y, τ) for rows y (n, 7) with steps dt (n,); τ ∈ {0, dt/2, dt} is the
    time into the step."""
    h = dt[:, None]
    k1 = f(y, 0.0 * dt)
    k2 = f(y + 0.5 * h * k1, 0.5 * dt)
    k3 = f(y + 0.5 * h * k2, 0.5 * dt)
    k4 = f(y + h * k3, dt)
    return y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def _ends_at_apogee(tp, k) -> bool:
    """A free coast followed by the last (guided) burn is flown to the apogee of its arc:
    the suborbital coast of a nonapsidal injection (Taurus) or a transfer-orbit coast."""
    plan = tp.plan.phases[k]
    return plan.is_coast and plan.duration is None and k == len(tp.plan.phases) - 2


def simulate_guided_ascent(study, tp, kick: float, pitch_over: bool = False) -> tuple[list[PhaseHistory], float, bool]:
    """Fly the guidance law with pitch kick ``kick`` (rad); return histories, final mass, reached."""
    return simulate_guided_ascents(study, tp, [kick], pitch_over)[0]


def simulate_guided_ascents(study, tp, kicks, pitch_over: bool = False) -> list[tuple[list[PhaseHistory], float, bool]]:
    """:func:`simulate_guided_ascent` of every kick in ``kicks``, flown together (:func:`fly_batch`)."""
    y0 = np.concatenate([tp.r0, tp.v0, [tp.plan.lift_off_mass]])
    flights = fly_batch(study, tp, np.tile(y0, (len(kicks), 1)), 0.0, 0, np.asarray(kicks, float), pitch_over)
    return [(out, float(out[-1].m[-1]), reached and len(out) == len(tp.plan.phases)) for out, reached in flights]


def fly_phases(study, tp, y, t: float, k_first: int, kick: float = 0.0,
               pitch_over: bool = False) -> tuple[list[PhaseHistory], bool]:
    """Fly phases ``k_first``… from state ``y = (r, v, m)`` at time ``t`` (the mass before the
    phase's start); returns the histories and whether the last phase reached the target energy.
    One flight of :func:`fly_batch`."""
    return fly_batch(study, tp, np.reshape(y, (1, 7)), t, k_first, np.array([kick], float), pitch_over)[0]


def fly_batch(study, tp, y, t, k_first: int, kicks, pitch_over: bool = False) -> list[tuple[list[PhaseHistory], bool]]:
    """Fly phases ``k_first``… from n states ``y = (r, v, m)`` (n, 7) at times ``t`` (scalar or
    (n,), the mass before the phase's start) with pitch kicks ``kicks`` (n,); returns, per flight,
    the histories and whether the last phase reached the target energy.

    Each guided burn aims at its phase target (:func:`phase_targets`); a burn that ends on an
    intermediate orbit (``[[phases]] orbit``) and has a free duration stops at that orbit's
    energy, as the last phase stops at the target's. The n flights are independent: each has its
    own time, steps and stops; they share the evaluations of the ODE (one call at the nodes of
    the flights still flying the phase), so n flights cost about as much as one.
    """
    y = np.array(y, float, ndmin=2)
    n = len(y)
    t = np.array(np.broadcast_to(np.asarray(t, float), (n,)))
    kicks = np.asarray(kicks, float)
    target = TargetOrbit(study, tp.r0)
    targets = phase_targets(study, target)
    density = density_function(study.environment, study.launch)
    height = altitude_function(study)
    forces = phase_forces(study, tp)
    outs, reached = [[] for _ in range(n)], np.zeros(n, bool)
    flying = np.ones(n, bool)
    last = len(tp.plan.phases) - 1
    r_ground = np.linalg.norm(tp.r0) - 1.0  # below the pad: crashed (the pad may sit below R_e)
    q_fair = study.vehicle.fairing_heat_flux_max
    for k in range(k_first, last + 1):
        idx = np.flatnonzero(flying)
        if not len(idx):
            break
        plan, fk, spec, aim = tp.plan.phases[k], forces[k], study.phases[k], targets[k]
        t_start = t.copy()
        t_end = t + plan.max_duration
        if plan.is_coast and plan.duration is None and not _ends_at_apogee(tp, k):
            t_end = t + plan.duration_bounds[0]  # separation coasts: shortest allowed
        # guidance in the last phase and in every exo-atmospheric burn after the first phase
        guided = k == last or (k > 0 and not plan.is_coast and not spec.aero)
        apogee_stop = _ends_at_apogee(tp, k)
        # a free coast that ends with the fairing jettison lasts until the heat flux is down to its
        # limit (Eq 4.80), within its bounds: the thesis's optimum ends it there (Tables 4.7, 4.11)
        heat_stop = plan.is_coast and plan.duration is None and spec.jettison_fairing and q_fair is not None
        if heat_stop:
            t_end = t + plan.duration_bounds[1]
        energy_stop = plan.duration is None and not plan.is_coast and (k == last or spec.orbit is not None)
        r_target = aim.p / (1 + aim.e)

        def steer(a, tt, yy, t_start=t_start, fk=fk, guided=guided, r_target=r_target, aim=aim,
                  limits=spec.constraints):
            """Thrust directions of flights ``a`` at times tt, states yy."""
            r, v = yy[:, :3], yy[:, 3:6]
            if guided:
                thrust, mdot = vacuum_thrust(fk, tt - t_start[a])
                thrust, mdot = np.maximum(thrust, 1.0), np.maximum(mdot, 1e-9)
                u = radial_guidance(r, v, yy[:, 6], thrust, mdot, thrust / mdot, r_target, aim)
            else:
                u = lower_stage_steering(tt, r, v, kicks[a], target, pitch_over)
            return limit_alpha(u, r, v, limits, density, height)

        ts, ys, us, who = [t[idx]], [y[idx]], [steer(idx, t[idx], y[idx])], [idx]
        dt_phase = np.full(n, DT if spec.aero else DT_VACUUM)
        if plan.is_coast:
            dt_phase = np.maximum(dt_phase, (t_end - t) / 200.0)
        reached[idx] = False
        a = idx[t[idx] < t_end[idx] - 1e-9]
        while len(a):
            dt = np.minimum(dt_phase[a], t_end[a] - t[a])
            t0 = t[a]

            def f(yy, tau, a=a, t0=t0, fk=fk, steer=steer, t_start=t_start):
                u = steer(a, t0, yy)  # steering held over the step (as before), thrust table read at t
                return state_derivatives(yy, u, fk, t_phase=t0 + tau - t_start[a])

            ya = _rk4(f, y[a], dt)
            y[a] = ya
            t[a] = t0 + dt
            ts.append(t[a]), ys.append(ya), us.append(steer(a, t[a], ya)), who.append(a)
            stop = t[a] >= t_end[a] - 1e-9
            r, v = ya[:, :3], ya[:, 3:6]
            elapsed = t[a] - t_start[a]
            if apogee_stop:
                stop |= (elapsed >= plan.duration_bounds[0]) & (dot(r, v) <= 0.0)
            if heat_stop:
                stop |= (elapsed >= plan.duration_bounds[0]) & (heat_flux(r, v, density, height) <= q_fair)
            if energy_stop:
                hit = 0.5 * dot(v, v) - MU_EARTH / norm(r) >= aim.energy
                reached[a[hit]] = True
                stop |= hit
            stop |= norm(r) < r_ground
            a = a[~stop]
        _append_histories(outs, idx, ts, ys, us, who)
        y[idx, 6] -= plan.drop_mass
        flying[idx] = norm(y[idx, :3]) >= r_ground
    return [(out, bool(reached[i]) and len(out) == last + 1 - k_first) for i, out in enumerate(outs)]


def _append_histories(outs, idx, ts, ys, us, who):
    """Split one phase's steps of the flights ``idx`` (rows of each step: the flights ``who``) into
    one :class:`PhaseHistory` per flight."""
    who = np.concatenate(who)
    order = np.argsort(who, kind="stable")  # each flight's steps, in time order
    t, y, u = np.concatenate(ts)[order], np.concatenate(ys)[order], np.concatenate(us)[order]
    bounds = np.searchsorted(who[order], idx, side="left"), np.searchsorted(who[order], idx, side="right")
    for i, b0, b1 in zip(idx, *bounds):
        outs[i].append(PhaseHistory(t[b0:b1], y[b0:b1, :3], y[b0:b1, 3:6], y[b0:b1, 6], u[b0:b1]))


def has_alpha_limits(spec) -> bool:
    c = spec.constraints
    return c.alpha_max is not None or c.q_alpha_max is not None


def _golden_points(lo, hi, x1, x2, depth: int) -> list[float]:
    """Every kick the golden-section loop of :func:`guided_ascent` may ask for in its next ``depth``
    iterations from the bracket (lo, hi) with inner points x1 < x2 (both branches of each
    comparison, computed as the loop computes them): 2 + 4 + … + 2^depth kicks."""
    if depth == 0:
        return []
    x1_a = x2 - GOLDEN * (x2 - lo)  # s1 > s2: hi ← x2, x2 ← x1, new x1
    x2_b = x1 + GOLDEN * (hi - x1)  # else: lo ← x1, x1 ← x2, new x2
    return [x1_a, x2_b] + _golden_points(lo, x2, x1_a, x1, depth - 1) + _golden_points(x1, hi, x2, x2_b, depth - 1)


def guided_ascent(study, tp) -> list[PhaseHistory]:
    """Pick the pitch kick by a coarse scan, then golden-section refinement, of the simulated
    final mass (among kicks that reach the target orbit energy, with the perigee shortfall
    charged at PERIGEE_PENALTY); a kick that does not reach it ranks by the energy reached.

    A first phase with α / qα limits (Eqs 4.81–4.82) flies its pitch-over at the limit until the
    flight path is ``kick`` from vertical (the ramp kick inside a 4.5° limit barely turns the
    vehicle: Vega PEO then lofts to ~700 km at Z9 cut-off and never reaches orbit).

    The kicks are flown in batches (:func:`simulate_guided_ascents`): the scan's, then every kick
    the refinement may ask for (:func:`_golden_points`, 64 flights); the search itself is the
    sequential scan and golden section over those scores.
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
        return max(float(heat_flux(h.r[-1:], h.v[-1:], density, height)[0]) / q_fair - 1.0, 0.0)

    def ranked(flight):
        hist, m_final, reached = flight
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

    scores = {}

    def fly(kicks):
        new = [x for x in dict.fromkeys(float(x) for x in kicks) if x not in scores]
        if new:
            scores.update(zip(new, map(ranked, simulate_guided_ascents(study, tp, new, pitch_over))))

    def score(kick):
        return scores[float(kick)]

    lo, hi = math.radians(0.5), math.radians(45.0)
    grid = np.linspace(lo, hi, 9)
    fly(grid)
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
        fly(extra)
        scored += [(*score(x), x) for x in extra]
    i = max(range(len(grid)), key=lambda j: scored[j][0])
    best = scored[i]
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    g = GOLDEN
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    fly([x1, x2] + _golden_points(lo, hi, x1, x2, GOLDEN_ITERATIONS))
    (s1, h1), (s2, h2) = score(x1), score(x2)
    for _ in range(GOLDEN_ITERATIONS):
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
        er = unit(math.cos(math.radians(30)) * unit(tp.r0) + math.sin(math.radians(30)) * dr)
    radius, v_f = target.desired(er * R_EQUATOR)
    r_f = radius * er
    return _straight(tp, tp.r0, tp.v0, r_f, v_f, u=unit(v_f - tp.v0))


def thesis_constant_guess(study, tp) -> list[PhaseHistory]:
    """Thesis Sec 4.2.4: launch state in the first two phases, target state after; u = [0, 1, 0]."""
    target = TargetOrbit(study, tp.r0)
    er = target.pdir if target.pdir is not None else unit(tp.r0)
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


class GuessPerturbation:
    """Relative noise on the guess written into the problem (``[guess] perturbation``, ``seed``):
    :meth:`scale` multiplies values by ``1 + amplitude N(0, 1)``, drawn from one
    ``numpy.random.default_rng(seed)`` in the order the values are written (phase by phase:
    initial time, duration, r, v, m, u at the phase's input nodes), so a seed gives the same
    start every time."""

    def __init__(self, amplitude: float, seed: int):
        self.amplitude = float(amplitude)
        self.rng = np.random.default_rng(seed)

    @classmethod
    def of(cls, spec) -> GuessPerturbation | None:
        """The perturbation of a study's ``[guess]`` table; None when its amplitude is 0."""
        return cls(spec.perturbation, spec.seed) if spec.perturbation > 0.0 else None

    def scale(self, x):
        x = np.asarray(x, float)
        return x * (1.0 + self.amplitude * self.rng.standard_normal(x.shape))


def apply_guess(study, tp, kind: str | None = None) -> list[PhaseHistory]:
    """Compute the guess of ``kind`` and write it into the problem's inputs (with the study's
    ``[guess] perturbation``, if any: :class:`GuessPerturbation`). Returns the histories as
    computed (unperturbed)."""
    kind = kind or study.guess.kind
    histories = GUESSES[kind](study, tp)
    perturb = GuessPerturbation.of(study.guess)
    for k, hist in enumerate(histories):
        set_phase_guess(tp, k, hist, perturb)
    # every guess history starts at the launch state, so the first phase's fixed initial
    # state is r0, v0 (Eqs 4.27–4.28)
    return histories


def set_phase_guess(tp, k: int, hist: PhaseHistory, perturb: GuessPerturbation | None = None) -> None:
    """Write one phase's history (time, r, v, m, u) into phase ``k`` of the problem; with
    ``perturb``, the values at the phase's input nodes times its noise (a fixed initial value,
    the launch state and lift-off time, is kept; a fixed duration too)."""
    plan, phase = tp.plan.phases[k], tp.phase(tp.phase_names[k])
    t0, t1 = float(hist.t[0]), float(hist.t[-1])
    duration = plan.duration if plan.duration is not None else float(np.clip(t1 - t0, *plan.duration_bounds))
    if perturb is not None:
        if not phase.time_options["fix_initial"]:
            t0 = float(perturb.scale(t0))
        if plan.duration is None:
            duration = float(np.clip(perturb.scale(duration), *plan.duration_bounds))
    phase.set_time_val(initial=t0, duration=duration, units="s")
    tt = hist.t
    for name, vals, units in (("r", hist.r, "m"), ("v", hist.v, "m/s"), ("m", hist.m, "kg")):
        if perturb is None:
            phase.set_state_val(name, vals, time_vals=tt, units=units)
            continue
        shape = phase.state_options[name]["shape"]
        nodes = np.reshape(phase.interp(name, vals, tt, nodes="state_input"), (-1, *shape))
        noisy = perturb.scale(nodes)
        if phase.state_options[name]["fix_initial"]:
            noisy[0] = nodes[0]
        phase.set_state_val(name, noisy, units=units)
    if not plan.is_coast:
        u = hist.u / np.linalg.norm(hist.u, axis=1, keepdims=True)
        if perturb is None:
            phase.set_control_val("u", u, time_vals=tt)
        else:
            nodes = perturb.scale(phase.interp("u", u, tt, nodes="control_input"))
            phase.set_control_val("u", nodes / np.linalg.norm(nodes, axis=1, keepdims=True))
