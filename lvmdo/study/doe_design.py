"""The cases of a design of experiments: factors → one ``--set`` override list per case.

Every case is the base study with overrides applied by :func:`lvmdo.study.loader.apply_overrides`
(exactly what ``lvmdo run BASE --set KEY=VALUE`` does: a case's ``overrides`` are the ``--set``
arguments that reproduce it). Every case is validated by the base study's schema and checks
when the DOE file is loaded, so a bad factor value is reported, per case, before anything runs.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from lvmdo.catalog import read_study_dict, resolve_study
from lvmdo.errors import StudyError
from lvmdo.study.doe_labels import DERIVED_AXES, NEEDS
from lvmdo.study.loader import apply_overrides, parse_override, validate_study
from lvmdo.study.toml_text import toml_value

#: the numeric outputs of a case (columns of the case table, z of the trade plot)
NUMERIC = ("objective", "glom", "payload_mass", "final_mass", "iterations")

WILDCARD = "*"
#: the key of a linked factor that labels its levels in the case table (not a study field)
LINK_LABEL = "value"


@dataclass
class Case:
    index: int
    #: dotted key -> value as written in the DOE file (``[300, "km"]`` pairs kept)
    settings: dict
    #: case-table column -> value (the settings, a linked factor by its label)
    factors: dict
    #: the ``--set`` arguments of this case, after the DOE's ``[doe] set`` ones
    overrides: list[str] = field(default_factory=list)
    study: object = None  # the validated base study of this case

    def label(self) -> str:
        return ", ".join(f"{k}={to_toml(v)}" for k, v in self.settings.items())


@dataclass
class Design:
    name: str
    base_path: Path
    base_kind: str
    cases: list[Case]
    factor_keys: list[str]
    fingerprint: str

    def columns(self) -> list[tuple[str, str | None]]:
        """(factor key, unit or None) of the case table's factor columns, in factor order; a key
        given in two units (``[4164, "kg"]`` and ``[4.5, "t"]``) has a column per unit."""
        out: dict[tuple, None] = {}
        for case in self.cases:
            for key, value in case.factors.items():
                out.setdefault((key, _unit_of(value)), None)
        return list(out)


# ----------------------------------------------------------------------------- TOML values
def to_toml(value) -> str:
    """``value`` as a TOML inline value (what ``--set KEY=<this>`` parses back to ``value``)."""
    return toml_value(value)


def _is_unit_pair(value) -> bool:
    return (isinstance(value, list) and len(value) == 2 and isinstance(value[1], str)
            and isinstance(value[0], (int, float)) and not isinstance(value[0], bool))


def _unit_of(value) -> str | None:
    return value[1] if _is_unit_pair(value) else None


def _levels(where: str, raw) -> list:
    """Levels of one factor: ``[v1, v2]`` or ``[[v1, v2], "unit"]`` (→ ``[v1, "unit"], ...``)."""
    if not isinstance(raw, list) or not raw:
        raise StudyError(where, "has no levels", "a non-empty list of values, or [[values], \"unit\"]")
    if len(raw) == 2 and isinstance(raw[1], str) and isinstance(raw[0], list):
        values, unit = raw
        if not values:
            raise StudyError(where, "has no levels", "a non-empty list of values")
        return [[v, unit] for v in values]
    return list(raw)


def _range(where: str, raw) -> tuple[float, float, str | None, bool]:
    unit = None
    if isinstance(raw, list) and len(raw) == 2 and isinstance(raw[1], str) and isinstance(raw[0], list):
        raw, unit = raw
    ok = (isinstance(raw, list) and len(raw) == 2
          and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in raw) and raw[0] < raw[1])
    if not ok:
        raise StudyError(where, "must be [low, high] with low < high", "[low, high] or [[low, high], \"unit\"]")
    integer = all(isinstance(v, int) for v in raw)
    return float(raw[0]), float(raw[1]), unit, integer


# ----------------------------------------------------------------------------- generators
def factor_sets(spec) -> list[tuple[dict, dict]]:
    """The design as a list of ({dotted key: value}, {table column: value}), before any validation
    against the base. A linked factor's column is its name when it has a ``value`` row of labels."""
    if spec.method == "full_factorial":
        if not spec.factors:
            raise StudyError("doe.factors", "empty design: no factors", "[doe.factors] key = [levels]")
        axes = []
        for name, raw in spec.factors.items():
            if isinstance(raw, dict):  # linked factor: keys vary together, one level per row
                if not raw:
                    raise StudyError(f"doe.factors.{name}", "linked factor without keys", "key = [levels], ...")
                cols = {k: _levels(f"doe.factors.{name}.{k}", v) for k, v in raw.items()}
                sizes = {len(v) for v in cols.values()}
                if len(sizes) != 1:
                    raise StudyError(f"doe.factors.{name}", "linked keys have different numbers of levels",
                                     "the same number of levels for every key")
                n = sizes.pop()
                labels = cols.pop(LINK_LABEL, None)
                if not cols:
                    raise StudyError(f"doe.factors.{name}", "linked factor without keys", "key = [levels], ...")
                axes.append([({k: cols[k][i] for k in cols},
                              {name: labels[i]} if labels is not None else {k: cols[k][i] for k in cols})
                             for i in range(n)])
            else:
                axes.append([({name: v}, {name: v}) for v in _levels(f"doe.factors.{name}", raw)])
        return [({k: v for part in combo for k, v in part[0].items()},
                 {k: v for part in combo for k, v in part[1].items()}) for combo in itertools.product(*axes)]
    if spec.method == "lhs":
        if not spec.ranges:
            raise StudyError("doe.ranges", "empty design: no ranges", "[doe.ranges] key = [low, high]")
        if spec.samples is None:
            raise StudyError("doe.samples", "missing for method lhs", ">= 1")
        from scipy.stats import qmc  # deferred: scipy.stats (0.3 s) only for method lhs, not in every lvmdo check

        ranges = [(k, *_range(f"doe.ranges.{k}", v)) for k, v in spec.ranges.items()]
        unit_cube = qmc.LatinHypercube(d=len(ranges), seed=spec.seed).random(spec.samples)
        out = []
        for row in unit_cube:
            case = {}
            for (key, lo, hi, unit, integer), u in zip(ranges, row):
                x = lo + float(u) * (hi - lo)
                x = int(round(x)) if integer else x
                case[key] = [x, unit] if unit else x
            out.append((case, dict(case)))
        return out
    # method == "list"
    if not spec.cases:
        raise StudyError("doe.cases", "empty design: no cases", "[[doe.cases]] tables of key = value")
    for k, case in enumerate(spec.cases):
        if not case:
            raise StudyError(f"doe.cases[{k}]", "empty case", "key = value pairs")
    return [(dict(c), dict(c)) for c in spec.cases]


