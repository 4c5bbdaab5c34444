"""Numeric sweeps of the optimal serial staging (thesis Figs 3.6–3.8). No plotting here.

* :func:`glom_vs_stages` — GLOM against the number of stages N (Fig 3.6),
* :func:`glom_vs_delta_v` — GLOM against ΔV_mission (Fig 3.7: exponential growth),
* :func:`glom_vs_payload` — GLOM against payload mass (Fig 3.8: linear, since Λ_k of Eq 3.37
  does not depend on m_pl and Eq 3.46 scales every stage with m_pl).

Infeasible points (ΔV above Σ C_k ln(1/ε_k)) are kept with ``feasible = False`` and ``glom = inf``.
The thesis does not print the stage data behind Figs 3.6–3.8; the caller supplies it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvmdo.staging.errors import InfeasibleDeltaV, StagingInputError
from lvmdo.staging.lagrange import optimal_staging

__all__ = ["Sweep", "glom_vs_stages", "glom_vs_delta_v", "glom_vs_payload"]


@dataclass(frozen=True)
class Sweep:
    """One sweep: ``x`` values (``x_name`` in ``x_unit``), GLOM (kg) and λ_t at each point."""

    x_name: str
    x_unit: str
    x: np.ndarray
    glom: np.ndarray  # kg; inf where infeasible
    total_payload_ratio: np.ndarray  # 0 where infeasible
    feasible: np.ndarray  # bool
    stage_mass: tuple  # per point: (N,) stage masses in kg, or None where infeasible
    figure: str  # thesis figure it corresponds to

    def rows(self) -> list[tuple[float, float, float]]:
        """(x, GLOM kg, λ_t) per point, for reports."""
        return [(float(a), float(b), float(c)) for a, b, c in zip(self.x, self.glom, self.total_payload_ratio)]


def _run(xs, build, x_name, x_unit, figure) -> Sweep:
    gl, lt, ok, sm = [], [], [], []
    for x in xs:
        isp, eps, mpl, dv = build(x)
        try:
            r = optimal_staging(isp, eps, mpl, dv)
        except InfeasibleDeltaV:
            gl.append(np.inf)
            lt.append(0.0)
            ok.append(False)
            sm.append(None)
            continue
        gl.append(r.glom)
        lt.append(r.total_payload_ratio)
        ok.append(True)
        sm.append(np.array(r.stage_mass))
    return Sweep(x_name=x_name, x_unit=x_unit, x=np.asarray(xs, dtype=float), glom=np.array(gl),
                 total_payload_ratio=np.array(lt), feasible=np.array(ok, dtype=bool), stage_mass=tuple(sm),
                 figure=figure)


def _per_stage(value, n: int, field: str) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    if arr.size == 1:
        return np.full(n, arr[0])
    if arr.size < n:
        raise StagingInputError(field, f"needs a single value or at least {n} values, got {arr.size}",
                                f"1 or >= {n} values")
    return arr[:n]


def glom_vs_stages(isp, structural_ratio, payload_mass: float, delta_v: float, max_stages: int = 6) -> Sweep:
    """GLOM for N = 1..max_stages (Fig 3.6).

    ``isp``/``structural_ratio`` are either single values (identical stages) or sequences of at
    least ``max_stages`` values of which the first N are used for an N-stage vehicle.
    """
    if int(max_stages) < 1:
        raise StagingInputError("max_stages", f"must be >= 1, got {max_stages}", ">= 1")
    ns = np.arange(1, int(max_stages) + 1)
    _per_stage(isp, ns[-1], "isp")
    _per_stage(structural_ratio, ns[-1], "structural_ratio")
    return _run(ns, lambda n: (_per_stage(isp, int(n), "isp"), _per_stage(structural_ratio, int(n), "structural_ratio"),
                               payload_mass, delta_v), "number of stages", "-", "Fig 3.6")


def glom_vs_delta_v(isp, structural_ratio, payload_mass: float, delta_v_values) -> Sweep:
    """GLOM against ΔV_mission (m/s) for a fixed stack (Fig 3.7)."""
    return _run(np.asarray(delta_v_values, dtype=float), lambda dv: (isp, structural_ratio, payload_mass, dv),
                "mission delta-V", "m/s", "Fig 3.7")


def glom_vs_payload(isp, structural_ratio, payload_values, delta_v: float) -> Sweep:
    """GLOM against payload mass (kg) for a fixed stack and ΔV (Fig 3.8)."""
    return _run(np.asarray(payload_values, dtype=float), lambda m: (isp, structural_ratio, m, delta_v),
                "payload mass", "kg", "Fig 3.8")
