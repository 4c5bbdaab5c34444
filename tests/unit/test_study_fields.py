"""Every field of every study kind changes the model or the output, or is rejected (issue 18).

The leaf fields are enumerated from the pydantic models of :mod:`lvmdo.study.schema` (a field
added later without a row below fails :func:`test_every_field_has_a_row`). Each (kind, field)
has one or more rows in ``ROWS``, looked up by the longest dotted prefix (a table's row
covers every field in it):

* ``A(set, ...)`` — acts: the study with the ``--set`` overrides ``set`` (and ``unset`` keys
  removed) is fingerprinted by a probe and must differ from the base study's fingerprint (both
  with ``context``). No NLP is solved: the probes build and set up the OpenMDAO problem(s) the
  kind's solve would build (design variables and constraints with bounds / ref, input and
  output values, every system's options, the driver's options, the flight plan), or record
  the problems a solution strategy would solve, or run the staging (fast), or write the report
  of a synthetic result (report-only fields such as ``[reference]``);
* ``R(set, field)`` — rejected: loading raises a one-line StudyError naming ``field``;
* ``I(reason, set)`` — inert for the reason given; with ``set`` the fingerprint must NOT change.

Kinds: ``staging``, ``trajectory``, the design approaches ``coupled`` and ``decoupled`` (Ch. 5),
``doe`` and ``sens`` (``lvmdo sens``: the ``[sensitivity]`` table of a trajectory study). A
design study is a trajectory study plus ``[design]``: a trajectory field without a row of its
own there uses the trajectory row, fingerprinted on the trajectory study the design's problems
are built from (``trajectory_study``, the reference design; the decoupled loop's inner
maximum-payload study): the trajectory rows show that the builder reads that study.

The rows and base studies are in ``tests/study_field_rows.py``; to cover a new field add one row
there, e.g. ``"vehicle.new_field": a("vehicle.new_field=2")`` in TRAJECTORY.
"""
from __future__ import annotations

import copy
import functools
import hashlib
import itertools
import json
from dataclasses import fields as dc_fields
from dataclasses import is_dataclass
from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest
from pydantic import BaseModel
from study_field_rows import BASES, ROWS, I, R, _tiny
from study_field_rows import DEFAULT_KINDS as KINDS

from lvmdo.errors import StudyError
from lvmdo.study.errors import _unwrap_model
from lvmdo.study.loader import apply_overrides, validate_study
from lvmdo.study.schema import Study

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "studies"


# =========================================================================== the schema's leaves
def leaf_fields(model=Study, prefix=""):
    """Dotted paths of every leaf field (a list of tables / a dict of tables counts as the table)."""
    out = []
    for name, info in model.model_fields.items():
        sub = _unwrap_model(info.annotation)
        out += leaf_fields(sub, f"{prefix}{name}.") if sub is not None else [prefix + name]
    return out


def rows_of(kind: str, leaf: str):
    """(rows, inherited) of a leaf: the longest-prefix row of ``kind``, else (design kinds) the
    trajectory row; ``sens`` rows cover [sensitivity] only (the rest is the trajectory study)."""
    if kind == "sens" and not leaf.startswith("sensitivity."):
        return None, False
    parts = leaf.split(".")
    for n in range(len(parts), 0, -1):
        row = ROWS.get((kind, ".".join(parts[:n])))
        if row is not None:
            return (row if isinstance(row, list) else [row]), False
    if kind in ("coupled", "decoupled"):
        found, _ = rows_of("trajectory", leaf)
        return found, True
    return None, False


CASES = [(kind, leaf, k) for kind in KINDS for leaf in leaf_fields()
         for k in range(len(rows_of(kind, leaf)[0] or []))]