# ----------------------------------------------------------------------------- overrides
def _expand_wildcards(data: dict, key: str, value) -> list[str]:
    """``a.b.*=v``: every item of the list at ``a.b`` set to ``v``, as one ``a.b=[v, v, ...]``
    override (``[[x, x, ...], "unit"]`` when ``v`` is ``[x, "unit"]``, the form a quantity list
    takes in a study file)."""
    parts = key.split(".")
    node = data
    for part in parts[:-1]:
        try:
            node = node[int(part)] if isinstance(node, list) and part.isdigit() else node[part]
        except (KeyError, IndexError, TypeError):
            raise StudyError(key, "no list to expand '*' over", "a dotted key ending in .* naming a list") from None
    if isinstance(node, list) and len(node) == 2 and isinstance(node[0], list) and isinstance(node[1], str):
        node = node[0]  # [[v1, v2], "unit"]
    if not isinstance(node, list):
        raise StudyError(key, "'*' must follow a list", "a dotted key ending in .* naming a list")
    prefix = ".".join(parts[:-1])
    n = len(node)
    full = [[value[0]] * n, value[1]] if _is_unit_pair(value) else [value] * n
    return [f"{prefix}={to_toml(full)}"]


def case_overrides(base: dict, common: dict, factors: dict) -> tuple[list[str], dict]:
    """The ``--set`` list of a case and the study dict it makes. Keys ending in ``.*`` apply last,
    so they fill lists that another factor (or ``[doe] set``) has sized."""
    plain = [(k, v) for k, v in list(common.items()) + list(factors.items()) if not k.endswith("." + WILDCARD)]
    wild = [(k, v) for k, v in list(common.items()) + list(factors.items()) if k.endswith("." + WILDCARD)]
    overrides = []
    for key, value in plain:
        if WILDCARD in key.split("."):
            raise StudyError(key, "'*' is allowed only as the last part", "a.b.* or a.b.0.c")
        text = f"{key}={to_toml(value)}"
        if parse_override(text)[1] != value:  # the --set text must read back as the same value
            raise StudyError(key, f"value {value!r} does not round-trip through --set")
        overrides.append(text)
    data = apply_overrides(base, overrides)
    for key, value in wild:
        extra = _expand_wildcards(data, key, value)
        data = apply_overrides(data, extra)
        overrides += extra
    return overrides, data


