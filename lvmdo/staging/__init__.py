"""Staging optimisation (thesis Chapter 3): Lagrange-multiplier serial staging, ΔV budget,
parallel-staging conversion, numeric sweeps, and an OpenMDAO component.

Plotting lives in :mod:`lvmdo.staging.plots` and the OpenMDAO component in
:mod:`lvmdo.staging.component`; neither is imported here (physics never imports matplotlib, and
openmdao.api does).
"""
from lvmdo.staging.budget import DeltaVBudget, delta_v_budget, launch_azimuth
from lvmdo.staging.errors import InfeasibleDeltaV, StagingInputError
from lvmdo.staging.lagrange import StagingResult, max_delta_v, optimal_staging
from lvmdo.staging.parallel import (
                                    ParallelResult,
                                    SerialEvaluation,
                                    convert_serial_to_parallel,
                                    evaluate_parallel,
                                    evaluate_serial,
)
from lvmdo.staging.sweeps import Sweep, glom_vs_delta_v, glom_vs_payload, glom_vs_stages

__all__ = [
    "DeltaVBudget", "InfeasibleDeltaV", "ParallelResult", "SerialEvaluation", "StagingInputError", "StagingResult",
    "Sweep", "convert_serial_to_parallel", "delta_v_budget", "evaluate_parallel", "evaluate_serial",
    "glom_vs_delta_v", "glom_vs_payload", "glom_vs_stages", "launch_azimuth", "max_delta_v", "optimal_staging",
]
