"""Plots off the critical path: figures are drawn in worker processes while the main process
solves and writes its tables.

Interface (used by the pipeline, ``lvmdo report`` and every ``*_report`` module):

* :func:`plot_pool` ``(modules)`` — context manager around a whole run.  On entry it starts a
  ``forkserver`` whose server process imports ``modules`` (matplotlib and the plot modules of
  the study kind, about 0.5 s) *while the solve runs*; workers are forked from it, already warm,
  by a starter thread, so that the caller does not wait for those imports (a worker's start
  returns only once the server has forked it, i.e. after its imports: 0.6-0.8 s of Delta III's
  critical path before).  On exit the pool is shut down (jobs still running are waited for)
  and the forkserver and multiprocessing's resource tracker, when this pool started them, are
  stopped and reaped: nothing of the pool outlives the block (nor the command).
* :func:`submit` ``(fn, *args, **kwargs) -> Job`` — run ``fn`` (a module-level function, so that
  it pickles by name, or ``"module:function"`` so that the module is imported only where the
  job runs) in the active pool; with no active pool (library use, tests) or with
  ``LVMDO_PLOT_WORKERS=0`` it runs in this process, at once.
* :func:`gather` ``(jobs) -> list[Path]`` — wait for every job and return the paths they wrote,
  in submission order; if any job failed (an exception in ``fn``, or a worker that died) it
  raises :class:`PlotError` naming every failure, after all jobs have finished, so nothing is
  lost and nothing is left running.
* :func:`workers` — the number of worker processes (``LVMDO_PLOT_WORKERS``; default 2 = the
  cores this tool is sized for, or 0 when no core is idle), which report modules use to split their figure set, and
  :func:`active` — whether a pool is running (without one, one job per figure set is enough).

Nothing here imports matplotlib: the main process of a run never does.
"""
from __future__ import annotations

import importlib
import io
import multiprocessing
import os
import signal
import threading
from concurrent.futures import Future, ProcessPoolExecutor
from contextlib import contextmanager
from pathlib import Path

from lvmdo.writers import write_json

__all__ = ["PlotError", "plot_pool", "submit", "gather", "gather_recorded", "plots_markdown", "workers", "active",
           "Job"]

_active: ProcessPoolExecutor | None = None
_active_n = 0
#: the thread starting the active pool's workers (joined before the first job is submitted)
_starting: threading.Thread | None = None


class PlotError(RuntimeError):
    """One or more plot jobs failed; ``failures`` lists ``(job label, exception)``, ``paths``
    the files the other jobs wrote."""

    def __init__(self, failures, paths=()):
        self.failures = list(failures)
        self.paths = list(paths)
        super().__init__("; ".join(f"{label}: {type(exc).__name__}: {exc}" for label, exc in self.failures))


def workers() -> int:
    """Worker processes for plots: ``$LVMDO_PLOT_WORKERS`` (0 = draw in this process); by
    default ``min(2, cpu count)`` when at least one core is idle (:func:`busy_elsewhere`), else 0.

    Workers only pay with an idle core: on a saturated machine (and with Linux's autogroup
    scheduling, which gives a session one share however many processes it runs) they add
    their start-up and IPC to the same CPU share.  Measured, Delta III on the 2 shared cores
    at load 10-13: ``write_report`` 6.0-6.9 s in process vs 8.2-10.3 s with two workers.
    """
    raw = os.environ.get("LVMDO_PLOT_WORKERS")
    if raw is not None and raw.strip():
        try:
            return max(0, int(raw))
        except ValueError:
            raise ValueError(f"LVMDO_PLOT_WORKERS={raw!r} is not an integer (allowed: 0, 1, 2, ...)") from None
    cores = os.cpu_count() or 1
    return min(2, cores) if cores - busy_elsewhere() >= 1.0 else 0


def busy_elsewhere() -> float:
    """How many cores other processes keep busy: the 1-minute load average, or fewer if fewer
    tasks are runnable now (Linux ``/proc/loadavg``: runnable tasks, this one included).

    The average alone lags by a minute: a run started right after another (a script of runs,
    a DOE after its warm-up) saw a load of ~1 from the run that had just ended and drew its
    plots in process with a core idle (measured: an 8-case Delta III DOE with reports, 0.77x of
    8 single runs, its CPU equal to its wall)."""
    try:
        load = os.getloadavg()[0]
    except (OSError, AttributeError):  # no load average on this platform: assume idle cores
        return 0.0
    runnable = _runnable_now()
    return load if runnable is None else min(load, max(runnable - 1, 0))


