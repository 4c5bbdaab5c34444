"""Warm starts of trajectory cases: start from the nearest solved neighbour's solution.

After the case's own guess (so every value the guess sets is there), each phase's time, states
and controls are replaced by the neighbour's timeseries interpolated onto this case's grid
(Dymos ``Phase.load_case``). Parameters and the mass state are not copied: they carry the case's
own data (thrust, mass flow, drops), which is what the factors change; a fixed phase time stays
the case's own. The nearest neighbour is measured in the
numeric factors scaled by their ranges in the design. Used only for ``strategy = "direct"``
without mesh refinement (the multi-step strategies guess again between their steps); when the
warm-started solve does not converge, the case is solved again from the guess alone.
"""
from __future__ import annotations

import math


def _numeric(value):
    if isinstance(value, list) and len(value) == 2 and isinstance(value[1], str):
        value = value[0]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value)


def usable(study) -> bool:
    return (study.study.kind == "trajectory" and study.solve.strategy == "direct"
            and study.solve.refine_iterations == 0)


class WarmStarts:
    """The solved cases of this process and their solutions (timeseries only, a few 100 kB each)."""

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
        self.solved.append((case, snapshot(tp.prob)))


def snapshot(prob) -> dict:
    """The timeseries of every phase, in the form ``Phase.load_case`` takes."""
    out = {}
    for io, lister in (("inputs", prob.model.list_inputs), ("outputs", prob.model.list_outputs)):
        found = lister(out_stream=None, return_format="dict", units=True, prom_name=True)
        out[io] = {k: {"val": v["val"].copy(), "units": v["units"], "prom_name": v["prom_name"]}
                   for k, v in found.items() if ".timeseries." in k and not _is_mass(v["prom_name"])}
    return out


def _is_mass(prom_name: str) -> bool:
    """The mass state: the case's own guess has it right (thrust, flow and drops are the case's
    data, the neighbour's masses are not), so it is not copied."""
    return prom_name.endswith(".timeseries.m") or prom_name.endswith(".timeseries.states:m")


def initializer(snap: dict):
    """A function of the TrajectoryProblem that loads ``snap`` into every phase."""

    def load(tp):
        import warnings

        for name in tp.phase_names:
            phase = tp.phase(name)
            opts = phase.time_options
            kept = {k: phase.get_val(k).copy() for k, fixed in (("t_initial", opts["fix_initial"]),
                                                                 ("t_duration", opts["fix_duration"])) if fixed}
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # "unable to find state m": the guess keeps it
                phase.load_case(snap)
            for k, v in kept.items():  # a fixed time stays the case's own
                phase.set_val(k, v)

    return load
