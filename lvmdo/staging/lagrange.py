"""Optimal serial staging by the method of Lagrange multipliers (thesis Sec 3.2–3.3).

Problem (Eqs 3.32–3.33): for given payload m_pl, ΔV_mission, exhaust velocities C_k = g0 Isp_k
(Eq 3.2) and structural ratios ε_k = m_s,k / (m_s,k + m_p,k) (Eq 3.12), find the stage mass
ratios Λ_k minimising ln(m_0/m_pl) = Σ ln[(1-ε_k)Λ_k / (1-ε_kΛ_k)] (Eqs 3.29–3.30) subject to
Σ C_k ln Λ_k = ΔV_mission (Eq 3.31).

Stationarity gives Λ_k = (1 + p C_k) / (p C_k ε_k) (Eq 3.37) with the multiplier p the root of
the transcendental Eq 3.39, Σ C_k ln[(1 + p C_k)/(p C_k ε_k)] = ΔV_mission, and p bounded by
p < -1 / min[C_k (1 - ε_k)] (Eq 3.44).

Numerics. We solve Eq 3.39 in the variable q = -1/p, for which Eq 3.37 becomes
Λ_k = (1 - q/C_k)/ε_k and the bracket of Eq 3.44 becomes the closed interval
0 < q <= q_max = min C_k (1 - ε_k). On it the residual
F(q) = Σ C_k ln[(1 - q/C_k)/ε_k] - ΔV is strictly decreasing and concave with
F(0) = Σ C_k ln(1/ε_k) - ΔV (the ideal maximum ΔV minus the requirement). Newton started at
q_max — the thesis's own initial guess p_0 = -1/min[C_k(1-ε_k)] of App. C.2 — therefore converges
monotonically; it is nevertheless safeguarded by a bisection bracket, an iteration cap and a
``scipy.optimize.brentq`` fallback, so it always terminates with a finite answer.

If F(q_max) > 0 the Lagrange stationary point would need Λ_k < 1 for the stage with the
smallest C_k(1-ε_k): the requested ΔV is so low that this stage should carry no propellant. The
problem is convex in the ΔV split (each term of Eq 3.32 has increasing derivative
1/[C_k(1 - ε_kΛ_k)] in ΔV_k), so the constrained optimum (Λ_k >= 1) is obtained by fixing that
stage at Λ_k = 1 (zero mass) and solving Eq 3.39 over the remaining stages. Such stages are
reported with ``active[k] = False``. The thesis's code does not treat this case.

Fixed drop masses (not in the thesis): ``drop_mass`` f_k leaving at the end of stage k's burn
with its structure (a fairing, an interstage) change Eq 3.37 to Λ_k = (1 - a_k q/C_k)/ε_k with
a_k = Π_{j<k} m_0,j+1/(m_0,j+1 + f_j), solved by a backward pass over the stages and a 1-D root
(:mod:`lvmdo.staging.drops`). The drops are in every m_0,k and in the GLOM, not in the stage
masses m_k. Without drops (``None`` or all zero) none of it runs: Eqs 3.37–3.49 bit for bit.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from lvmdo.constants import G0
from lvmdo.staging.drops import backward_pass, solve_drops
from lvmdo.staging.errors import InfeasibleDeltaV, StagingInputError

__all__ = [
    "StagingResult",
    "optimal_staging",
    "max_delta_v",
    "validate_stack",
    "solve_multiplier",
]

_MAX_NEWTON = 100


def _as_vector(value, field: str) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    if arr.ndim != 1:
        raise StagingInputError(field, f"must be a 1-D sequence (one value per stage), got shape {arr.shape}",
                                "1-D array of length N >= 1")
    if arr.size < 1:
        raise StagingInputError(field, "number of stages N must be at least 1", "N >= 1")
    return arr


def validate_stack(isp, structural_ratio, g0: float = G0) -> tuple[np.ndarray, np.ndarray]:
    """Check Isp_k and ε_k and return them as float arrays (stage 1 first).

    Raises :class:`StagingInputError` for N < 1, mismatched lengths, Isp <= 0 or non-finite,
    ε outside the open interval (0, 1) (Eq 3.12 with m_s, m_p > 0), or g0 <= 0.
    """
    isp = _as_vector(isp, "isp")
    eps = _as_vector(structural_ratio, "structural_ratio")
    if eps.size != isp.size:
        raise StagingInputError("structural_ratio",
                                f"has {eps.size} values but isp has {isp.size}; need one per stage",
                                f"{isp.size} values")
    if not np.all(np.isfinite(isp)) or np.any(isp <= 0.0):
        raise StagingInputError("isp", f"specific impulses must be finite and > 0 s, got {isp.tolist()}",
                                "Isp > 0 s")
    if not np.all(np.isfinite(eps)) or np.any(eps <= 0.0) or np.any(eps >= 1.0):
        raise StagingInputError("structural_ratio",
                                f"structural ratios must lie strictly between 0 and 1, got {eps.tolist()}",
                                "0 < epsilon < 1")
    if not (np.isfinite(g0) and g0 > 0.0):
        raise StagingInputError("g0", f"must be finite and > 0, got {g0}", "g0 > 0 m/s^2")
    return isp, eps


def max_delta_v(isp, structural_ratio, g0: float = G0) -> float:
    """Supremum of the ideal ΔV of the stack, Σ C_k ln(1/ε_k) (m/s).

    It is the limit of Eq 3.39 as p -> -inf (Λ_k -> 1/ε_k, zero payload ratio, infinite GLOM);
    any ΔV_mission at or above it is infeasible whatever the payload mass.
    """
    isp, eps = validate_stack(isp, structural_ratio, g0)
    return float(np.sum(g0 * isp * -np.log(eps)))


def _residual(q: float, c: np.ndarray, eps: np.ndarray, delta_v: float) -> float:
    """F(q) = Σ C_k ln[(1 - q/C_k)/ε_k] - ΔV, i.e. Eq 3.39 with p = -1/q."""
    return float(np.sum(c * (np.log1p(-q / c) - np.log(eps))) - delta_v)


def _residual_slope(q: float, c: np.ndarray) -> float:
    """dF/dq = -Σ C_k/(C_k - q) < 0."""
    return float(-np.sum(c / (c - q)))


def _solve_q(c: np.ndarray, eps: np.ndarray, delta_v: float) -> tuple[float, int]:
    """Root q in (0, q_max] of F for the given (all active) stages; F(q_max) <= 0 < F(0)."""
    lo, hi = 0.0, float(np.min(c * (1.0 - eps)))
    f_hi = _residual(hi, c, eps, delta_v)
    if f_hi == 0.0:
        return hi, 0
    tol = 1e-13 * max(1.0, abs(delta_v))  # ~1e3 x the rounding noise of F
    q = hi  # thesis App C.2 initial guess p_0 = -1/min(C(1-eps))
    for it in range(1, _MAX_NEWTON + 1):
        f = _residual(q, c, eps, delta_v)
        if abs(f) <= tol:
            return q, it
        if f > 0.0:
            lo = q
        else:
            hi = q
        step = -f / _residual_slope(q, c)
        q_new = q + step
        if not (lo < q_new < hi) or not np.isfinite(q_new):
            q_new = 0.5 * (lo + hi)
        if hi - lo <= 4.0 * np.finfo(float).eps * hi:
            return q_new, it
        q = q_new
    # Fallback (not expected to be reached: Newton on a concave decreasing F converges monotonically).
    f_lo = _residual(lo, c, eps, delta_v)
    if f_lo > 0.0 and _residual(hi, c, eps, delta_v) < 0.0:
        q = brentq(_residual, lo, hi, args=(c, eps, delta_v), xtol=1e-14 * hi, rtol=4e-16, maxiter=500)
    return float(q), _MAX_NEWTON


def solve_multiplier(exhaust_velocity, structural_ratio, delta_v: float):
    """Solve Eq 3.39 for the Lagrange multiplier with the Λ_k >= 1 active-set rule.

    Parameters are arrays of C_k (m/s) and ε_k and ΔV_mission (m/s), assumed valid and feasible.
    Returns ``(p, q, active, iterations)`` with p = -1/q (s/m).
    """
    c = np.asarray(exhaust_velocity, dtype=float)
    eps = np.asarray(structural_ratio, dtype=float)
    active = np.ones(c.size, dtype=bool)
    total_iter = 0
    while True:
        ca, ea = c[active], eps[active]
        q_max = float(np.min(ca * (1.0 - ea)))
        if _residual(q_max, ca, ea, delta_v) <= 0.0:
            q, it = _solve_q(ca, ea, delta_v)
            total_iter += it
            break
        # Stationary point would have Lambda < 1 for the weakest stage: fix it at Lambda = 1.
        idx = np.flatnonzero(active)
        weakest = idx[np.argmin(ca * (1.0 - ea))]
        active[weakest] = False
        if not active.any():  # only possible for delta_v <= 0, excluded by the caller
            raise StagingInputError("delta_v", f"must be > 0 m/s, got {delta_v}", "delta_v > 0 m/s")
    return -1.0 / q, q, active, total_iter


@dataclass(frozen=True)
class StagingResult:
    """Minimum-GLOM serial staging (all arrays stage 1 first, SI units).

    Attributes
    ----------
    isp : (N,) s, specific impulses Isp_k.
    structural_ratio : (N,) ε_k (Eq 3.12).
    exhaust_velocity : (N,) m/s, C_k = g0 Isp_k (Eq 3.2).
    payload_mass : kg, m_pl.
    delta_v : m/s, ΔV_mission satisfied (Eq 3.31).
    multiplier : s/m, Lagrange multiplier p (root of Eq 3.39; p < -1/min C_k(1-ε_k), Eq 3.44).
    mass_ratio : (N,) Λ_k (Eq 3.37; 1 for inactive stages).
    payload_ratio : (N,) λ_k (Eq 3.45; +inf for inactive stages, which have zero mass).
    delta_v_split : (N,) m/s, ΔV_k = C_k ln Λ_k (Eq 3.4).
    stage_mass : (N,) kg, m_k = m_s,k + m_p,k (Eqs 3.8, 3.46), without upper stages or payload.
    structural_mass : (N,) kg, m_s,k = ε_k m_k (Eq 3.48).
    propellant_mass : (N,) kg, m_p,k = m_k - m_s,k (Eq 3.49).
    initial_mass : (N,) kg, m_0,k = m_k + f_k + m_0,k+1 (Eq 3.9 with the drop f_k), mass of
        sub-rocket k at its ignition.
    glom : kg, m_0 = Σ m_k + Σ f_k + m_pl (Eq 3.47 with the drops).
    total_payload_ratio : λ_t = m_pl / m_0 (Eq 3.7).
    second_order : (N,) ∂²f*/∂Λ_k² (Eq 3.38; with drops a_k times Eq 3.38 in C_k/a_k, the
        curvature at fixed a_k — the problem with drops is convex, :mod:`lvmdo.staging.drops`).
    second_order_ok : True if Eq 3.38 holds (> 0) for every active stage and the Λ_k = 1 bound is
        KKT-consistent for every inactive one.
    active : (N,) bool, False for stages fixed at Λ_k = 1 because ΔV is too small to use them.
    iterations : Newton iterations spent on Eq 3.39 (with drops: on its generalisation).
    drop_mass : (N,) kg, f_k leaving with stage k's structure (zeros: none).
    drop_factor : (N,) a_k = Π_{j<k} m_0,j+1/(m_0,j+1 + f_j) of Λ_k = (1 - a_k q/C_k)/ε_k (ones
        without drops).
    """

    isp: np.ndarray
    structural_ratio: np.ndarray
    exhaust_velocity: np.ndarray
    payload_mass: float
    delta_v: float
    multiplier: float
    mass_ratio: np.ndarray
    payload_ratio: np.ndarray
    delta_v_split: np.ndarray
    stage_mass: np.ndarray
    structural_mass: np.ndarray
    propellant_mass: np.ndarray
    initial_mass: np.ndarray
    glom: float
    total_payload_ratio: float
    second_order: np.ndarray
    second_order_ok: bool
    active: np.ndarray
    iterations: int
    drop_mass: np.ndarray
    drop_factor: np.ndarray

    @property
    def num_stages(self) -> int:
        return int(self.isp.size)


def _frozen(a) -> np.ndarray:
    a = np.array(a, dtype=a.dtype if isinstance(a, np.ndarray) else float)
    a.setflags(write=False)
    return a


def _drop_vector(drop_mass, n: int) -> np.ndarray:
    if drop_mass is None:
        return np.zeros(n)
    f = np.atleast_1d(np.asarray(drop_mass, dtype=float))
    if f.shape != (n,):
        raise StagingInputError("drop_mass", f"has shape {f.shape}; need one value per stage", f"{n} values")
    if not np.all(np.isfinite(f)) or np.any(f < 0.0):
        raise StagingInputError("drop_mass", f"drop masses must be finite and >= 0 kg, got {f.tolist()}",
                                "f_k >= 0 kg")
    return f


def optimal_staging(isp, structural_ratio, payload_mass: float, delta_v: float, g0: float = G0,
                    drop_mass=None) -> StagingResult:
    """Minimum-GLOM serial staging (Eqs 3.28–3.49), optionally with fixed drop masses.

    Parameters
    ----------
    isp : array_like (N,), s
        Vacuum specific impulse of each stage, stage 1 first (N >= 1).
    structural_ratio : array_like (N,)
        ε_k = m_s,k/(m_s,k + m_p,k), each in (0, 1) (Eq 3.12).
    payload_mass : float, kg
        m_pl > 0 (Eq 3.6).
    delta_v : float, m/s
        ΔV_mission > 0 (Eq 3.24), below :func:`max_delta_v`.
    g0 : float, m/s²
        Standard gravity in C = g0 Isp (Eq 3.2).
    drop_mass : array_like (N,), kg, optional
        f_k >= 0, fixed masses leaving at the end of stage k's burn with its structure (a fairing,
        an interstage; :mod:`lvmdo.staging.drops`). In ``initial_mass`` and ``glom``, not in
        ``stage_mass``. ``None`` or zeros: Eqs 3.37–3.49 exactly.

    Raises
    ------
    StagingInputError
        Non-physical input (``field`` names it).
    InfeasibleDeltaV
        ΔV_mission >= Σ C_k ln(1/ε_k).
    """
    isp, eps = validate_stack(isp, structural_ratio, g0)
    m_pl = float(payload_mass)
    if not (np.isfinite(m_pl) and m_pl > 0.0):
        raise StagingInputError("payload_mass", f"must be finite and > 0 kg, got {payload_mass}", "m_pl > 0 kg")
    dv = float(delta_v)
    if not (np.isfinite(dv) and dv > 0.0):
        raise StagingInputError("delta_v", f"must be finite and > 0 m/s, got {delta_v}", "delta_v > 0 m/s")
    c = g0 * isp
    dv_max = float(np.sum(c * -np.log(eps)))
    if dv >= dv_max:
        raise InfeasibleDeltaV(dv, dv_max)

    n = isp.size
    drops = _drop_vector(drop_mass, n)
    if drops.any():  # Eq 3.37 with C_k/a_k: backward pass and its 1-D root (lvmdo.staging.drops)
        s_top, iters = solve_drops(c, eps, m_pl, drops, dv)
        bp = backward_pass(s_top, c, eps, m_pl, drops)
        active, lam_big, one_minus_eL = bp["active"], bp["lam"], bp["one_minus"]
        q = float(bp["s_k"][0])  # a_1 = 1
        p = -1.0 / q
        a = bp["s_k"] / q
        w = c / a
    else:
        p, q, active, iters = solve_multiplier(c, eps, dv)
        # Eq 3.37 in q = -1/p: Lambda_k = (1 - q/C_k)/eps_k ; then 1 - eps_k Lambda_k = q / C_k exactly.
        lam_big = np.where(active, (1.0 - q / c) / eps, 1.0)
        one_minus_eL = np.where(active, q / c, 1.0 - eps)
        a, w = np.ones(n), c
    # Eq 3.45 lambda_k = (Lambda eps - 1)/(1 - Lambda); stored as its inverse to handle Lambda = 1.
    inv_lam_small = np.where(active, (lam_big - 1.0) / one_minus_eL, 0.0)
    with np.errstate(divide="ignore"):
        lam_small = np.where(active, 1.0 / np.where(inv_lam_small > 0, inv_lam_small, 1.0), np.inf)

    stage_mass = np.zeros(n)
    initial_mass = np.zeros(n)
    above = m_pl  # m_0,k+1 (payload of stage k), Eq 3.5-3.6
    for k in range(n - 1, -1, -1):  # Eq 3.46, from stage N down to stage 1
        above = above + drops[k]  # B_k = m_0,k+1 + f_k (exactly m_0,k+1 without drops)
        stage_mass[k] = above * inv_lam_small[k]
        above = above + stage_mass[k]
        initial_mass[k] = above
    glom = float(initial_mass[0])  # Eq 3.47
    m_s = eps * stage_mass  # Eq 3.48
    m_p = stage_mass - m_s  # Eq 3.49
    dv_split = c * np.log(lam_big)  # Eq 3.4

    # Eq 3.38: -(1 + pC)/Lambda^2 + (eps/(1 - eps Lambda))^2 > 0 (with drops a_k times it in C_k/a_k)
    second = a * (-(1.0 + p * w) / lam_big**2 + (eps / one_minus_eL) ** 2)
    kkt_inactive = np.all(q >= w[~active] * (1.0 - eps[~active]) * (1.0 - 1e-12))
    second_ok = bool(np.all(second[active] > 0.0) and kkt_inactive)

    return StagingResult(
        isp=_frozen(isp), structural_ratio=_frozen(eps), exhaust_velocity=_frozen(c),
        payload_mass=m_pl, delta_v=dv, multiplier=float(p),
        mass_ratio=_frozen(lam_big), payload_ratio=_frozen(lam_small), delta_v_split=_frozen(dv_split),
        stage_mass=_frozen(stage_mass), structural_mass=_frozen(m_s), propellant_mass=_frozen(m_p),
        initial_mass=_frozen(initial_mass), glom=glom, total_payload_ratio=m_pl / glom,
        second_order=_frozen(second), second_order_ok=second_ok, active=_frozen(active), iterations=int(iters),
        drop_mass=_frozen(drops), drop_factor=_frozen(a),
    )
