"""Plots off the critical path (lvmdo.reports.render): worker pool, failures that surface,
the figure split, and commands that import only what they need."""
import os
import subprocess
import sys
from pathlib import Path

import pytest
from cli_helpers import coarse_delta3_doe

from lvmdo.reports import render
from lvmdo.reports.trajectory_figures import _COST, PLOT_NAMES, plot_groups

sys.path.insert(0, str(Path(__file__).parent))
from report_fixtures import ROOT, STUDY, synthetic_result  # noqa: E402


def _boom(x):
    raise ValueError(f"bad value {x}")


def _die():
    os._exit(3)  # a worker that dies (segfault, OOM kill) without raising


def _paths(tmp):
    p = Path(tmp) / "a.txt"
    p.write_text("x")
    return [p]


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_plot_groups_cover_every_figure_once_and_balance(n):
    groups = plot_groups(n)
    flat = [s for g in groups for s in g]
    assert sorted(flat) == sorted(PLOT_NAMES) and len(flat) == len(set(flat))
    assert len(groups) == min(n, len(PLOT_NAMES))
    loads = [sum(_COST.get(s, 1.0) for s in g) for g in groups]
    # greedy largest-first: no group exceeds the mean by more than the largest single cost
    assert max(loads) - sum(loads) / len(loads) <= max(_COST.values())
    for g in groups:  # catalogue order kept inside a group
        assert g == sorted(g, key=list(PLOT_NAMES).index)


def test_pool_jobs_run_in_other_processes_and_failures_surface(tmp_path, monkeypatch):
    monkeypatch.setenv("LVMDO_PLOT_WORKERS", "2")
    with render.plot_pool(("lvmdo.reports.render",)):
        assert render.active()
        ok = render.submit(_paths, str(tmp_path), label="ok")
        bad = render.submit(_boom, 7, label="bad job")
        with pytest.raises(render.PlotError) as info:
            render.gather([ok, bad])
    assert not render.active()
    err = info.value
    assert [label for label, _ in err.failures] == ["bad job"]
    assert "bad job: ValueError: bad value 7" in str(err)
    assert err.paths == [tmp_path / "a.txt"]  # the other job's work is not lost


def test_dead_worker_is_an_error_not_a_hang(monkeypatch):
    monkeypatch.setenv("LVMDO_PLOT_WORKERS", "1")
    with pytest.raises(render.PlotError, match="BrokenProcessPool"):
        with render.plot_pool(("lvmdo.reports.render",)):
            render.gather([render.submit(_die, label="dying worker")])


def test_without_pool_jobs_run_here_and_still_raise():
    assert not render.active()
    with pytest.raises(render.PlotError, match="ValueError: bad value 1"):
        render.gather([render.submit(_boom, 1)])


def test_bad_worker_count_is_a_clear_error(monkeypatch):
    monkeypatch.setenv("LVMDO_PLOT_WORKERS", "two")
    with pytest.raises(ValueError, match="LVMDO_PLOT_WORKERS"):
        render.workers()


def test_report_in_pool_has_every_plot_and_main_never_imports_pyplot(tmp_path):
    """The trajectory report drawn by two workers: all 17 PNGs, in catalogue order in report.md,
    and the main process never imported matplotlib.pyplot (checked in a fresh interpreter)."""
    code = f"""
import sys, pickle
sys.path.insert(0, {str(Path(__file__).parents[1])!r})
from report_fixtures import synthetic_result, STUDY
from lvmdo.reports import render, trajectory_report
from lvmdo.study import load_study
if __name__ == "__main__":
    study = load_study(STUDY)
    with render.plot_pool(trajectory_report.PLOT_MODULES):
        files = trajectory_report.write_report(synthetic_result(), study, {str(tmp_path)!r})
    print("PYPLOT", "matplotlib.pyplot" in sys.modules)
"""
    # MPLBACKEND as lvmdo.cli sets it: otherwise openmdao.api itself imports pyplot
    env = dict(os.environ, LVMDO_PLOT_WORKERS="2", OPENMDAO_USE_MPI="0", MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=ROOT, timeout=600)
    assert p.returncode == 0, p.stderr
    assert "PYPLOT False" in p.stdout
    pngs = sorted((tmp_path / "plots").glob("*.png"))
    assert {q.stem for q in pngs} == set(PLOT_NAMES)
    for q in pngs:
        assert q.stat().st_size > 1000 and q.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    md = (tmp_path / "report.md").read_text()
    shown = [line.split("](plots/")[1][:-5] for line in md.splitlines() if line.startswith("![")]
    assert shown == list(PLOT_NAMES)


