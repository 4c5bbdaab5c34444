"""Warm starts of trajectory cases: start from the nearest solved neighbour's solution.

Instead of the case's own guess (the guided-ascent simulation and its kick search, a quarter of
a Delta III case), each phase's position, velocity and steering are the neighbour's solution
stretched onto this case's phase times, and the rest comes from the case's own data:

* times: a fixed duration is the case's own, a free one the neighbour's (within this case's
  bounds); each phase starts where the previous one ends (t = 0 at lift-off);
* mass: the case's own flight plan, linear in time with its mass flow from the lift-off mass
  (with a free payload, the neighbour's optimal payload) and the drops at the separations;
* the first node: the case's own launch state (Eqs 4.27–4.28);
* a free payload (``max_payload``): the neighbour's optimum.

Parameters (thrust, mass flow, Isp) carry the case's data from the build. The nearest
neighbour is measured in the numeric factors scaled by their ranges in the design; a different
non-numeric level is never a neighbour. Used only for ``strategy = "direct"`` without mesh
refinement (the multi-step strategies guess again between their steps); when the warm-started
solve does not converge, the case is solved again from its guess (:func:`lvmdo.doe.cases.run_case`).
"""
from __future__ import annotations

import math

import numpy as np


def _numeric(value):
    if isinstance(value, list) and len(value) == 2 and isinstance(value[1], str):
        value = value[0]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value)


class WarmStarts:
    """The solved cases of this process and their solutions (timeseries only, ~20 kB a case)."""

    def __init__(self, design):
        keys = list(dict.fromkeys(k for k, _ in design.columns()))
        self.keys = [k for k in keys if all(_numeric(c.factors.get(k)) is not None for c in design.cases)]
        self.others = [k for k in keys if k not in self.keys]
        spans = {}
        for k in self.keys:
            vals = [_numeric(c.factors[k]) for c in design.cases]
            spans[k] = (max(vals) - min(vals)) or 1.0
        self.spans = spans
        self.solved: list[tuple[object, dict]] = []

    def _distance(self, a, b) -> float:
        if any(a.factors.get(k) != b.factors.get(k) for k in self.others):
            return math.inf  # a different non-numeric level (e.g. another atmosphere model)
        return math.sqrt(sum(((_numeric(a.factors[k]) - _numeric(b.factors[k])) / self.spans[k]) ** 2
                             for k in self.keys))

    def neighbour(self, case):
        best = min(self.solved, key=lambda s: self._distance(case, s[0]), default=None)
        if best is None or not math.isfinite(self._distance(case, best[0])):
            return None
        return best

    def remember(self, case, result) -> None:
        tp = (result.data or {}).get("problem")
        if tp is None:
            return
        self.solved.append((case, snapshot(tp)))


def snapshot(tp) -> dict:
    """Per phase the solution's time, r, v and controls at the distinct timeseries nodes, and the
    payload (copies: the problem itself is not kept)."""
    phases = {}
    for name in tp.phase_names:
        phase = tp.phase(name)
        t = np.asarray(phase.get_val("timeseries.time", units="s")).ravel()
        t, idx = np.unique(t, return_index=True)  # segment ends are repeated in the timeseries
        phases[name] = {"t": t.copy(),
                        "r": np.array(phase.get_val("timeseries.r", units="m"))[idx],
                        "v": np.array(phase.get_val("timeseries.v", units="m/s"))[idx],
                        "controls": {c: np.array(phase.get_val(f"timeseries.{c}"))[idx] for c in phase.control_options}}
    return {"phases": phases, "payload": tp.payload_mass()}


def _durations(tp, snap: dict) -> list[float]:
    out = []
    for name, plan in zip(tp.phase_names, tp.plan.phases):
        t = snap["phases"][name]["t"]
        out.append(plan.duration if plan.duration is not None else float(np.clip(t[-1] - t[0], *plan.duration_bounds)))
    return out


def initializer(snap: dict):
    """A function of the TrajectoryProblem that sets every phase's times, states and controls
    from ``snap`` and the case's own flight plan (instead of the guess)."""

    def load(tp):
        payload = snap["payload"] if tp.settings.get("payload_free") else tp.plan.payload_mass
        if tp.settings.get("payload_free"):
            tp.prob.set_val("payload.m_payload", payload, units="kg")
        m, t0 = tp.plan.vehicle_mass + payload, 0.0
        for k, (name, plan, dur) in enumerate(zip(tp.phase_names, tp.plan.phases, _durations(tp, snap))):
            phase, src = tp.phase(name), snap["phases"][name]
            # the neighbour's nodes at the same fraction of this case's phase
            span = src["t"][-1] - src["t"][0]
            tt = t0 + (src["t"] - src["t"][0]) * (dur / span if span > 0 else 0.0)
            phase.set_time_val(initial=t0, duration=dur, units="s")
            r, v = src["r"].copy(), src["v"].copy()
            if k == 0:  # the case's own launch state at lift-off
                r[0], v[0] = tp.r0, tp.v0
            phase.set_state_val("r", r, time_vals=tt, units="m")
            phase.set_state_val("v", v, time_vals=tt, units="m/s")
            m1 = m - plan.mdot * dur
            phase.set_state_val("m", [m, m1], time_vals=[t0, t0 + dur], units="kg")
            for c, vals in src["controls"].items():
                phase.set_control_val(c, vals, time_vals=tt)
            m, t0 = m1 - plan.drop_mass, t0 + dur

    return load
