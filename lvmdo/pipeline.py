"""The fixed pipeline every command runs: load → solve → report, dispatched on study kind.

A study kind maps to an *approach* module with ``solve(study, run_dir, progress) -> Result``
and a *report* module with ``write_report(result, study, run_dir) -> list[Path]``.

What OpenMDAO and Dymos print during a run (the total-coloring report, driver messages) and
the warnings raised go to ``run.log`` in the run directory, not to the terminal: the terminal
shows lvmdo's own progress and tables (``progress``, :mod:`lvmdo.reports.console`) only.
"""
from __future__ import annotations

import contextlib
import importlib
import io
import warnings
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


#: file in the run directory that receives what OpenMDAO / Dymos print, and the warnings
RUN_LOG = "run.log"


class _LazyLog(io.TextIOBase):
    """A text stream that creates its file on the first write (no empty run.log)."""

    def __init__(self, path: Path):
        self.path, self._f = path, None

    def writable(self) -> bool:
        return True

    def write(self, text: str) -> int:
        if text and self._f is None:
            self._f = open(self.path, "a", encoding="utf-8")
        return self._f.write(text) if text else 0

    def flush(self) -> None:
        if self._f is not None:
            self._f.flush()

    def close(self) -> None:
        f, self._f = self._f, None
        if f is not None:
            f.close()
        super().close()


@contextlib.contextmanager
def _run_log(path: Path):
    """Python-level stdout and the warnings of the block go to ``path``."""
    log = _LazyLog(path)

    def to_log(message, category, filename, lineno, file=None, line=None):
        log.write(warnings.formatwarning(message, category, filename, lineno, line))

    try:
        with contextlib.redirect_stdout(log), warnings.catch_warnings():
            warnings.showwarning = to_log
            yield
    finally:
        log.close()


def run_study(study, reports_root: str | Path, progress=None) -> Outcome:
    approach_name, report_name = APPROACHES[study.study.kind]
    approach = importlib.import_module(approach_name)
    report = importlib.import_module(report_name)
    with run_directory(reports_root, study.study.name) as rd:
        with _run_log(Path(rd.path) / RUN_LOG):
            result = approach.solve(study, rd.path, progress=progress)
        result.summary.setdefault("study", study.study.name)
        result.summary.setdefault("kind", study.study.kind)
        report.write_report(result, study, rd.path)
    result.summary["run_dir"] = str(rd.final)
    return Outcome(result, rd.final)
