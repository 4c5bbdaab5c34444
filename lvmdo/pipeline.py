"""The fixed pipeline every command runs: load → solve → report, dispatched on study kind.

A study kind maps to an *approach* module with ``solve(study, run_dir, progress) -> Result``
and a *report* module with ``write_report(result, study, run_dir) -> list[Path]``.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path

from lvmdo.reports.rundir import run_directory
from lvmdo.result import Result

APPROACHES = {
    "staging": ("lvmdo.approaches.staging_study", "lvmdo.reports.staging_report"),
    "trajectory": ("lvmdo.approaches.trajectory_study", "lvmdo.reports.trajectory_report"),
    "design": ("lvmdo.approaches.design_study", "lvmdo.reports.design_report"),
}


@dataclass
class Outcome:
    result: Result
    run_dir: Path

    @property
    def exit_code(self) -> int:
        return 0 if self.result.converged else 1


def run_study(study, reports_root: str | Path, progress=None, modules: tuple[str, str] | None = None,
              **options) -> Outcome:
    """``modules`` (approach, report) replaces the kind's pair (``lvmdo sens``); ``options`` go to
    the approach's ``solve``."""
    approach_name, report_name = modules or APPROACHES[study.study.kind]
    approach = importlib.import_module(approach_name)
    report = importlib.import_module(report_name)
    with run_directory(reports_root, study.study.name) as rd:
        result = approach.solve(study, rd.path, progress=progress, **options)
        result.summary.setdefault("study", study.study.name)
        result.summary.setdefault("kind", study.study.kind)
        report.write_report(result, study, rd.path)
    result.summary["run_dir"] = str(rd.final)
    return Outcome(result, rd.final)
