"""DOE / trade study: every case of ``[doe]`` is a complete run of the base study.

:func:`run_doe` owns the run directory (``<root>/<study>/<timestamp>/``, written as a hidden
``.partial`` directory until the sweep ends), the manifest ``doe.json`` that ties it to its
design (``--resume`` refuses a directory of another design), the split of the cases over MPI
ranks and the progress display; the cases themselves run through OpenMDAO's DOEDriver
(:mod:`lvmdo.doe.runner`). :func:`solve` is the pipeline's entry point (``lvmdo run DOE.toml``).
"""
from __future__ import annotations

import contextlib
import importlib
import json
import os
import shutil
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from lvmdo.doe.runner import mpi_comm, run_cases
from lvmdo.doe.table import RECORDS, read_records, record_files, write_table
from lvmdo.errors import StudyError
from lvmdo.kinds import report_module
from lvmdo.pipeline import RUN_LOG, run_log
from lvmdo.reports import render
from lvmdo.reports.doe_report import write_report
from lvmdo.reports.rundir import _timestamp
from lvmdo.result import Result
from lvmdo.study.doe_design import design_of, usable
from lvmdo.trajectory.warm import WarmStarts

MANIFEST = "doe.json"
_RUNS = iter(range(1, 1 << 30))  # OpenMDAO problem names must be unique within a process


@dataclass(frozen=True)
class SweepOptions:
    """What :func:`run_doe` reads of a sweep's settings, for a sweep that is not a ``[doe]`` (an
    architecture or dispersion study): its case reports, and no warm start from a neighbour."""

    case_reports: bool
    warm_start: bool = False


@dataclass
class DoeOutcome:
    result: Result
    run_dir: Path

    @property
    def report_errors(self) -> list[str]:
        """What is missing from the case reports (a failed plot), one line a case."""
        return list(self.result.summary.get("report_errors") or [])

    @property
    def exit_code(self) -> int:
        return 0 if self.result.converged and not self.report_errors else 1


def _manifest(design) -> dict:
    return {"study": design.name, "fingerprint": design.fingerprint, "base": str(design.base_path),
            "base_kind": design.base_kind, "n_cases": len(design.cases), "factors": design.factor_keys}


def _check_manifest(run_dir: Path, design) -> None:
    path = run_dir / MANIFEST
    try:
        found = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        raise StudyError("--resume", f"{run_dir} holds no DOE table ({MANIFEST} missing or unreadable)",
                         "a DOE run directory of this study") from None
    if found.get("study") != design.name or found.get("fingerprint") != design.fingerprint:
        raise StudyError("--resume", f"{run_dir} holds the table of another study "
                         f"('{found.get('study')}', design {found.get('fingerprint')}; this one is "
                         f"'{design.name}', design {design.fingerprint})", "a DOE run directory of this study")


def find_resumable(reports_root: Path, name: str) -> Path:
    """The newest run directory of study ``name`` (finished or interrupted ``.partial``)."""
    base = Path(reports_root) / name
    found = [p for p in base.glob("*") if p.is_dir() and (p / MANIFEST).is_file()] if base.is_dir() else []
    if not found:
        raise StudyError("--resume", f"no earlier DOE run of '{name}' under {base}", "run it once without --resume")
    stamp = lambda p: p.name.lstrip(".").split(".")[0]  # noqa: E731 - .<ts>.<pid>.partial or <ts>[-k]
    return max(found, key=lambda p: (stamp(p), p.stat().st_mtime))


def open_run_dir(design, reports_root, run_dir, resume, manifest: dict | None = None) -> Path:
    """The run directory of ``design`` (rank 0): ``run_dir`` as given, the resumed one (its
    manifest checked against the design) or a fresh ``.partial`` one; with the manifest
    (``manifest`` or the design's own) written when it has none yet."""
    if run_dir is not None:
        path = Path(run_dir)
    elif resume:
        path = find_resumable(reports_root, design.name) if resume is True else Path(resume)
        _check_manifest(path, design)
    else:
        path = _fresh_dir(reports_root, design.name)
    path.mkdir(parents=True, exist_ok=True)
    if not (path / MANIFEST).is_file():
        text = json.dumps(manifest if manifest is not None else _manifest(design), indent=2)
        (path / MANIFEST).write_text(text + "\n", encoding="utf-8")
    return path


def _fresh_dir(reports_root: Path, name: str) -> Path:
    base = Path(reports_root) / name
    base.mkdir(parents=True, exist_ok=True)
    path = base / f".{_timestamp()}.{os.getpid()}.partial"
    path.mkdir()
    return path


