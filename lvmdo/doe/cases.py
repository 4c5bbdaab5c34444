"""One DOE case: a complete run of the base study, turned into a JSON record.

A case never raises: an exception, a failed validation or a non-converged optimizer becomes a
record with its status and message, so the sweep goes on (failures are data). Staging cases run
in-process without a report (microseconds each); other kinds write the base study's full report
into ``cases/case_NNNN/`` unless ``[doe] case_reports`` says otherwise. A trajectory case without
a report is *lean* (:func:`lvmdo.approaches.trajectory_study.solve`): no per-iteration recorder,
no re-simulation or impact points; its row of the case table is the same.

With ``pending`` (a list; the DOE passes one when plot workers run) a case whose report module
has ``start_report`` leaves its report *pending*: everything but the plots and the two reports
is written, the plots are drawing in the workers, and :func:`finish_report` completes it later
(after the next case's solve), then gives the case directory its final name. The case's record
already names that directory; a run killed in between leaves a ``.partial`` directory, which
``--resume`` removes and whose case it runs again (:func:`lvmdo.pipeline.doe.run_doe`).
"""
from __future__ import annotations

import importlib
import math
import os
import shutil
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

from lvmdo.kinds import KINDS
from lvmdo.result import STATUSES
from lvmdo.study.doe_design import NUMERIC
from lvmdo.trajectory.warm import initializer
from lvmdo.writers import _jsonable

#: numeric outputs recorded for every case (NaN where a kind does not have them)
STATUS_CODE = {s: float(k) for k, s in enumerate(STATUSES)}


def case_dir_name(index: int) -> str:
    return f"case_{index:04d}"


def _number(x) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return math.nan
    return v if math.isfinite(v) else math.nan


def _numbers(kind: str, summary: dict) -> dict:
    out = {k: math.nan for k in NUMERIC}
    if kind == "staging":
        out["objective"] = _number(summary.get("glom"))
        out["glom"] = _number(summary.get("glom"))
        out["payload_mass"] = _number(summary.get("payload_mass"))
    else:
        for k in ("objective", "glom", "payload_mass", "final_mass"):
            out[k] = _number(summary.get(k))
        out["iterations"] = _number((summary.get("nlp") or {}).get("iterations"))
    return out


def release_caches() -> int:
    """Empty the per-instance method caches that outlive a case; returns how many were cleared.

    Dymos 1.15 decorates three methods of ``ControlInterpComp`` with ``functools.lru_cache``
    (128 entries, keyed by the component): every entry keeps a solved case's component alive and,
    through its vectors, that problem's arrays. Measured on a Delta III lean sweep: RSS +3.3 MB a
    case (199.5 -> 250.2 MB from case 2 to case 20, 1.25x; benchmarks/doe_memory.py). The caches
    only spare recomputing three flags during a run, so they are emptied after each case."""
    try:
        from dymos.transcriptions.common.control_comp import ControlInterpComp  # deferred: a Dymos internal, guarded
    except ImportError:  # another Dymos layout: nothing of ours to clear
        return 0
    n = 0
    for attr in vars(ControlInterpComp).values():
        if hasattr(attr, "cache_clear"):
            attr.cache_clear()
            n += 1
    return n


def run_case(case, doe_dir: Path, case_reports: bool, solve_hook=None, warm=None, pending: list | None = None) -> dict:
    """Run ``case`` (a :class:`lvmdo.study.doe_design.Case`); returns its record (JSON-able dict).

    ``solve_hook(case, study, run_dir)`` replaces the approach's solve (tests inject failures);
    ``warm`` (:class:`lvmdo.trajectory.warm.WarmStarts`) starts trajectory cases from a solved neighbour;
    ``pending``: a list that receives the case's :class:`PendingCase` when its report is left
    pending (see the module docstring), for :func:`finish_report`."""
    study = case.study
    kind = study.study.kind
    t0 = time.perf_counter()
    status, message, summary, rel_dir = "failed", "", {}, None
    cases_root = Path(doe_dir) / "cases"
    final = cases_root / case_dir_name(case.index)
    work = None
    try:
        approach_name, report_name = KINDS[kind]
        lean = {"lean": True} if kind == "trajectory" and not case_reports else {}
        solve = solve_hook or (lambda c, s, d: importlib.import_module(approach_name).solve(s, d, progress=None, **lean))
        if kind == "staging" and not case_reports:
            result = solve(case, study, None)
        else:
            work = cases_root / f".{case_dir_name(case.index)}.{os.getpid()}.partial"
            shutil.rmtree(work, ignore_errors=True)
            work.mkdir(parents=True)
            result = None
            source = warm.neighbour(case) if warm is not None and solve_hook is None else None
            if source is not None:
                result = importlib.import_module(approach_name).solve(study, work, progress=None, guess=False,
                                                                      initial=initializer(source[1]), **lean)
                warm_info = {"from_case": source[0].index, "iterations": _numbers(kind, result.summary)["iterations"],
                             "status": result.status, "fallback": not result.converged}
                if not result.converged:  # fall back to the automatic guess, in a clean directory
                    shutil.rmtree(work, ignore_errors=True)
                    work.mkdir(parents=True)
                    result = None
            if result is None:
                result = solve(case, study, work)
            if source is not None:
                result.summary["warm_start"] = warm_info
            if warm is not None and result.converged:
                warm.remember(case, result)
            if case_reports:
                report = importlib.import_module(report_name)
                if pending is not None and hasattr(report, "start_report"):
                    pending.append(PendingCase(case.index, report.start_report(result, study, work), work, final))
                else:
                    report.write_report(result, study, work)
                    _move(work, final)
                rel_dir = str(final.relative_to(doe_dir))
                work = None
        status, summary = result.status, result.summary
        if status not in ("optimal", "acceptable"):
            message = str((summary.get("nlp") or {}).get("message") or status)
    except Exception as exc:  # noqa: BLE001 - every failure of a case is recorded, the sweep goes on
        status = "failed"
        message = f"{type(exc).__name__}: {exc}".splitlines()[0][:500]
        summary = {"traceback": traceback.format_exc(limit=8)}
    finally:
        if work is not None:
            shutil.rmtree(work, ignore_errors=True)
        if kind != "staging":
            release_caches()
    record = {"case": case.index, "status": status, "message": message,
              "wall_time": time.perf_counter() - t0, "factors": case.factors, "overrides": case.overrides,
              "run_dir": rel_dir}
    record.update(_numbers(kind, summary))
    record["warm_start"] = summary.get("warm_start")
    record["summary"] = summary
    return _jsonable(record)


def _move(work: Path, final: Path) -> None:
    shutil.rmtree(final, ignore_errors=True)  # left by an attempt killed before its record
    os.replace(work, final)


@dataclass
class PendingCase:
    """A case whose report is still pending: ``report.finish()`` writes it into ``work``, which
    then becomes ``final``."""

    index: int
    report: object
    work: Path
    final: Path


def finish_report(item: PendingCase) -> str | None:
    """Complete a pending case report and move its directory to its final name; None, or what
    is missing from the report (a failed plot: the report says so, the directory is kept)."""
    errors = []
    for step in (item.report.finish, lambda: _move(item.work, item.final)):
        try:
            step()
        except Exception as exc:  # noqa: BLE001 - one case's report must not stop the sweep
            errors.append(f"{type(exc).__name__}: {exc}".splitlines()[0][:500])
    return f"case {item.index}: {'; '.join(errors)}" if errors else None