def test_every_field_has_a_row():
    missing = [(kind, leaf) for kind in KINDS for leaf in leaf_fields()
               if kind != "sens" or leaf.startswith("sensitivity.")
               if rows_of(kind, leaf)[0] is None]
    assert not missing, f"fields without a row in tests/unit/test_study_fields.py ROWS: {missing}"
    # no row names a field that does not exist
    leaves = leaf_fields()
    stale = [key for key in ROWS if not any(leaf == key[1] or leaf.startswith(key[1] + ".") for leaf in leaves)]
    assert not stale, stale


# =========================================================================== building the studies
def _unset(data: dict, key: str) -> None:
    node, parts = data, key.split(".")
    for p in parts[:-1]:
        node = node[int(p)] if isinstance(node, list) else node[p]
    if isinstance(node, list):
        del node[int(parts[-1])]
    else:
        del node[parts[-1]]


def study_data(base: str, sets=(), unsets=(), tiny_file=None) -> dict:
    if base == "doe_trajectory":
        data = {"study": {"name": "fields_doe_traj", "kind": "doe"},
                "doe": {"base": str(tiny_file), "factors": {"vehicle.payload_mass": [400.0, 500.0]}}}
    else:
        data = BASES[base]()
    data = copy.deepcopy(data)
    for key in unsets:
        _unset(data, key)
    return apply_overrides(data, list(sets))


def load(data: dict):
    raw = copy.deepcopy(data)
    study = validate_study(data, [STUDIES])
    if study.study.kind == "doe":
        from lvmdo.study.doe_design import attach_design

        attach_design(study, ROOT / "fields_doe.toml")
    elif study.study.kind == "architecture":  # as lvmdo.study.load.load_study: the file's dict with the overrides
        from lvmdo.study.architecture_design import attach_architectures

        attach_architectures(study, ROOT / "fields_arch.toml", raw)
    elif study.study.kind == "dispersion":
        from lvmdo.study.dispersion_design import attach_dispersion

        attach_dispersion(study, ROOT / "fields_mc.toml")
    return study


# =========================================================================== fingerprints
def stable(x, depth: int = 0):
    """A comparable, hashable-by-json image of ``x``: numbers, strings, arrays (digest), dataclasses,
    pydantic models, OpenMDAO options; other objects by their public attributes (to a depth)."""
    from openmdao.core.system import System
    from openmdao.utils.options_dictionary import OptionsDictionary

    if x is None or isinstance(x, (bool, int, str)):
        return x
    if isinstance(x, float):
        return repr(x)
    if isinstance(x, np.generic):
        return stable(x.item(), depth)
    if isinstance(x, np.ndarray):
        arr = np.asarray(x)
        if arr.dtype == object:
            return [stable(v, depth + 1) for v in arr.ravel()]
        return ["array", list(arr.shape), hashlib.sha1(np.ascontiguousarray(arr, dtype=float).tobytes()).hexdigest()
                if arr.dtype.kind in "fiub" else str(arr.tolist())]
    if depth > 6:
        return type(x).__name__
    if isinstance(x, (list, tuple, set, frozenset)):
        items = sorted(x, key=repr) if isinstance(x, (set, frozenset)) else x
        return [stable(v, depth + 1) for v in items]
    if isinstance(x, dict):
        return {str(k): stable(v, depth + 1) for k, v in sorted(x.items(), key=lambda kv: str(kv[0]))}
    if isinstance(x, OptionsDictionary):
        return {k: stable(v["val"], depth + 1) for k, v in sorted(x._dict.items())}
    if isinstance(x, Study):  # a component holding the whole study: fingerprinted by what it builds
        return "Study"
    if isinstance(x, BaseModel):
        return stable(x.model_dump(), depth + 1)
    if is_dataclass(x) and not isinstance(x, type):
        return {f.name: stable(getattr(x, f.name), depth + 1) for f in dc_fields(x)}
    if isinstance(x, System):
        return x.pathname
    if isinstance(x, type) or callable(x) and not hasattr(x, "__dict__"):
        return getattr(x, "__qualname__", type(x).__name__)
    if isinstance(x, functools.partial):
        return [stable(x.func, depth + 1), stable(x.args, depth + 1), stable(x.keywords, depth + 1)]
    if callable(x) and hasattr(x, "__code__"):
        return [x.__qualname__, stable(getattr(x, "__closure__", None) and
                                       [c.cell_contents for c in x.__closure__], depth + 1)]
    if hasattr(x, "__dict__"):
        return [type(x).__name__, {k: stable(v, depth + 1) for k, v in sorted(vars(x).items())
                                   if not k.startswith("_")}]
    return type(x).__name__


