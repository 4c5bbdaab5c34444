"""The fixed pipeline every command runs: load → solve → report, dispatched on study kind.

A study kind maps (:data:`lvmdo.kinds.KINDS`) to an *approach* module with ``solve(study, run_dir, progress) -> Result``
and a *report* module with ``write_report(result, study, run_dir) -> list[Path]`` (and
optionally ``PLOT_MODULES``, the modules its plot workers import while the solve runs, see
:mod:`lvmdo.reports.render`).  The run directory also records the resolved study
(``study.toml``), so that ``lvmdo report RUN_DIR`` can rebuild the report without re-running.
A report module may also define ``EarlyPlots(study, run_dir)``: when the approach's ``solve``
takes ``on_solution``, the pipeline passes it, so that the plots are submitted as soon as the
solution exists (before the re-simulation), and hands it to ``write_report`` (``early``).


What OpenMDAO and Dymos print during a run (the total-coloring report, driver messages) and
the warnings raised go to ``run.log`` in the run directory, not to the terminal: the terminal
shows lvmdo's own progress and tables (``progress``, :mod:`lvmdo.reports.console`) only.
"""
from __future__ import annotations

import contextlib
import importlib
import inspect
import io
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from lvmdo.errors import StudyError
from lvmdo.kinds import KINDS
from lvmdo.reports import render
from lvmdo.reports.rundir import run_directory
from lvmdo.reports.study_file import write_study_file
from lvmdo.result import Result


@dataclass
class Outcome:
    result: Result
    run_dir: Path
    #: what is missing from the report (e.g. a plot job that failed); the run itself is complete
    report_errors: list[str] = field(default_factory=list)

    @property
    def exit_code(self) -> int:
        return 0 if self.result.converged and not self.report_errors else 1


def report_module(kind: str):
    return importlib.import_module(KINDS[kind][1])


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
def run_log(path: Path):
    """Python-level stdout and the warnings of the block go to ``path`` (created on the first
    write, appended to). Used by the pipeline around a solve and by a DOE around its cases."""
    log = _LazyLog(path)

    def to_log(message, category, filename, lineno, file=None, line=None):
        log.write(warnings.formatwarning(message, category, filename, lineno, line))

    try:
        with contextlib.redirect_stdout(log), warnings.catch_warnings():
            warnings.showwarning = to_log
            yield
    finally:
        log.close()


def _early_plots(approach, report, study, run_dir):
    """The report's ``EarlyPlots(study, run_dir)`` hook when the approach's ``solve`` takes an
    ``on_solution`` callback (a trajectory study), else None."""
    if not hasattr(report, "EarlyPlots") or "on_solution" not in inspect.signature(approach.solve).parameters:
        return None
    return report.EarlyPlots(study, run_dir)


def run_study(study, reports_root: str | Path, progress=None, modules: tuple[str, str] | None = None,
              **options) -> Outcome:
    """``modules`` (approach, report) replaces the kind's pair (``lvmdo sens``); ``options`` go to
    the approach's ``solve``."""
    approach_name, report_name = modules or KINDS[study.study.kind]
    report = importlib.import_module(report_name)
    errors = []
    # the plot workers start (and import matplotlib) now, while the solve runs
    with render.plot_pool(getattr(report, "PLOT_MODULES", ())):
        approach = importlib.import_module(approach_name)
        with run_directory(reports_root, study.study.name) as rd:
            study_file = write_study_file(study, rd.path)
            early = _early_plots(approach, report, study, rd.path)
            if early is not None:  # plots submitted as soon as the solution exists
                options = {**options, "on_solution": early}
            try:
                with run_log(Path(rd.path) / RUN_LOG):
                    result = approach.solve(study, rd.path, progress=progress, **options)
            except StudyError:  # bad input found by the solve: nothing written (exit 2)
                study_file.unlink(missing_ok=True)
                raise
            result.summary.setdefault("study", study.study.name)
            result.summary.setdefault("kind", study.study.kind)
            t0 = time.perf_counter()
            try:
                report.write_report(result, study, rd.path, **({"early": early} if early is not None else {}))
            except render.PlotError as exc:  # every other file is written; say what is missing
                errors.append(f"plots failed: {exc}")
            # what a kind's report records as missing without raising (a DOE's case reports)
            errors += [e for e in result.summary.get("report_errors") or [] if e not in errors]
            # the main process's time on the report, with the plots submitted early (drawn
            # there when there are no plot workers)
            result.summary["report_time"] = time.perf_counter() - t0 + (early.seconds if early is not None else 0.0)
            result.summary["plot_workers"] = render.active_workers()
    result.summary["run_dir"] = str(rd.final)
    return Outcome(result, rd.final, errors)
