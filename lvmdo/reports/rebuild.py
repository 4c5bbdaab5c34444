"""``lvmdo report RUN_DIR``: rebuild a run's report.md / report.html and plots from what the run
recorded (``summary.json``, its CSV tables, ``study.toml``), without solving anything.

A study kind's report module provides ``load_result(run_dir, summary, study) -> Result`` (the
inverse of its ``write_report`` for the data the report needs); this module only finds the
kind and calls ``write_report`` on what ``load_result`` gives, with the plot workers running.
"""
from __future__ import annotations

import importlib
import json
from pathlib import Path

from lvmdo.errors import StudyError
from lvmdo.kinds import KINDS
from lvmdo.pipeline import report_module
from lvmdo.reports import render
from lvmdo.reports.study_file import read_study_file

__all__ = ["rebuild_report"]


def rebuild_report(run_dir) -> list[Path]:
    """Rewrite the report files of ``run_dir``; returns the files written.

    Raises :class:`~lvmdo.errors.StudyError` (one line, exit 2) when ``run_dir`` is not a run
    directory, and :class:`lvmdo.reports.render.PlotError` when a plot fails (the rest is
    written).
    """
    run_dir = Path(run_dir)
    path = run_dir / "summary.json"
    if not run_dir.is_dir():
        raise StudyError("", "no such run directory", "a directory written by lvmdo run", file=str(run_dir))
    try:
        summary = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise StudyError("", "not a run directory (no summary.json)", "a directory written by lvmdo run",
                         file=str(run_dir)) from None
    except (OSError, ValueError) as exc:
        raise StudyError("summary.json", f"cannot read ({type(exc).__name__})", file=str(run_dir)) from None
    study = read_study_file(run_dir)
    kind = summary.get("kind") or (study.study.kind if study is not None else None)
    if kind not in KINDS:
        raise StudyError("summary.json:kind", f"is {kind!r}", ", ".join(KINDS), file=str(run_dir))
    report = report_module(kind)
    if not hasattr(report, "load_result"):
        raise StudyError("summary.json:kind", f"'{kind}' reports cannot be rebuilt yet", file=str(run_dir))
    if study is None and kind == "staging":
        raise StudyError("study.toml", "missing; a staging report needs the study", file=str(run_dir))
    summary.pop("report_errors", None)
    summary.pop("run_dir", None)
    result = report.load_result(run_dir, summary, study)
    if "sensitivity" in summary:  # a run of lvmdo sens: its sensitivity files and section as well
        report = importlib.import_module("lvmdo.reports.sensitivity_report")
    with render.plot_pool(getattr(report, "PLOT_MODULES", ())):
        return report.write_report(result, study, run_dir)