# ----------------------------------------------------------------------------- base study
def _unset(data: dict, key: str) -> None:
    node, parts = data, key.split(".")
    for part in parts[:-1]:
        node = node.get(part) if isinstance(node, dict) else None
    if not isinstance(node, dict) or parts[-1] not in node:
        raise StudyError("doe.unset", f"'{key}' is not in the base study", "dotted keys of tables in the base")
    del node[parts[-1]]



def resolve_base(base: str, doe_file: Path) -> Path:
    """``[doe] base`` relative to the DOE file, else a shipped example study (the catalog)."""
    here = (Path(doe_file).parent / base).resolve()
    if here.is_file():
        return here
    shipped = resolve_study(Path(base).stem)
    if shipped is not None and Path(shipped).is_file():
        return Path(shipped)
    raise StudyError("doe.base", f"'{base}' not found", "a study file relative to this DOE file, or a shipped example")


def build_design(study, doe_file: str | Path) -> Design:
    spec = study.doe
    base_path = resolve_base(spec.base, Path(doe_file))
    base = read_study_dict(base_path)
    for key in spec.unset:
        _unset(base, key)
    kind = (base.get("study") or {}).get("kind")
    if kind == "doe":
        raise StudyError("doe.base", "is itself a doe study", "a staging or trajectory study")
    sets = factor_sets(spec)
    if not sets:
        raise StudyError("doe", "empty design: no cases", "at least one case")
    cases, failures = [], []
    for k, (settings, display) in enumerate(sets):
        case = Case(k, settings, display)
        try:
            case.overrides, data = case_overrides(base, spec.set, settings)
            case.study = validate_study(data)
        except StudyError as exc:
            failures.append((case, exc))
            continue
        cases.append(case)
    if failures and len(failures) == len(sets) and len({e.one_line() for _, e in failures}) == 1:
        exc = failures[0][1]  # a key that fails whatever its value: misspelt, or not in the base
        raise StudyError(f"doe key {exc.field}", f"{exc.problem} (every case; base {base_path.name})", exc.allowed)
    if failures:
        case, exc = failures[0]
        more = f"; {len(failures) - 1} more failing case(s): {', '.join(str(c.index) for c, _ in failures[1:6])}" \
            + ("..." if len(failures) > 6 else "") if len(failures) > 1 else ""
        raise StudyError(f"doe case {case.index} ({case.label()}) -> {base_path.name}:{exc.field}",
                         exc.problem + more, exc.allowed)
    keys = list(dict.fromkeys(k for c in cases for k in c.factors))
    _check_plot(spec.plot, keys, cases)
    fingerprint = hashlib.sha256(json.dumps({"base": base, "set": {k: to_toml(v) for k, v in spec.set.items()},
                                             "cases": [c.overrides for c in cases]},
                                            sort_keys=True, default=str).encode()).hexdigest()[:24]
    return Design(study.study.name, base_path, kind, cases, keys, fingerprint)


