"""Errors raised by the staging package.

Each error names the offending input (``field``) and the allowed range (``allowed``) so that a
caller (the study loader / CLI) can print a one-line diagnostic without parsing the message.
"""
from __future__ import annotations


class StagingInputError(ValueError):
    """A non-physical or inconsistent staging input.

    Attributes
    ----------
    field : str
        Name of the offending input (``'isp'``, ``'structural_ratio'``, ``'payload_mass'``,
        ``'delta_v'``, ``'inclination'``, ...).
    problem : str
        What is wrong with it.
    allowed : str or None
        Human-readable allowed range.
    """

    def __init__(self, field: str, problem: str, allowed: str | None = None):
        self.field = field
        self.problem = problem
        self.allowed = allowed
        tail = f" (allowed: {allowed})" if allowed else ""
        super().__init__(f"{field}: {problem}{tail}")


class InfeasibleDeltaV(StagingInputError):
    """ΔV_mission is not smaller than the ideal maximum Σ C_k ln(1/ε_k) of the stack.

    Appendix C.2: when the Lagrange multiplier cannot be found the thesis code prints
    ``Failed to find a solution.`` and ``Please increase Isp, or decrease epsilon or payload
    mass.`` The message of this error states the maximum ΔV and repeats that advice.

    Attributes
    ----------
    max_delta_v : float
        Σ C_k ln(1/ε_k) (m/s), the supremum of the attainable ΔV (infinite GLOM).
    delta_v : float
        The requested ΔV_mission (m/s).
    """

    ADVICE = "Please increase Isp, or decrease epsilon or payload mass."

    def __init__(self, delta_v: float, max_delta_v: float):
        self.delta_v = float(delta_v)
        self.max_delta_v = float(max_delta_v)
        problem = (
            f"Failed to find a solution: delta_v = {self.delta_v:.2f} m/s is not below the maximum "
            f"ideal delta-V of these stages, sum C_k ln(1/eps_k) = {self.max_delta_v:.2f} m/s "
            f"(Eqs 3.39/3.44). {self.ADVICE}"
        )
        super().__init__("delta_v", problem, f"0 < delta_v < {self.max_delta_v:.2f} m/s")