_META = ("lower", "upper", "equals", "ref", "ref0", "scaler", "adder", "units", "size", "indices", "linear",
         "flat_indices", "parallel_deriv_color", "cache_linear_solution")


def problem_fingerprint(prob, extra=None) -> dict:
    """Design variables, constraints and objectives (bounds, scaling), every input / output value,
    every system's options and solver options, and the driver's options, after final_setup."""
    prob.final_setup()
    model = prob.model
    fp = {}
    for key, meta in (("desvars", model.get_design_vars(recurse=True, get_sizes=False)),
                      ("constraints", model.get_constraints(recurse=True, get_sizes=False)),
                      ("objectives", model.get_objectives(recurse=True, get_sizes=False))):
        for name, m in meta.items():
            fp[f"{key}:{name}"] = stable({k: m.get(k) for k in _META if k in m})
    for name, m in model.list_inputs(val=True, units=True, out_stream=None, return_format="dict").items():
        fp[f"in:{name}"] = stable([m["val"], m.get("units")])
    for name, m in model.list_outputs(val=True, units=True, out_stream=None, return_format="dict").items():
        fp[f"out:{name}"] = stable([m["val"], m.get("units")])
    for s in model.system_iter(recurse=True, include_self=True):
        fp[f"options:{s.pathname}"] = stable(s.options)
        for attr in ("nonlinear_solver", "linear_solver"):
            solver = getattr(s, attr, None)
            if solver is not None:
                fp[f"{attr}:{s.pathname}"] = [type(solver).__name__, stable(solver.options)]
        for attr in ("time_options", "state_options", "control_options", "parameter_options", "refine_options"):
            if hasattr(s, attr):
                fp[f"{attr}:{s.pathname}"] = stable(getattr(s, attr))
    drv = prob.driver
    fp["driver"] = [type(drv).__name__, stable(drv.options), stable(getattr(drv, "opt_settings", {}))]
    for k, v in (extra or {}).items():
        fp[f"extra:{k}"] = stable(v)
    return fp


def _tp_extra(tp) -> dict:
    return {"r0": tp.r0, "v0": tp.v0, "plan": tp.plan, "settings": tp.settings, "constraints": tp.constraints}


def _build_trajectory(study, extension=None):
    from lvmdo.drivers.study_driver import make_study_driver
    from lvmdo.trajectory.builder import build_trajectory_problem

    return build_trajectory_problem(study, make_study_driver(study.driver), extension=extension)


def _design_parts(study):
    """(resolved study, designed stages, reference values, the trajectory study its problem is built from)."""
    from lvmdo.vehicle.design import designed_stages, reference_design, resolve_design_study, trajectory_study

    resolved, equivalent = resolve_design_study(study)
    stages = designed_stages(resolved)
    values = reference_design(resolved, stages, delta_v=resolved.design.reference_delta_v)
    if resolved.design.approach == "decoupled":
        from lvmdo.approaches.decoupled_design import InnerTrajectoryComp

        inner = InnerTrajectoryComp(study=resolved, stages=stages, run_dir=".")
        return resolved, stages, values, inner.inner_study(np.array([values.m_p[d.name] for d in stages]))
    return resolved, stages, values, trajectory_study(resolved, stages, values)


