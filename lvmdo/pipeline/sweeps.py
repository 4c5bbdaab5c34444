"""``lvmdo doe STUDY``: the studies that run as cases of the DOE machinery — a DOE, an
architecture study (its designs) and a dispersion study (its samples) — run or resumed, with the
report a kind writes outside the pipeline."""
from __future__ import annotations

from lvmdo.doe.runner import mpi_comm
from lvmdo.pipeline import architecture, dispersion
from lvmdo.pipeline.doe import DoeOutcome, run_doe
from lvmdo.reports import architecture_report, dispersion_report
from lvmdo.reports.study_file import write_study_file


def run_sweep(study, reports_root, resume=False, progress: bool = False) -> DoeOutcome:
    """Run (or resume) ``study`` under ``reports_root`` and write the report of an architecture or
    dispersion study (a DOE's own run writes its report)."""
    kind = study.study.kind
    if kind == "architecture":
        outcome = architecture.run_architectures(study, reports_root, resume=resume, progress=progress)
        _write_report(outcome, study, architecture_report)
    elif kind == "dispersion":
        outcome = dispersion.run_dispersion(study, reports_root, resume=resume, progress=progress)
        _write_report(outcome, study, dispersion_report)
    else:
        outcome = run_doe(study, reports_root, resume=resume, progress=progress)
    return outcome


def _write_report(outcome: DoeOutcome, study, report) -> None:
    """The report of a run made outside the pipeline (rank 0), with its study file: the pipeline
    writes both for ``lvmdo run``."""
    comm = mpi_comm()
    if comm is not None and comm.rank != 0:
        return
    write_study_file(study, outcome.run_dir)
    report.write_report(outcome.result, study, outcome.run_dir)