def test_failed_plot_is_reported_everywhere_and_raised(tmp_path, monkeypatch):
    from lvmdo.reports import trajectory_plots, trajectory_report
    from lvmdo.study import load_study

    def broken(*args, **kwargs):
        raise RuntimeError("injected plot failure")

    monkeypatch.setattr(trajectory_plots, "write_plots", broken)
    with pytest.raises(render.PlotError, match="injected plot failure"):
        trajectory_report.write_report(synthetic_result(), load_study(STUDY), tmp_path)
    import json

    summary = json.loads((tmp_path / "summary.json").read_text())
    assert "injected plot failure" in summary["report_errors"][0]
    assert "**Plots failed**" in (tmp_path / "report.md").read_text()
    html = (tmp_path / "report.html").read_text()
    assert "report incomplete" in html and "injected plot failure" in html
    assert (tmp_path / "trajectory.csv").is_file()  # everything else was still written


def _imports(*args):
    env = dict(os.environ, OPENMDAO_USE_MPI="0")
    p = subprocess.run([sys.executable, "-X", "importtime", "-m", "lvmdo", *args], capture_output=True, text=True,
                       env=env, cwd=ROOT, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    return {line.split("|")[-1].strip() for line in p.stderr.splitlines() if line.startswith("import time:")}


def test_staging_run_without_sweeps_imports_no_dymos_openmdao_or_matplotlib(tmp_path):
    mods = _imports("staging", "studies/table3_2_3stage_150kg.toml", "--quiet", "--out", str(tmp_path))
    assert "lvmdo.staging.lagrange" in mods  # the measurement works
    assert not {"dymos", "matplotlib", "openmdao.api"} & mods


def test_cli_names_the_matplotlib_backend():
    """openmdao.api calls matplotlib.get_backend(), which imports pyplot unless a backend is set."""
    code = "import os, sys; os.environ.pop('MPLBACKEND', None); import lvmdo.cli, openmdao.api; " \
           "print(os.environ['MPLBACKEND'], 'matplotlib.pyplot' in sys.modules)"
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=ROOT, timeout=300)
    assert p.stdout.split() == ["Agg", "False"], p.stderr[-2000:]


def test_check_imports_no_dymos():
    mods = _imports("check", "studies/delta3_gto.toml")
    assert "lvmdo.study.loader" in mods
    assert "dymos" not in mods


def test_default_workers_only_with_an_idle_core(monkeypatch):
    """Workers pay only with an idle core (autogroup scheduling gives a session one share of a
    saturated machine); LVMDO_PLOT_WORKERS overrides."""
    monkeypatch.delenv("LVMDO_PLOT_WORKERS", raising=False)
    monkeypatch.setattr(os, "cpu_count", lambda: 2)
    monkeypatch.setattr(os, "getloadavg", lambda: (0.9, 0.9, 0.9))
    assert render.workers() == 2
    monkeypatch.setattr(os, "getloadavg", lambda: (1.2, 1.0, 1.0))
    monkeypatch.setattr(render, "_runnable_now", lambda: 3)  # two other tasks running now
    assert render.workers() == 0
    # the average still counts a run that has just ended; nothing else runs now: workers
    monkeypatch.setattr(render, "_runnable_now", lambda: 1)
    assert render.workers() == 2
    monkeypatch.setenv("LVMDO_PLOT_WORKERS", "2")
    assert render.workers() == 2


