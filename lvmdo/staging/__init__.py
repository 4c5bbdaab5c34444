"""Staging optimisation (thesis Chapter 3): Lagrange-multiplier serial staging, ΔV budget,
parallel-staging conversion, an OpenMDAO component and numeric sweeps.

Plotting lives in :mod:`lvmdo.staging.plots` and is *not* imported here (physics never imports
matplotlib).
"""
from lvmdo.staging.errors import InfeasibleDeltaV, StagingInputError
from lvmdo.staging.lagrange import StagingResult, max_delta_v, optimal_staging

__all__ = ["InfeasibleDeltaV", "StagingInputError", "StagingResult", "max_delta_v", "optimal_staging"]