def probe_problem(study, tmp):
    kind = study.study.kind
    if kind == "trajectory":
        tp = _build_trajectory(study)
        return problem_fingerprint(tp.prob, _tp_extra(tp))
    resolved, stages, values, tstudy = _design_parts(study)
    if resolved.design.approach == "coupled":
        from lvmdo.design.coupling import DesignCoupling

        tp = _build_trajectory(tstudy, DesignCoupling(resolved, stages, values))
        return problem_fingerprint(tp.prob, _tp_extra(tp))
    from lvmdo.approaches.decoupled_design import build_outer_problem

    outer = build_outer_problem(resolved, stages, tmp)
    fp = {f"outer:{k}": v for k, v in problem_fingerprint(outer).items()}
    tp = _build_trajectory(tstudy)
    return {**fp, **{f"inner:{k}": v for k, v in problem_fingerprint(tp.prob, _tp_extra(tp)).items()}}


def probe_tstudy(study, tmp):
    """A design's inputs to the trajectory builder: the trajectory study of its reference design
    (coupled) or of the inner problem at the reference staging (decoupled), the designed stages
    and the reference values."""
    resolved, stages, values, tstudy = _design_parts(study)
    return {"tstudy": stable(tstudy.model_dump()), "stages": stable(stages), "values": stable(values)}


def _evaluated(study):
    """The built problem with its guess, evaluated once (run_model: timeseries of the guess)."""
    from lvmdo.trajectory.guess import apply_guess

    tp = _build_trajectory(study)
    apply_guess(study, tp)
    tp.prob.run_model()
    return tp


def probe_guess(study, tmp):
    tp = _evaluated(study)
    return problem_fingerprint(tp.prob, _tp_extra(tp))


def probe_impacts(study, tmp):
    """The separated stages' impact points from the guess (lvmdo.post.stage_impacts)."""
    from lvmdo.post.solution import extract_solution
    from lvmdo.post.stage_impacts import stage_impacts

    tp = _evaluated(study)
    return {"impacts": stable(stage_impacts(study, tp, extract_solution(tp)))}


def _light(prob) -> dict:
    """What a solve would see of a problem: its name, variables and constraints with bounds, grids."""
    fp = {"name": prob._name}
    m = prob.model
    for key, meta in (("desvars", m.get_design_vars(recurse=True, get_sizes=False)),
                      ("constraints", m.get_constraints(recurse=True, get_sizes=False))):
        fp[key] = {n: stable({k: v.get(k) for k in ("lower", "upper", "equals", "ref", "size")}) for n, v in
                   meta.items()}
    for s in m.system_iter(recurse=True, typ=None):
        if hasattr(s, "refine_options"):
            fp[f"grid:{s.pathname}"] = [stable(s.refine_options), stable(s.options["transcription"].options)]
    return fp


def probe_strategy(study, tmp, monkeypatch):
    """The problems a solve of this study would solve, in order, with every driver run replaced by
    one evaluation of the model (no NLP solve)."""
    from lvmdo.approaches.trajectory_study import openmdao_workdir

    if study.study.kind == "design":
        return _coupled_strategy(study, tmp, monkeypatch)
    calls = []

    def fake_run_driver(self, case_prefix=None, reset_iter_counts=True):
        self.run_model()
        calls.append(_light(self))
        return False

    monkeypatch.setattr(om.Problem, "run_driver", fake_run_driver)
    from lvmdo.trajectory.guess import apply_guess
    from lvmdo.trajectory.strategy import run_strategy

    with openmdao_workdir(tmp):
        tp = _build_trajectory(study)
        apply_guess(study, tp)
        run_strategy(study, tp)
    return {"calls": stable(calls), "settings": stable(tp.settings)}


