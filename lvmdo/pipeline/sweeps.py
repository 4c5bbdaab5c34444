"""``lvmdo doe STUDY``: the studies that run as cases of the DOE machinery — a DOE, an
architecture study (its designs) and a dispersion study (its samples) — run or resumed, with the
report a kind writes outside the pipeline."""
from __future__ import annotations

from lvmdo.pipeline import architecture, dispersion
from lvmdo.pipeline.doe import DoeOutcome, run_doe


def run_sweep(study, reports_root, resume=False, progress: bool = False) -> DoeOutcome:
    """Run (or resume) ``study`` under ``reports_root`` and write the report of an architecture or
    dispersion study (a DOE's own run writes its report)."""
    kind = study.study.kind
    if kind == "architecture":
        outcome = architecture.run_architectures(study, reports_root, resume=resume, progress=progress)
        architecture.write_outcome_report(outcome, study)
    elif kind == "dispersion":
        outcome = dispersion.run_dispersion(study, reports_root, resume=resume, progress=progress)
        dispersion.write_outcome_report(outcome, study)
    else:
        outcome = run_doe(study, reports_root, resume=resume, progress=progress)
    return outcome