def _finish_dir(path: Path) -> Path:
    """``.<ts>.<pid>.partial`` → ``<ts>`` (``<ts>-k`` if taken); a finished directory stays."""
    if not (path.name.startswith(".") and path.name.endswith(".partial")):
        return path
    stamp = path.name[1:].split(".")[0]
    final, k = path.parent / stamp, 1
    while final.exists():
        final, k = path.parent / f"{stamp}-{k}", k + 1
    path.rename(final)
    return final


def _warm_starts(options, design):
    if options.warm_start and design.cases and usable(design.cases[0].study):
        return WarmStarts(design)
    return None


def log_name(rank: int, size: int) -> str:
    """The file in the DOE run directory that receives what a rank's cases print (OpenMDAO's
    coloring reports, "loading total coloring from file", Dymos) and their warnings (the reused
    problem name of each case's Problem): ``run.log``, and ``run_r<k>.log`` for rank k > 0 of an
    MPI run (one file a rank: the lines of two ranks do not interleave)."""
    return RUN_LOG if rank == 0 or size <= 1 else f"{Path(RUN_LOG).stem}_r{rank}{Path(RUN_LOG).suffix}"


def _logged(path: Path, owns_dir: bool):
    """``run_log(path)``, unless the pipeline (``lvmdo run DOE.toml``) already captures this
    process into its own run.log (the directory is the pipeline's, ``owns_dir`` False)."""
    return run_log(path) if owns_dir else contextlib.nullcontext()


def _default_case_reports(design, spec) -> bool:
    return spec.case_reports if spec.case_reports is not None else design.base_kind != "staging"


def run_doe(study, reports_root=None, run_dir=None, resume: bool | str | Path = False, progress: bool = False,
            solve_hook=None, on_case=None, design=None, options=None, conclude=None) -> DoeOutcome:
    """Run (or resume) the DOE ``study``; ``run_dir`` forces the directory (the pipeline's).
    ``on_case(record)`` is called after each case of this process (benchmarks/doe_memory.py).
    ``design``, ``options`` (warm_start, case_reports) and ``conclude(study, design, records,
    complete, path, wall, n_run, ranks, report_errors) -> DoeOutcome`` replace the DOE's own (its
    [doe] table, its table and report): an architecture study runs its designs through here.

    ``resume``: False (fresh directory), True (the newest run of this study under
    ``reports_root``) or a directory. Under ``mpirun`` every rank calls this; rank 0 owns the
    directory, the table and the report."""
    design = design if design is not None else design_of(study)
    options = options if options is not None else study.doe
    comm = mpi_comm()
    rank, size = (comm.rank, comm.size) if comm is not None else (0, 1)
    t0 = time.perf_counter()
    error, path, done, attempt = None, None, set(), 0
    if rank == 0:
        try:
            path = open_run_dir(design, reports_root, run_dir, resume)
            (path / RECORDS).mkdir(exist_ok=True)
            for stale in (path / "cases").glob(".case_*.partial"):  # cases in flight when a run was killed
                shutil.rmtree(stale, ignore_errors=True)
            # a case whose report was still pending when the run was killed: its directory is
            # gone (a .partial one, removed above), so it runs again
            done = {i for i, r in read_records(path).items() if not r.get("run_dir") or (path / r["run_dir"]).is_dir()}
            attempt = max([int(p.name[7:10]) for p in record_files(path)] or [0]) + 1
        except StudyError as exc:
            error, path, done, attempt = exc, None, set(), 0
    if comm is not None:
        error, path, done, attempt = comm.bcast((error, path, done, attempt), root=0)
    if error is not None:
        raise error
    try:
        return _run_share(study, design, path, done, attempt, comm, rank, size, progress, solve_hook,
                          t0, run_dir is None, on_case, options, conclude)
    except BaseException:
        if comm is not None:  # one rank failing must not leave the others waiting at a barrier
            traceback.print_exc()
            comm.Abort(1)
        raise


def _run_share(study, design, path, done, attempt, comm, rank, size, progress, solve_hook, t0, owns_dir,
               on_case=None, options=None, conclude=None):
    todo = [c for c in design.cases if c.index not in done]
    mine = todo[rank::size]
    db = path / RECORDS / (f"attempt{attempt:03d}_r{rank}.db" if size > 1 else f"attempt{attempt:03d}.db")
    case_reports = _default_case_reports(design, options)
    bar = _progress_bar(len(mine), len(done), len(design.cases), rank, size) if progress else None
    hooks = [h for h in (bar.update if bar else None, on_case) if h is not None]

    def after_case(record):
        for h in hooks:
            h(record)

    report_errors: list[str] = []
    try:
        # closed before the barrier: rank 0 then renames the directory
        with _logged(path / log_name(rank, size), owns_dir), render.plot_pool(*_plot_pool_args(design, case_reports, size)):
            run_cases(mine, path, db, case_reports, on_case=after_case if hooks else None, solve_hook=solve_hook,
                      problem_name=f"doe_{design.name}_{attempt}_{rank}_{next(_RUNS)}",
                      warm=_warm_starts(options, design), pending=[] if render.active() else None,
                      report_errors=report_errors)
    finally:
        if bar is not None:
            bar.close()
    if comm is not None:
        report_errors = [e for errs in comm.allgather(report_errors) for e in errs]
        comm.Barrier()
    outcome = None
    if rank == 0:
        outcome = _conclude(study, design, path, time.perf_counter() - t0, len(todo), size, owns_dir, report_errors,
                            conclude)
    if comm is not None:
        outcome = comm.bcast(outcome, root=0)
    return outcome


