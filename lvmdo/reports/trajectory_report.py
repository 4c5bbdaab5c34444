"""Report of a trajectory study: summary.json, trajectory.csv/.xlsx, plots/*.png, report.md.

:func:`write_report` is what the pipeline calls after the solve step.  It reads the
``summary.json`` contract filled by the solve step (:mod:`lvmdo.approaches.trajectory_study`)
and the solved :class:`~lvmdo.post.solution.TrajectorySolution` in ``result.data["solution"]``;
every section is written from what is present, so a failed solve still gets a report that
says so (a **NOT CONVERGED** banner first).  It also sets ``result.data["tables"]`` for the
console summary (:func:`lvmdo.reports.console.print_summary`).  The sections of report.md and
the console tables are built in :mod:`lvmdo.reports.trajectory_sections`.
"""
from __future__ import annotations

import csv
import json
import math
import time
from pathlib import Path

import numpy as np

from lvmdo.post.derived import derive
from lvmdo.post.solution import TIMESERIES, PhaseSolution, TrajectorySolution
from lvmdo.reports import render
from lvmdo.reports.html import write_html_report
from lvmdo.reports.tables import COLUMNS, write_trajectory_csv, write_trajectory_xlsx
from lvmdo.reports.trajectory_figures import PLOT_NAMES, plot_groups
from lvmdo.reports.trajectory_sections import ORBIT_ELEMENTS, orbit_rows, summary_tables, target_orbit, write_markdown
from lvmdo.result import Result
from lvmdo.writers import finite_number, write_json

__all__ = ["write_report", "start_report", "PendingReport", "EarlyPlots", "summary_tables", "orbit_rows", "ORBIT_ELEMENTS", "PLOT_MODULES", "RESIMULATION_FILE"]

_num = finite_number  # float(x) if x is a finite real number, else None

#: the re-simulation's result (without its histories), for ``lvmdo report``
RESIMULATION_FILE = "resimulation.json"

#: modules the plot workers import before the solve ends (lvmdo.reports.render.plot_pool)
PLOT_MODULES = ("lvmdo.reports.trajectory_plots",)


def submit_plots(derived, run_dir: Path, target=None, impact_points=None) -> list:
    """Submit the trajectory figure set to the plot workers, one job per worker's share."""
    return [render.submit("lvmdo.reports.trajectory_plots:write_plots", None, derived, run_dir / "plots", target=target,
                          impact_points=impact_points, only=group, label=f"trajectory plots ({', '.join(group)})")
            for group in plot_groups(render.active_workers() or 1)]


def _launch_longitude(study, solution) -> float:
    launch = getattr(study, "launch", None) if study is not None else None
    return launch.longitude if launch is not None else solution.meta.get("launch_longitude", 0.0)


class EarlyPlots:
    """The plots of a run submitted as soon as its solution exists, before the re-simulation:
    the ``on_solution`` hook of :func:`lvmdo.approaches.trajectory_study.summarize`, given by the
    pipeline, then handed to :func:`write_report` (``early``), which collects the jobs instead of
    submitting them again.  With plot workers the figures are drawn while the main process
    re-simulates and writes the tables; without, they are drawn here, in the same order."""

    def __init__(self, study, run_dir):
        self.study, self.run_dir = study, Path(run_dir)
        self.solution = self.derived = None
        self.jobs: list = []
        #: time this process spent here (all of the drawing when there are no plot workers)
        self.seconds = 0.0

    def __call__(self, solution, summary: dict) -> None:
        if solution is None or not solution.phases:
            return

        t0 = time.perf_counter()
        derived = derive(solution, _launch_longitude(self.study, solution))
        self.jobs = submit_plots(derived, self.run_dir, target=target_orbit(summary, self.study),
                                 impact_points=summary.get("impact_points"))
        self.solution, self.derived = solution, derived
        self.seconds = time.perf_counter() - t0


def write_report(result, study, run_dir, extra=None, early: EarlyPlots | None = None) -> list[Path]:
    """Write the trajectory report into ``run_dir``; returns the files written.

    ``extra(run_dir) -> (markdown lines, files)``, if given, adds a kind's own section (a design's
    vehicle tables and thrust plots) before the results of ``report.md`` and so of ``report.html``.

    ``summary.json`` first (so it survives anything that fails later); the plots are submitted
    to the plot workers (:mod:`lvmdo.reports.render`) as soon as the derived histories exist,
    and drawn while ``trajectory.csv``, ``trajectory.xlsx`` and
    ``resimulation.json`` are written; then ``report.md`` and ``report.html``, which embed them.
    A failed plot job is shown in both reports and then raised as
    :class:`lvmdo.reports.render.PlotError` (every other file is written by then).
    ``early``: the plots already submitted for this result's solution (:class:`EarlyPlots`).
    This is :func:`start_report` followed at once by :meth:`PendingReport.finish`.
    """
    return start_report(result, study, run_dir, extra, early).finish()