def _runnable_now() -> int | None:
    """Runnable tasks now (the 4th field of Linux's ``/proc/loadavg``), or None elsewhere."""
    try:
        with open("/proc/loadavg", encoding="ascii") as fh:
            return int(fh.read().split()[3].split("/")[0])
    except (OSError, ValueError, IndexError):
        return None


def active_workers() -> int:
    """Worker processes of the active pool (0: plots are drawn in this process)."""
    return _active_n if _active is not None else 0


def active() -> bool:
    """True inside :func:`plot_pool` with workers (jobs then run in other processes)."""
    return _active is not None


def _context():
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")


@contextmanager
def plot_pool(modules=(), max_workers: int | None = None):
    """Make a warm process pool the target of :func:`submit` for the duration of the block.

    ``modules`` are imported by the forkserver before it forks the workers.  Nested use keeps
    the outer pool.  With no ``modules`` (a kind that draws in process, see
    ``staging_report.PLOT_MODULES``) or :func:`workers` ``== 0`` no process is started.
    ``max_workers`` caps :func:`workers` (a DOE: the main process keeps a core busy solving
    the next case while the workers draw).
    """
    global _active, _active_n, _starting
    n = workers() if max_workers is None else min(workers(), max(0, max_workers))
    if _active is not None or n == 0 or not modules:
        yield _active
        return
    ctx = _context()
    helpers = _helpers_running()
    pool = ProcessPoolExecutor(max_workers=n, mp_context=ctx)
    warm: list[Future] = []
    failed: list[BaseException] = []

    def start():
        # fork every worker now (not at the first real job) and let each draw one tiny figure,
        # so that process start-up, font loading and the first-figure set-up all overlap the
        # solve; in this thread, because each worker's start waits for the server's imports
        try:
            if ctx.get_start_method() == "forkserver":
                ctx.set_forkserver_preload(list(modules))
                from multiprocessing import forkserver  # deferred: only when plot workers start (0 when busy)

                forkserver.ensure_running()
            warm.extend(pool.submit(_warm_up, modules) for _ in range(n))
        except BaseException as exc:  # noqa: BLE001 - re-raised where the pool is used
            failed.append(exc)

    starter = threading.Thread(target=start, name="lvmdo-plot-pool-start", daemon=True)
    starter.start()
    _active, _active_n, _starting = pool, n, starter
    try:
        yield pool
    finally:
        _active, _starting = None, None
        starter.join()
        pool.shutdown(wait=True, cancel_futures=True)
        _stop_helpers(helpers)
        if failed:
            raise PlotError([("plot worker start-up", failed[0])])
        for f in warm:  # a worker that could not even start: say so (the jobs failed already)
            if not f.cancelled() and f.exception() is not None:
                raise PlotError([("plot worker start-up", f.exception())])


def _helpers_running() -> tuple[bool, bool]:
    """Whether multiprocessing's forkserver and resource tracker already run (then another
    user of multiprocessing in this process owns them and :func:`_stop_helpers` leaves them)."""
    from multiprocessing import forkserver, resource_tracker  # deferred: with the pool only

    return (getattr(forkserver._forkserver, "_forkserver_pid", None) is not None,
            getattr(resource_tracker._resource_tracker, "_pid", None) is not None)


def _stop_helpers(before: tuple[bool, bool]) -> None:
    """Stop and reap the forkserver and the resource tracker that the pool started: both
    otherwise outlive the command (they exit only on the end of file of their pipe, after the
    main process is gone).  ``_stop`` is the standard library's own way (3.8-3.13; without it
    they exit with the process, as before).  The forkserver, whose workers have all been
    joined, is sent SIGTERM first: it holds nothing to clean up, and the interpreter shutdown
    of a process with matplotlib imported would otherwise cost the command about 0.1 s."""
    from multiprocessing import forkserver, resource_tracker  # deferred: with the pool only

    for was_running, server in zip(before, (forkserver._forkserver, resource_tracker._resource_tracker)):
        stop = getattr(server, "_stop", None)
        if was_running or stop is None:
            continue
        pid = getattr(server, "_forkserver_pid", None)
        try:
            if pid is not None:
                os.kill(pid, signal.SIGTERM)
            stop()
        except (OSError, ChildProcessError):  # already gone
            pass