def _coupled_strategy(study, tmp, monkeypatch):
    from lvmdo.approaches import design_study
    from lvmdo.vehicle.design import resolve_design_study, trajectory_study

    calls = []

    def fake_solve(st, stages, values, run_dir, progress=None, strategy=None, warm=None):
        calls.append([stable(trajectory_study(st, stages, values).model_dump()), warm is not None])
        return {"status": "optimal", "info": {"iterations": 0}, "timing": {"solve": 0.0}, "tp": None,
                "started_from": "guess"}, values

    monkeypatch.setattr(design_study, "snapshot", lambda tp: {"phases": {}})  # a later step starts warm
    monkeypatch.setattr(design_study, "solve_design_nlp", fake_solve)
    monkeypatch.setattr(design_study, "_glom_of", lambda run: 0.0)
    monkeypatch.setattr(design_study, "design_result", lambda *args: None)
    design_study.solve_coupled(resolve_design_study(study)[0], tmp)
    return {"calls": calls}


def probe_staging(study, tmp):
    from lvmdo.approaches.staging_study import solve

    res = solve(study, tmp)
    return {"summary": stable(res.summary), "sweeps": stable(res.data.get("sweeps"))}


def _synthetic(study):
    import sys

    sys.path.insert(0, str(Path(__file__).parent))
    from report_fixtures import synthetic_result

    res = synthetic_result()
    if study.reference:
        from lvmdo.approaches.trajectory_study import reference_summary

        res.summary["reference"] = reference_summary(study)  # as summarize / design_result
    return res


def probe_report(study, tmp):
    """report.md of a synthetic result (staging: of the staging result) for this study."""
    kind = study.study.kind
    if kind == "staging":
        from lvmdo.approaches.staging_study import solve
        from lvmdo.reports.staging_report import _write_markdown

        res = solve(study, tmp)
        return {"report": _write_markdown(res, study, Path(tmp), res.data.get("sweeps") or []).read_text()}
    from lvmdo.reports.trajectory_sections import write_markdown as _write_markdown

    if kind == "design":
        study = _design_parts(study)[3]
    return {"report": _write_markdown(_synthetic(study), study, Path(tmp), None, [], None).read_text()}


def probe_doe(study, tmp):
    from lvmdo.pipeline.doe import _default_case_reports, _warm_starts
    from lvmdo.study.doe_design import design_of, plot_spec

    design = design_of(study)
    return {"name": design.name, "base": str(design.base_path), "kind": design.base_kind,
            "cases": [c.overrides for c in design.cases], "factors": stable([c.factors for c in design.cases]),
            "columns": stable(design.columns()), "fingerprint": design.fingerprint,
            "plot": stable(plot_spec(design, dict(study.doe.plot), design.base_kind)),
            "case_reports": _default_case_reports(design, study.doe), "warm": _warm_starts(study.doe, design) is not None}


def probe_doe_report(study, tmp):
    """report.md and the trade plot of the DOE with a made-up result per case (glom = 1e5 + case)."""
    from lvmdo.reports.doe_report import write_report
    from lvmdo.result import Result
    from lvmdo.study.doe_design import design_of

    design = design_of(study)
    records = {c.index: {"case": c.index, "status": "optimal", "message": "", "factors": c.factors,
                         "glom": 1.0e5 + c.index} for c in design.cases}
    summary = {"status": "optimal", "n_cases": len(records), "n_recorded": len(records), "n_failed": 0,
               "wall_time": 1.0, "ranks": 1, "n_run_now": len(records), "statuses": {"optimal": len(records)}}
    files = write_report(Result("doe", "optimal", summary, {"design": design, "records": records}), study, tmp)
    return {p.name: hashlib.sha1(p.read_bytes()).hexdigest() for p in files
            if p.suffix in (".md", ".png")}