def _check_plot(plot: dict, columns: list[str], cases: list) -> None:
    for name, value in plot.items():
        if name == "x_axis":
            if value not in DERIVED_AXES:
                raise StudyError("doe.plot.x_axis", f"unknown axis '{value}'", ", ".join(DERIVED_AXES))
            missing = [c.index for c in cases for k in NEEDS.get(value, ())
                       if getattr(c.study.target, k, None) is None] if value in NEEDS else []
            if missing:
                raise StudyError("doe.plot.x_axis", f"'{value}' needs target.{' and target.'.join(NEEDS[value])} "
                                 f"in every case (case {missing[0]} has none)", ", ".join(DERIVED_AXES))
            continue
        allowed = {"x": columns, "y": columns, "panels": columns, "z": list(NUMERIC) + columns}.get(name)
        if allowed is None:
            raise StudyError(f"doe.plot.{name}", "unknown field", "x, y, z, panels, x_axis")
        if value not in allowed:
            raise StudyError(f"doe.plot.{name}", f"'{value}' is not a column of the case table", ", ".join(allowed))


# ----------------------------------------------------------------------------- checks of the expanded design
def numeric_value(value):
    if isinstance(value, list) and len(value) == 2 and isinstance(value[1], str):
        value = value[0]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if math.isfinite(value) else None


def plot_spec(design, spec: dict, base_kind: str) -> dict | None:
    """x, y (or None), z, panels (or None) of the trade plot, from ``[doe.plot]`` or the factors."""
    records = list(design.cases)
    keys = list(dict.fromkeys(k for k, _ in design.columns()))
    numeric = [k for k in keys
               if all(numeric_value(c.factors.get(k)) is not None for c in records)
               and len({numeric_value(c.factors.get(k)) for c in records}) > 1]
    others = [k for k in keys if k not in numeric]
    z = spec.get("z") or ("glom" if base_kind == "staging" else "objective")
    axis = {"x_axis": spec.get("x_axis") or "value"}
    if spec.get("x"):
        return {"x": spec["x"], "y": spec.get("y"), "z": z, "panels": spec.get("panels"), **axis}
    if not numeric:
        return None
    if len(numeric) >= 2:
        rest = numeric[2:] + others
        return {"x": numeric[0], "y": numeric[1], "z": z, "panels": rest[0] if rest else None, **axis}
    return {"x": numeric[0], "y": None, "z": z, "panels": others[0] if others else None, **axis}


def usable(study) -> bool:
    """A case a warm start can start: a trajectory study, strategy direct, no refinement."""
    return (study.study.kind == "trajectory" and study.solve.strategy == "direct"
            and study.solve.refine_iterations == 0)


def check_doe_design(study, design) -> None:
    """Checks of ``[doe]`` against its expanded cases: warm starts, marks on the trade plot."""
    spec = study.doe
    if spec.warm_start:
        bad = next((c for c in design.cases if not usable(c.study)), None)
        if bad is not None:
            raise StudyError("doe.warm_start", f"starts trajectory cases of strategy direct without refinement from "
                             f"a solved neighbour, and case {bad.index} is a {bad.study.study.kind} study"
                             + (f" with strategy {bad.study.solve.strategy}" if bad.study.study.kind == "trajectory"
                                else ""), "warm_start = false, or a base of such trajectory cases")
    if spec.marks:
        plot = plot_spec(design, dict(spec.plot), design.base_kind)
        if plot is None or plot["y"] is not None:
            raise StudyError("doe.marks", "are drawn on the z(x) curves, and this design's plot is "
                             + ("none" if plot is None else "a z(x, y) contour plot"),
                             "a design with one numeric axis (plot.x without plot.y), or leave marks out")


def attach_design(study, doe_file) -> None:
    design = build_design(study, doe_file)
    check_doe_design(study, design)  # warm starts and marks against the expanded cases
    study.doe._design = design


def design_of(study) -> Design:
    design = study.doe._design
    if design is None:
        raise StudyError("doe", "the design was not expanded (load the study with lvmdo.study.load_study)")
    return design