class PendingReport:
    """A trajectory report whose plots may still be drawing: every file but the plots,
    ``report.md`` and ``report.html`` is written; :meth:`finish` waits for the plots and writes
    those two (a DOE finishes case k's report after case k+1's solve, so that its plots are
    drawn on the core the solve leaves idle).  It keeps what the two reports need (the
    summary, the solution, the derived histories, the re-simulation), not the solved problem."""

    def __init__(self, result, study, run_dir: Path, derived, jobs: list, files: list[Path], extra=None):
        keep = {k: v for k, v in result.data.items() if k in ("solution", "resimulation", "tables")}
        self.result = Result(result.kind, result.status, result.summary, keep)
        self.study, self.run_dir, self.derived, self.jobs, self.files = study, Path(run_dir), derived, jobs, files
        self.extra = extra

    def finish(self) -> list[Path]:
        """Wait for the plots, write ``report.md`` and ``report.html``; the files written.  A
        failed plot is shown in both, recorded in ``summary.json`` and then raised
        (:class:`lvmdo.reports.render.PlotError`)."""
        result, run_dir, files = self.result, self.run_dir, list(self.files)
        plot_error = None
        try:
            plot_paths = render.gather(self.jobs)
        except render.PlotError as exc:
            plot_paths, plot_error = exc.paths, exc
        order = list(PLOT_NAMES)
        plot_paths = sorted(plot_paths, key=lambda p: order.index(p.stem) if p.stem in order else len(order))
        files += plot_paths
        if plot_error is not None:
            result.summary["report_errors"] = [f"plots failed: {plot_error}"]
            write_json(run_dir / "summary.json", result.summary)

        extra_lines, extra_files = self.extra(run_dir) if self.extra is not None else ([], [])
        files += extra_files
        files.append(write_markdown(result, self.study, run_dir, self.derived, plot_paths, plot_error, extra_lines))
        files.append(write_html_report(run_dir, result.summary))
        if plot_error is not None:
            raise plot_error
        return files


def start_report(result, study, run_dir, extra=None, early: EarlyPlots | None = None) -> PendingReport:
    """The first part of :func:`write_report`: ``summary.json``, the plots submitted (or taken
    from ``early``), ``trajectory.csv``/``.xlsx`` and ``resimulation.json`` written; the rest is
    :meth:`PendingReport.finish`.  Sets ``result.data["tables"]`` (the console summary)."""
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    files = [write_json(run_dir / "summary.json", result.summary)]
    result.data["tables"] = summary_tables(result, study)

    solution = result.data.get("solution")
    derived, jobs = None, []
    if solution is not None and solution.phases:
        if early is not None and early.solution is solution and Path(early.run_dir) == run_dir:
            derived, jobs = early.derived, early.jobs
        else:
            derived = derive(solution, _launch_longitude(study, solution))
            jobs = submit_plots(derived, run_dir, target=target_orbit(result.summary, study),
                                impact_points=result.summary.get("impact_points"))
        files.append(write_trajectory_csv(derived, run_dir / "trajectory.csv"))
        files.append(write_trajectory_xlsx(derived, run_dir / "trajectory.xlsx", result.summary))
    resim = result.data.get("resimulation")
    if isinstance(resim, dict) and resim:  # what lvmdo report needs to rebuild this report
        files.append(write_json(run_dir / RESIMULATION_FILE, {k: v for k, v in resim.items() if k != "histories"}))
    return PendingReport(result, study, run_dir, derived, jobs, files, extra)


# ------------------------------------------------------------------ lvmdo report RUN_DIR
def load_result(run_dir, summary: dict, study=None):
    """The :class:`~lvmdo.result.Result` of a finished run, rebuilt from its run directory:
    ``summary.json`` (given), the solution from ``trajectory.csv`` (every timeseries of
    :data:`lvmdo.post.solution.TIMESERIES` is a column of it, written with ``repr`` precision)
    and ``resimulation.json``.  Without ``trajectory.csv`` the result has no solution, as a
    failed run's."""
    run_dir = Path(run_dir)
    data = {}
    path = run_dir / "trajectory.csv"
    if path.is_file():
        with path.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
        header, body = rows[0], rows[1:]
        col = {h: i for i, h in enumerate(header)}
        names = []
        for r in body:
            if not names or names[-1] != r[0]:
                names.append(r[0])
        phases = []
        for name in names:
            block = np.array([[float(x) for x in r[1:]] for r in body if r[0] == name]).reshape(-1, len(header) - 1)
            pdata = {}
            for key, comp, head, scale in COLUMNS:
                if key in TIMESERIES and head in col:
                    arr = block[:, col[head] - 1] / scale
                    if comp is None:
                        pdata[key] = arr
                    else:
                        pdata.setdefault(key, np.full((len(block), 3), np.nan))[:, comp] = arr
            if "relative speed [m/s]" in col:  # the ODE's |v_rel|; the table has the derived one
                pdata["v_rel_mag"] = block[:, col["relative speed [m/s]"] - 1]
            phases.append(PhaseSolution(name, pdata))
        mf, mpl, rem = (_num(summary.get(k)) for k in ("final_mass", "payload_mass", "remaining_propellant"))
        dry = mf - mpl - rem if None not in (mf, mpl, rem) else float("nan")
        sol = TrajectorySolution(phases, mpl if mpl is not None else float("nan"), dry)
        if "longitude [deg]" in col and "longitude from launch meridian [deg]" in col and body:
            lon = float(body[0][col["longitude [deg]"]]) - float(body[0][col["longitude from launch meridian [deg]"]])
            sol.meta["launch_longitude"] = math.radians((lon + 180.0) % 360.0 - 180.0)
        data["solution"] = sol
    resim = run_dir / RESIMULATION_FILE
    if resim.is_file():
        data["resimulation"] = json.loads(resim.read_text(encoding="utf-8"))
    return Result("trajectory", summary.get("status", "failed"), summary, data)