def _plot_pool_args(design, case_reports: bool, ranks: int) -> tuple[tuple[str, ...], int]:
    """``(modules, max_workers)`` of a DOE-wide plot pool (:func:`lvmdo.reports.render.plot_pool`):
    the base kind's plot modules when the cases write reports that can be left pending (the
    plots of one case then draw during the next case's solve), on the cores the solve leaves
    (one fewer than the machine's, at least one); no pool under MPI, where every rank keeps its
    core busy with its own cases."""
    max_workers = max(1, (os.cpu_count() or 1) - 1)
    if not case_reports or ranks > 1:
        return (), max_workers
    report = importlib.import_module(report_module(design.base_kind))
    return (tuple(getattr(report, "PLOT_MODULES", ())) if hasattr(report, "start_report") else ()), max_workers


def _conclude(study, design, path: Path, wall: float, n_run: int, ranks: int, owns_dir: bool,
              report_errors=(), conclude=None) -> DoeOutcome:
    records = read_records(path)
    complete = len(records) == len(design.cases)
    if complete and owns_dir:  # every case recorded: the directory gets its final name
        path = _finish_dir(path)
    with _logged(path / RUN_LOG, owns_dir):  # what the table and the report print, too
        return (conclude or _write_outcome)(study, design, records, complete, path, wall, n_run, ranks, report_errors)


def _write_outcome(study, design, records: dict, complete: bool, path: Path, wall: float, n_run: int,
                   ranks: int, report_errors=()) -> DoeOutcome:
    files = write_table(design, records, path)
    n_failed = sum(1 for r in records.values() if r["status"] not in ("optimal", "acceptable"))
    status = "optimal" if complete and n_failed == 0 else "not_converged"
    summary = {"status": status, "study": design.name, "kind": "doe", "base": str(design.base_path),
               "base_kind": design.base_kind, "method": study.doe.method, "n_cases": len(design.cases),
               "n_recorded": len(records), "n_failed": n_failed, "n_run_now": n_run, "ranks": ranks,
               "wall_time": wall, "case_table": str(files[0]),
               "case_table_xlsx": str(files[1]) if len(files) > 1 else None,
               "fingerprint": design.fingerprint, "run_dir": str(path),
               "statuses": {s: sum(1 for r in records.values() if r["status"] == s)
                            for s in sorted({r["status"] for r in records.values()})}}
    if report_errors:  # the cases' numbers are complete, some of their reports are not
        summary["report_errors"] = list(report_errors)
    result = Result("doe", status, summary, {"design": design, "records": records})

    write_report(result, study, path)
    return DoeOutcome(result, path)


def tables_relative(result: Result) -> Result:
    """``result`` with its case tables named relative to the run directory: the pipeline
    (``lvmdo run`` of a sweep) renames the directory afterwards."""
    for key in ("case_table", "case_table_xlsx"):
        if result.summary.get(key):
            result.summary[key] = Path(result.summary[key]).name
    return result


def solve(study, run_dir, progress=None) -> Result:
    """Pipeline entry (``lvmdo run DOE.toml``): the whole sweep inside the pipeline's directory."""
    return tables_relative(run_doe(study, run_dir=run_dir, progress=False).result)


class _progress_bar:
    """cases done / failed / ETA on stderr (rich); under MPI each rank shows its own share."""

    def __init__(self, total: int, already: int, n_cases: int, rank: int, size: int):
        self.failed = 0
        label = f"rank {rank}/{size}" if size > 1 else "cases"
        self.progress = Progress(TextColumn(f"[bold]{label}[/bold]"), BarColumn(), MofNCompleteColumn(),
                                 TextColumn("failed {task.fields[failed]}"), TextColumn("ETA"),
                                 TimeRemainingColumn(), console=Console(stderr=True), transient=False)
        self.progress.start()
        self.task = self.progress.add_task("doe", total=total, failed=0)
        if already:
            self.progress.console.print(f"resuming: {already} of {n_cases} cases already recorded")

    def update(self, record: dict) -> None:
        if record["status"] not in ("optimal", "acceptable"):
            self.failed += 1
        self.progress.update(self.task, advance=1, failed=self.failed)

    def close(self) -> None:
        self.progress.stop()
