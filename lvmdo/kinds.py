"""The registry of study kinds: ``[study] kind`` -> the approach module that solves it and the report
module that writes its report, as module names (strings).

Lower layers (the study checks, the DOE cases) read it to know which kinds exist and which report
belongs to one, without importing the pipeline, the approaches or the reports;
:func:`lvmdo.pipeline.run_study` imports the two modules of a kind when it runs one.
An approach module has ``solve(study, run_dir, progress) -> Result``; a report module has
``write_report(result, study, run_dir) -> list[Path]`` (see :mod:`lvmdo.pipeline`).
"""
from __future__ import annotations

#: kind -> (approach module, report module)
KINDS: dict[str, tuple[str, str]] = {
    "staging": ("lvmdo.approaches.staging_study", "lvmdo.reports.staging_report"),
    "trajectory": ("lvmdo.approaches.trajectory_study", "lvmdo.reports.trajectory_report"),
    "design": ("lvmdo.approaches.design_study", "lvmdo.reports.design_report"),
    "doe": ("lvmdo.pipeline.doe", "lvmdo.reports.doe_report"),
    "motor": ("lvmdo.approaches.motor_study", "lvmdo.reports.motor_report"),
    "architecture": ("lvmdo.pipeline.architecture", "lvmdo.reports.architecture_report"),
    "dispersion": ("lvmdo.pipeline.dispersion", "lvmdo.reports.dispersion_report"),
}


def approach_module(kind: str) -> str:
    return KINDS[kind][0]


def report_module(kind: str) -> str:
    return KINDS[kind][1]