def test_cli_plot_failure_is_an_error_with_exit_1(tmp_path, monkeypatch, capsys):
    """A failed plot: the run finishes (its directory is not '-crashed'), the CLI prints one
    'error: report incomplete' line even with --quiet and exits 1."""
    from lvmdo import cli
    from lvmdo.staging import plots

    def broken(*args, **kwargs):
        raise OSError("disk full (injected)")

    monkeypatch.setattr(plots, "write_sweep_plots", broken)
    monkeypatch.chdir(ROOT)
    code = cli.main(["staging", "studies/table3_2_2stage_150kg.toml", "--quiet", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 1
    assert err.strip().splitlines() == ["error: report incomplete: plots failed: staging sweep plots: "
                                        "OSError: disk full (injected)"]
    run_dirs = list((tmp_path / "table3_2_2stage_150kg").iterdir())
    assert len(run_dirs) == 1 and not run_dirs[0].name.endswith("crashed")
    assert "**Plots failed**" in (run_dirs[0] / "report.md").read_text()


def _session_processes(sid: int) -> list[str]:
    """The live processes of session ``sid`` (Linux /proc): pid and command line of each."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
            cmd = (stat.parent / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:  # exited meanwhile
            continue
        if int(fields[3]) == sid and fields[0] != "Z":  # fields after the name: state, ppid, pgrp, session
            out.append(f"{stat.parent.name}: {cmd[:200]}")
    return out


def _run_leaves_nothing(args, tmp_path):
    """Run ``python -m lvmdo ARGS`` with two plot workers in a session of its own; the processes
    of that session still alive when it has exited (the plot workers, the forkserver, the
    resource tracker of multiprocessing all stay in the session)."""
    env = dict(os.environ, LVMDO_PLOT_WORKERS="2", OPENMDAO_USE_MPI="0", OMP_NUM_THREADS="1")
    log = tmp_path / "stderr.txt"
    with open(log, "w") as err:  # a file, not a pipe: reading a pipe to its end would wait for them
        p = subprocess.Popen([sys.executable, "-m", "lvmdo", *args, "--quiet", "--out", str(tmp_path / "out")],
                             cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=err, start_new_session=True)
        p.wait(timeout=900)
    left = _session_processes(p.pid)
    assert p.returncode == 0, log.read_text()[-3000:]
    return left


COARSE = [a for k in range(4) for a in ("--set", f"phases.{k}.segments=2")]


@pytest.mark.skipif(not Path("/proc/self/stat").is_file(), reason="needs Linux /proc")
def test_run_leaves_no_process_behind(tmp_path):
    """Issue 20: the plot pool's forkserver (and the resource tracker) outlived `lvmdo run`;
    nothing of the command may run once it has exited (coarse Delta III, 2 segments a phase)."""
    assert _run_leaves_nothing(["run", "delta3_gto", *COARSE], tmp_path) == []
    run = next((tmp_path / "out" / "delta3_gto").iterdir())
    assert len(list((run / "plots").glob("*.png"))) == len(PLOT_NAMES)  # the plots were drawn by the pool


@pytest.mark.skipif(not Path("/proc/self/stat").is_file(), reason="needs Linux /proc")
def test_doe_with_case_reports_leaves_no_process_behind(tmp_path):
    """The same for a DOE whose case reports are finished after the next case's solve (one plot
    pool for the sweep): every case directory complete, nothing left running."""
    text = coarse_delta3_doe("doe_no_survivors", [4100, 4200]).replace("case_reports = false", "case_reports = true")
    study = tmp_path / "doe.toml"
    study.write_text(text.replace('base = "delta3_gto.toml"', f'base = "{(ROOT / "studies" / "delta3_gto.toml").as_posix()}"'))
    assert _run_leaves_nothing(["doe", str(study)], tmp_path) == []
    run = next((tmp_path / "out" / "doe_no_survivors").iterdir())
    cases = sorted((run / "cases").iterdir())
    assert [c.name for c in cases] == ["case_0000", "case_0001"]
    for case in cases:
        assert len(list((case / "plots").glob("*.png"))) == len(PLOT_NAMES)
        assert (case / "report.md").read_text().count("](plots/") == len(PLOT_NAMES)


def test_pending_report_is_the_same_report_finished_later(tmp_path, monkeypatch):
    """start_report + finish (a DOE case's report, finished after the next case's solve) writes
    the files of write_report, with the same report.md; before finish() neither report.md nor
    report.html is there (two plot workers), and the pending report does not keep the solved problem."""
    from lvmdo.reports import trajectory_report
    from lvmdo.study import load_study

    monkeypatch.setenv("LVMDO_PLOT_WORKERS", "2")
    study = load_study(STUDY)
    whole = trajectory_report.write_report(synthetic_result(), study, tmp_path / "whole")
    with render.plot_pool(trajectory_report.PLOT_MODULES):
        result = synthetic_result()
        result.data["problem"] = object()  # stands for the solved problem a DOE case drops
        pending = trajectory_report.start_report(result, study, tmp_path / "later")
        assert not (tmp_path / "later" / "report.md").exists() and not (tmp_path / "later" / "report.html").exists()
        assert "problem" not in pending.result.data
        later = pending.finish()
    assert [p.relative_to(tmp_path / "later") for p in later] == [p.relative_to(tmp_path / "whole") for p in whole]
    assert (tmp_path / "later" / "report.md").read_text() == (tmp_path / "whole" / "report.md").read_text()