def _warm_up(modules) -> None:
    """Runs in each new worker: import ``modules`` (already imported when the forkserver
    preloaded them) and render one small figure (fonts, Agg canvas)."""
    for name in modules:
        importlib.import_module(name)
    # deferred: matplotlib.pyplot only in the process that draws (a plot worker)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(2, 1), dpi=50)
    ax = fig.add_subplot(111)
    ax.plot([0, 1], [0, 1], label="x")
    ax.set_xlabel("t")
    ax.legend()
    fig.savefig(io.BytesIO(), format="png")
    plt.close(fig)


class Job:
    """A submitted plot job: a future (pool) or an already computed outcome (in process)."""

    def __init__(self, label: str, future: Future | None = None, value=None, error: BaseException | None = None):
        self.label, self.future, self.value, self.error = label, future, value, error

    def outcome(self):
        """``(value, error)`` after waiting for the job."""
        if self.future is None:
            return self.value, self.error
        try:
            return self.future.result(), None
        except Exception as exc:  # the worker's exception, or BrokenProcessPool if it died
            return None, exc


def _call(target: str, /, *args, **kwargs):
    """Import ``"module:function"`` and call it (in the worker: the main process never imports
    the plot module, and with it matplotlib.pyplot)."""
    module, _, name = target.partition(":")
    return getattr(importlib.import_module(module), name)(*args, **kwargs)


def submit(fn, *args, label: str | None = None, **kwargs) -> Job:
    """Run ``fn(*args, **kwargs)`` in the active pool (or here); see the module docstring.

    ``fn`` is a module-level function or its name ``"package.module:function"``; the name form
    imports the module only where the job runs."""
    if isinstance(fn, str):
        label = label or fn
        fn, args = _call, (fn, *args)
    label = label or getattr(fn, "__name__", "plot")
    if _active is not None:
        if _starting is not None:  # the workers are up (or failed) before a job is queued
            _starting.join()
        try:
            return Job(label, future=_active.submit(fn, *args, **kwargs))
        except Exception as exc:  # pool already broken: report it like a failed job
            return Job(label, error=exc)
    try:
        return Job(label, value=fn(*args, **kwargs))
    except Exception as exc:
        return Job(label, error=exc)


def gather(jobs) -> list[Path]:
    """Wait for all ``jobs``; their paths (flattened, in order), or :class:`PlotError`."""
    paths, failures = [], []
    for job in jobs:
        value, error = job.outcome()
        if error is not None:
            failures.append((job.label, error))
        elif value:
            paths += [Path(p) for p in value]
    if failures:
        raise PlotError(failures, paths)
    return paths


def plots_markdown(run_dir: Path, captions: dict, plot_error=None) -> list[str]:
    """The report.md lines of a "Plots" section: the failure, if any, then every drawn plot of
    ``captions`` (file stem -> caption) under ``run_dir/plots``, in that order."""
    lines = ["## Plots", ""]
    if plot_error:
        lines += [f"**Plots failed**: `{plot_error}`", ""]
    for stem, caption in captions.items():
        if (Path(run_dir) / "plots" / f"{stem}.png").is_file():
            lines += [f"![{caption}](plots/{stem}.png)", ""]
    return lines


def gather_recorded(jobs, summary: dict, summary_path: Path) -> tuple[list[Path], PlotError | None]:
    """:func:`gather`, a failure recorded instead of raised: ``(paths, None)``, or the paths that
    were drawn and the :class:`PlotError`, with ``summary["report_errors"]`` set and the summary
    rewritten to ``summary_path`` (the caller writes the rest of its report, then raises it)."""
    try:
        return gather(jobs), None
    except PlotError as exc:
        summary["report_errors"] = [f"plots failed: {exc}"]
        write_json(summary_path, summary)
        return list(exc.paths), exc