def probe_sens(study, tmp):
    """What lvmdo sens computes from the table before and after the solve: the parsed parameters,
    the --check plan (lvmdo.approaches.sensitivity_study.checked_parameters) and the summary's
    settings."""
    from types import SimpleNamespace

    from lvmdo.approaches.sensitivity_study import _sensitivity_summary, checked_parameters
    from lvmdo.reports.sensitivity_plots import tornado_bars
    from lvmdo.study.sensitivity_spec import parse_parameter

    spec = study.sensitivity
    refs = [parse_parameter(n, study) for n in spec.parameters]
    # the summary (and its tornado chart) of made-up multipliers: dJ/dθ = 1 per parameter at θ = 300
    kkt = SimpleNamespace(objective="m", objective_value=1.0e3, residual=0.0, n_active=0, sign_violations=0,
                          active_tol=spec.active_tol, residuals={})
    items = [SimpleNamespace(derivative=1.0, value=300.0,
                             as_dict=lambda r=r: {"name": r.name, "unit": "s", "value": 300.0, "derivative": 1.0})
             for r in refs]
    sens = _sensitivity_summary("max_final_mass", spec, {"kkt": kkt, "items": items, "driver": {}, "time": 0.0}, True)
    return {"refs": stable(refs), "check": stable(checked_parameters(spec, refs)), "tornado": stable(tornado_bars(sens))}


def probe_kkt(study, tmp):
    """The KKT multipliers' active set at the evaluated guess with the table's active_tol."""
    from lvmdo.post.sensitivity import kkt_multipliers

    tp = _evaluated(study)
    kkt = kkt_multipliers(tp.prob, active_tol=study.sensitivity.active_tol)
    return {"active_tol": stable(kkt.active_tol), "n_active": kkt.n_active}


def _motor_result(study, tmp):
    """The motor study's result without its fit (the burn-back of the study's own dimensions)."""
    from lvmdo.approaches.motor_study import solve

    return solve(study.model_copy(update={"motor": study.motor.model_copy(update={"fit": None})}), tmp)


def probe_motor(study, tmp):
    """The burn-back summary (figures, masses, inputs used) of the study's dimensions."""
    return {"summary": stable(_motor_result(study, tmp).summary)}


def probe_motor_fit(study, tmp):
    """The [motor.fit] problem as built and evaluated once at the start (design variables,
    constraints, the objective's value, driver options)."""
    from lvmdo.approaches.motor_fit import build_fit_problem
    from lvmdo.study.motor_checks import motor_propellant

    prob = build_fit_problem(study.motor, motor_propellant(study.motor)[1])
    prob.run_model()
    return problem_fingerprint(prob)


def probe_motor_report(study, tmp):
    """report.md of the motor study's result without its fit."""
    from lvmdo.reports.motor_report import _write_markdown

    return {"report": _write_markdown(_motor_result(study, tmp), study, Path(tmp)).read_text()}


def probe_architectures(study, tmp):
    """The expanded architectures: every generated (validated) coupled design study, its factors,
    reference sizing and stage labels, and the infeasible ones with their reason (not the design's
    fingerprint: a hash of the whole file's dict, which any field changes)."""
    from lvmdo.study.architecture_design import architectures_of

    design = architectures_of(study)
    return {"cases": stable([[c.factors, c.study.model_dump()] for c in design.cases]), "infeasible": stable(design.infeasible),
            "references": stable(design.references), "stages": stable(design.stages),
            "columns": stable(design.columns())}


def probe_arch_runner(study, tmp, monkeypatch):
    """What lvmdo.pipeline.architecture.run_architectures hands the DOE runner (run_doe replaced):
    the design and the case-report choice the runner makes from its options."""
    from lvmdo.pipeline import architecture
    from lvmdo.pipeline.doe import _default_case_reports

    seen = {}

    class _Stop(Exception):
        pass

    def fake_run_doe(st, **kw):
        seen.update(kw)
        raise _Stop

    monkeypatch.setattr(architecture, "run_doe", fake_run_doe)
    with pytest.raises(_Stop):
        architecture.run_architectures(study, run_dir=tmp)
    design = seen["design"]
    return {"n_cases": len(design.cases), "case_reports": stable(_default_case_reports(design, seen["options"])),
            "warm": seen["options"].warm_start}


