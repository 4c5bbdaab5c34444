"""``lvmdo`` command line: a thin command map over load → solve → report.

A study argument is a file or the name of a shipped example (``lvmdo list``).
Exit codes: 0 success, 1 optimizer did not converge or the report is incomplete (a plot
failed; the error is printed and shown in the report), 2 bad input.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import sys
import warnings

# OpenMDAO loads MPI on import unless told not to (about 1 s); lvmdo runs serial by default.
os.environ.setdefault("OPENMDAO_USE_MPI", "0")
# Dymos reads OpenMDAO's deprecated INF_BOUND at import, which warns; not actionable for users.
# OpenMDAO installs its own warning filters (in front) when om_warnings is imported, so ours
# must come after that import to take precedence.
import openmdao.utils.om_warnings  # noqa: E402,F401  (light: no numpy / model code)

# lvmdo only writes image files. With the backend named, openmdao.api's probe for modopt
# (matplotlib.get_backend()) no longer imports matplotlib.pyplot: 0.2 s CPU of every run.
os.environ.setdefault("MPLBACKEND", "Agg")
warnings.filterwarnings("ignore", message="The INF_BOUND sentinel")

from lvmdo import __version__, catalog  # noqa: E402
from lvmdo.errors import LvmdoError, StudyError  # noqa: E402
from lvmdo.reports.rundir import default_reports_root, run_directory  # noqa: E402

EXIT_OK, EXIT_NOT_CONVERGED, EXIT_BAD_INPUT = 0, 1, 2


def _add_common(p: argparse.ArgumentParser, study_optional: bool = False) -> None:
    if study_optional:
        p.add_argument("study", nargs="?", default=None,
                       help="study TOML file or example name (default: the example delta3_gto)")
    else:
        p.add_argument("study", help="study TOML file or example name (lvmdo list)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a study field, e.g. --set staging.payload_mass=[2,\"t\"] (repeatable)")


def _add_run_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="also print summary.json on stdout")
    p.add_argument("--out", default=None, help="reports root (default: ./reports or $LVMDO_REPORTS)")
    p.add_argument("--quiet", action="store_true", help="print nothing unless something fails")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="lvmdo", description="Multistage launch vehicle design and optimization.")
    parser.add_argument("--version", action="version", version=f"lvmdo {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list the shipped motors, C_D tables and example studies")
    p = sub.add_parser("check", help="validate a study file without running it")
    _add_common(p)
    p = sub.add_parser("run", help="run a study (dispatch on [study].kind)")
    _add_common(p, study_optional=True)
    _add_run_options(p)
    p = sub.add_parser("staging", help="run a staging study (thesis Ch. 3)")
    _add_common(p)
    _add_run_options(p)
    p = sub.add_parser("compare", help="design runs (or study files, run first) side by side: thesis Table 5.12")
    p.add_argument("runs", nargs="+", help="run directories (reports/<study>/<timestamp>) or study TOML files")
    p.add_argument("--out", default=None, help="reports root (default: ./reports or $LVMDO_REPORTS)")
    p.add_argument("--json", action="store_true", help="print the comparison (compare.json) on stdout")
    p = sub.add_parser("sens", help="sensitivities dJ*/dp of a study's optimum ([sensitivity] table)")
    _add_common(p)
    _add_run_options(p)
    p.add_argument("--check", action="store_true", help="also re-optimize at p +- h: central finite differences")
    p = sub.add_parser("report", help="rebuild report.md / report.html and the plots of a run directory "
                                      "from its recorded data (no solve)")
    p.add_argument("run_dir", help="a run directory, e.g. reports/delta3_gto/20260101T000000Z")
    p = sub.add_parser("doe", help="run a DOE / trade study ([study] kind = doe) or an architecture study (kind = "
                                   "architecture); under mpirun the ranks share the cases")
    _add_common(p)
    _add_run_options(p)
    p.add_argument("--resume", nargs="?", const=True, default=False, metavar="RUN_DIR",
                   help="skip the cases already recorded in RUN_DIR (default: the newest run of this study)")
    p = sub.add_parser("n2", help="write the N2 diagram of a study's OpenMDAO model")
    _add_common(p)
    p.add_argument("--out", default=None, help="reports root")
    return parser


def _load(args):
    from lvmdo.study.load import (
        load_study,  # deferred: pydantic + scipy (0.3 s); `lvmdo --version` / `list` do not need it
    )

    return load_study(args.study, args.overrides)


def cmd_check(args) -> int:
    study = _load(args)
    print(f"{args.study}: ok ({study.study.kind} study '{study.study.name}')")
    return EXIT_OK


def cmd_run(args, required_kind: str | tuple[str, ...] | None = None, sens: bool = False) -> int:
    study = _load(args)
    if sens and study.sensitivity is None:
        raise StudyError("sensitivity", "missing section for lvmdo sens", "[sensitivity] table").with_file(args.study)
    kinds = (required_kind,) if isinstance(required_kind, str) else required_kind
    if kinds and study.study.kind not in kinds:
        raise StudyError("study.kind", f"is '{study.study.kind}', this command runs "
                         f"{' / '.join(repr(k) for k in kinds)} studies", ", ".join(kinds)).with_file(args.study or "default study")
    from lvmdo.pipeline import run_study  # deferred: per-command module (the report modules it loads)
    from lvmdo.reports import console  # deferred: rich, only for commands that print tables
    from lvmdo.writers import to_json  # deferred: numpy, only for commands that write JSON

    progress = None if args.quiet else console.progress_printer()
    # stdout carries only --json; what OpenMDAO/Dymos print goes to run.log (lvmdo.pipeline)
    extra = dict(modules=("lvmdo.approaches.sensitivity_study", "lvmdo.reports.sensitivity_report"),
                 check=args.check) if sens else {}
    try:
        outcome = run_study(study, args.out or default_reports_root(), progress=progress, **extra)
    except StudyError as exc:  # bad input found while solving (e.g. a design's unreachable payload)
        raise (exc if exc.file else exc.with_file(args.study or "default study")) from None
    if not args.quiet:
        console.print_summary(outcome.result)
    if args.json:
        print(to_json(outcome.result.summary))
    for err in outcome.report_errors:  # even with --quiet: the report is not what was asked
        print(f"error: report incomplete: {err}", file=sys.stderr)
    if not args.quiet:
        print(f"report: {outcome.run_dir}", file=sys.stderr)
    elif not outcome.result.converged:  # quiet: one line when not converged (a report error: its line)
        label = outcome.result.status.upper().replace("_", " ")
        print(f"{study.study.name}: {label}, report: {outcome.run_dir}", file=sys.stderr)
    return outcome.exit_code


def cmd_compare(args) -> int:
    from lvmdo.pipeline.compare import load_run  # deferred: per-command module (runs studies: OpenMDAO)
    from lvmdo.reports.compare_report import write_compare_report  # deferred: per-command module (matplotlib)

    root = args.out or default_reports_root()
    with contextlib.redirect_stdout(sys.stderr):
        records = [load_run(p, reports_root=root) for p in args.runs]
    with run_directory(root, "compare") as rd:
        write_compare_report(records, rd.path)
    if args.json:
        print((rd.final / "compare.json").read_text())
    print(f"compare: {rd.final / 'compare.md'}", file=sys.stderr)
    return EXIT_OK if all(r.summary.get("status") in ("optimal", "acceptable") for r in records) else EXIT_NOT_CONVERGED


def cmd_list(args) -> int:
    from lvmdo.reports.console import format_catalog  # deferred: rich, only for commands that print tables

    print(format_catalog([
        ("motors", 'motor = "NAME"', catalog.motors()),
        ("C_D(Mach) tables", 'cd_table = "NAME"', catalog.aero_tables()),
        ("example studies", "lvmdo run NAME", catalog.studies()),
    ]))
    return EXIT_OK


def cmd_report(args) -> int:
    from lvmdo.reports.rebuild import rebuild_report  # deferred: per-command module (the report modules)
    from lvmdo.reports.render import PlotError  # deferred: per-command module (plot workers)

    try:
        files = rebuild_report(args.run_dir)
    except PlotError as exc:
        print(f"error: report incomplete: plots failed: {exc}", file=sys.stderr)
        return EXIT_NOT_CONVERGED
    html = next((p for p in files if p.name == "report.html"), None)
    print(f"report: {html or args.run_dir}")
    return EXIT_OK


def cmd_doe(args) -> int:
    study = _load(args)
    if study.study.kind not in ("doe", "architecture", "dispersion"):
        raise StudyError("study.kind", f"is '{study.study.kind}', this command runs 'doe', 'architecture' and "
                         "'dispersion' studies", "doe, architecture, dispersion").with_file(args.study)
    # deferred: per-command module (OpenMDAO's DOEDriver; the architecture and dispersion runners over it)
    from lvmdo.pipeline.sweeps import run_sweep
    from lvmdo.writers import to_json  # deferred: numpy, only for commands that write JSON

    with contextlib.redirect_stdout(sys.stderr):
        outcome = run_sweep(study, args.out or default_reports_root(), resume=args.resume, progress=not args.quiet)
    if _mpi_rank() == 0:
        s = outcome.result.summary
        if args.json:
            print(to_json(s))
        if not args.quiet:
            print(f"doe: {s['n_recorded']}/{s['n_cases']} cases recorded, {s['n_failed']} failed, "
                  f"{s['wall_time']:.3g} s; table: {s['case_table']}", file=sys.stderr)
        for err in outcome.report_errors:  # even with --quiet, as lvmdo run
            print(f"error: report incomplete: {err}", file=sys.stderr)
    return outcome.exit_code


def _mpi_rank() -> int:
    from lvmdo.doe.runner import mpi_comm  # deferred: per-command module (OpenMDAO, mpi4py if present)

    comm = mpi_comm()
    return comm.rank if comm is not None else 0


def cmd_n2(args) -> int:
    study = _load(args)
    from lvmdo.reports.n2 import write_n2  # deferred: per-command module (builds the OpenMDAO model)

    path = write_n2(study, args.out or default_reports_root())
    print(f"n2: {path}")
    return EXIT_OK


COMMANDS = {
    "check": cmd_check,
    "list": cmd_list,
    "run": cmd_run,
    "staging": lambda a: cmd_run(a, "staging"),
    "compare": cmd_compare,
    "sens": lambda a: cmd_run(a, ("trajectory", "design"), sens=True),
    "report": cmd_report,


    "doe": cmd_doe,
    "n2": cmd_n2,
}


def _without_openmdao_report_plugins() -> None:
    """Every lvmdo Problem is made with ``reports=None``, but OpenMDAO's ``Problem()`` first
    imports all its report plugins (the optimizer report imports matplotlib.pyplot, the N2
    viewer ...): 0.2 s CPU of every run, and matplotlib.pyplot in the main process.  Marked as
    loaded, they are not imported (``lvmdo n2`` imports the N2 viewer itself)."""
    from openmdao.utils import reports_system

    if hasattr(reports_system, "_plugins_loaded"):
        reports_system._plugins_loaded = True


def main(argv: list[str] | None = None) -> int:
    """``argv`` None: the process's own command line (``lvmdo``, ``python -m lvmdo``)."""
    try:
        return _main(argv)
    finally:
        if argv is None:
            # The process ends now: without this, the interpreter's last garbage collections
            # walk the whole heap of the run (the OpenMDAO problem, Dymos, the solution) only to
            # free memory the exit frees anyway: 0.8 of 0.9 s between the end of main and the end
            # of a Delta III process, measured at load ~7 (0.14 s with it).  Frozen objects are
            # still freed by reference counting; files are closed by then.
            import gc

            gc.freeze()


def _main(argv: list[str] | None) -> int:
    args = build_parser().parse_args(argv)
    if args.command not in ("list", "check", "staging"):  # these build no OpenMDAO Problem
        _without_openmdao_report_plugins()
    try:
        return COMMANDS[args.command](args)
    except StudyError as exc:
        print(f"error: {exc.one_line()}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except LvmdoError as exc:
        from lvmdo.drivers.names import DriverError  # deferred: numpy, only when a driver error is raised

        if not isinstance(exc, DriverError):
            raise
        # a driver that passed the checks but cannot be built here (pyOptSparse without SNOPT)
        field = StudyError("driver.name", str(exc), file=getattr(args, "study", None) or "default study")
        print(f"error: {field.one_line()}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