def probe_arch_search(study, tmp):
    """The genetic search's generations, each design replaced by its ideal GLOM (the DOE's solve hook)."""
    from lvmdo.pipeline.architecture import run_architectures
    from lvmdo.result import Result
    from lvmdo.study.architecture_design import architectures_of

    design = architectures_of(study)
    study.architecture.case_reports = False

    def hook(case, case_study, run_dir):
        return Result("design", "optimal", {"glom": design.references[case.factors["architecture"]]["glom_ideal"]})

    out = run_architectures(study, run_dir=Path(tmp) / f"search_{next(_SEARCHES)}", solve_hook=hook)
    return {"history": stable([h["architectures"] for h in out.result.summary["search"]["history"]])}


_SEARCHES = itertools.count()


def probe_dispersion(study, tmp):
    """The expanded samples: their --set overrides, deviations, σ and the fingerprint."""
    from lvmdo.study.dispersion_design import dispersion_of

    d = dispersion_of(study)
    return {"name": d.name, "base": str(d.base_path), "cases": [c.overrides for c in d.cases],
            "deviations": stable(d.deviations.tolist()), "sigmas": stable(d.sigmas), "fingerprint": d.fingerprint}


def probe_disp_run(study, tmp):
    """What the run makes of the settings: the case-report choice, the nominal's sensitivity names,
    and the statistics and report of made-up samples (objective 1000 - sample)."""
    from lvmdo.pipeline import dispersion as mod
    from lvmdo.pipeline.doe import SweepOptions, _default_case_reports
    from lvmdo.reports.dispersion_report import _lines
    from lvmdo.study.dispersion_design import dispersion_of

    design = dispersion_of(study)
    spec = study.dispersion
    nominal = {"status": "optimal", "objective": 1000.0, "objective_kind": "max_payload", "payload": 1000.0,
               "orbit": {}, "wall_time": 0.0, "summary": {}, "sensitivity": []}
    records = {c.index: {"case": c.index, "status": "optimal", "message": "", "factors": c.factors,
                         "summary": {"objective": 1000.0 - c.index, "open_loop": {"success": False}}}
               for c in design.cases}
    out = mod._conclude_with(nominal)(study, design, records, True, Path(tmp), 1.0, len(records), 1)
    s = out.result.summary
    return {"summary": stable({k: s.get(k) for k in ("reserve", "worst", "open_loop", "convergence")}),
            "report": "\n".join(_lines(out.result, study)), "linear": mod.linear_names(design, spec),
            "case_reports": _default_case_reports(design, SweepOptions(spec.case_reports))}


def probe_arch_report(study, tmp):
    """report.md of the architecture study with a made-up record per architecture (glom = 1e5 + case)."""
    from lvmdo.pipeline.architecture import architecture_row
    from lvmdo.reports.architecture_report import _write_markdown
    from lvmdo.result import Result
    from lvmdo.study.architecture_design import architectures_of

    design = architectures_of(study)
    rows = []
    for c in design.cases:
        name = c.factors["architecture"]
        record = {"case": c.index, "status": "optimal", "message": "", "factors": c.factors,
                  "summary": {"glom": 1.0e5 + c.index}}
        rows.append(architecture_row(name, record, design.references[name], design.stages[name]))
    infeasible = [{"architecture": n, "status": "infeasible", "message": why} for n, why in design.infeasible]
    summary = {"status": "optimal", "n_cases": len(rows), "n_failed": 0, "n_infeasible": len(infeasible),
               "ranks": 1, "wall_time": 1.0, "architectures": rows, "infeasible": infeasible, "pareto": [],
               "best": rows[0]["architecture"], "payload_mass": study.requirement.payload_mass}
    return {"report": _write_markdown(Result("architecture", "optimal", summary, {"design": design}), study,
                                      Path(tmp)).read_text()}


PROBES = {"problem": probe_problem, "tstudy": probe_tstudy, "guess": probe_guess, "impacts": probe_impacts,
          "strategy": probe_strategy, "staging": probe_staging, "report": probe_report, "doe": probe_doe,
          "doe_report": probe_doe_report, "sens": probe_sens, "kkt": probe_kkt, "motor": probe_motor,
          "motor_fit": probe_motor_fit, "motor_report": probe_motor_report, "architectures": probe_architectures,
          "arch_runner": probe_arch_runner, "arch_report": probe_arch_report,
          "arch_search": probe_arch_search, "dispersion": probe_dispersion, "disp_run": probe_disp_run}
DEFAULT_PROBE = {"staging": "staging", "trajectory": "problem", "coupled": "problem", "decoupled": "problem",
                 "doe": "doe", "sens": "sens", "motor": "motor", "architecture": "architectures",
                 "dispersion": "dispersion"}


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    """The probes' run directory (one for the module: a path in a fingerprint is the same for all)."""
    return tmp_path_factory.mktemp("fields_work")


@pytest.fixture(scope="module")
def tiny_file(tmp_path_factory):
    """The tiny trajectory study as a file (the base of a DOE)."""
    from lvmdo.reports.study_file import write_study_file

    d = tmp_path_factory.mktemp("tiny")
    return write_study_file(validate_study(_tiny()), d)


@pytest.fixture
def coarse_nrlmsis(monkeypatch):
    """NRLMSISE-00 tables on a 20 km grid (51 heights): the same inputs, a fast evaluation."""
    from lvmdo.atmosphere import nrlmsis_table as mod
    from lvmdo.trajectory import dynamics

    # dynamics builds the tables (its module-level name is the one to replace)
    monkeypatch.setattr(dynamics, "build_nrlmsis_table", functools.partial(mod.build_nrlmsis_table, dh=20.0e3))
    dynamics._nrlmsis_cached.cache_clear()
    yield
    dynamics._nrlmsis_cached.cache_clear()


_FP_CACHE: dict = {}


def fingerprint(probe, data, tmp, monkeypatch):
    key = (probe, json.dumps(data, sort_keys=True, default=str))
    if key not in _FP_CACHE:
        study = load(copy.deepcopy(data))
        fn = PROBES[probe]
        with monkeypatch.context() as mp:
            _FP_CACHE[key] = fn(study, tmp, mp) if probe in ("strategy", "arch_runner") else fn(study, tmp)
    return _FP_CACHE[key]


def _differences(fa: dict, fb: dict) -> list[str]:
    return sorted(k for k in set(fa) | set(fb) if fa.get(k) != fb.get(k))


@pytest.mark.parametrize("kind, leaf, k", CASES, ids=[f"{kind}:{leaf}:{k}" for kind, leaf, k in CASES])
def test_field(kind, leaf, k, work, monkeypatch, coarse_nrlmsis, tiny_file):
    rows, inherited = rows_of(kind, leaf)
    row = rows[k]
    base = getattr(row, "base", None) or kind
    if isinstance(row, R):
        data = study_data(base, row.context + row.set, row.unset, tiny_file)
        with pytest.raises(StudyError) as err:
            load(data)
        text = err.value.one_line()
        assert "\n" not in text and err.value.field == row.field and "(allowed: " in text, text
        return
    if isinstance(row, I) and not row.set:
        assert row.reason  # documented inert (see the reason)
        return
    probe = row.probe or DEFAULT_PROBE[kind]
    if inherited and probe != "report":  # a trajectory row on a design: the builder's input study
        probe = "tstudy"
    ctx_unset = getattr(row, "context_unset", ())
    fa = fingerprint(probe, study_data(base, row.context, ctx_unset, tiny_file), work, monkeypatch)
    fb = fingerprint(probe, study_data(base, row.context + row.set, ctx_unset + row.unset, tiny_file), work,
                     monkeypatch)
    diff = _differences(fa, fb)
    if isinstance(row, I):
        assert not diff, f"{kind}:{leaf} is documented inert ({row.reason}) but changes {diff[:10]}"
    else:
        assert diff, f"{kind}:{leaf}: {row.set} (unset {row.unset}) changes nothing the {probe} probe sees"
