"""Minimum-GLOM serial staging with fixed drop masses (extension of thesis Sec 3.3, Eqs 3.28–3.49).

A drop mass f_k is a fixed mass that leaves at the end of stage k's burn together with its
structure (a payload fairing, an interstage). With B_k = m_0,k+1 + f_k the mass above stage k plus
its drop (m_0,N+1 = m_pl), Eq 3.9 becomes

    m_0,k = B_k φ_k,   φ_k = Λ_k(1-ε_k)/(1-Λ_kε_k)    (m_k = m_0,k - B_k = B_k(Λ_k-1)/(1-Λ_kε_k)),

so ln m_0,1 = Σ ln φ_k + Σ_{k<N} ln(B_k/m_0,k+1) + ln m_pl and d ln m_0,1/d ln m_0,k+1 = a_{k+1}
with a_k = Π_{j<k} m_0,j+1/(m_0,j+1 + f_j) (a_1 = 1). Stationarity of ln m_0,1 subject to
Σ C_k ln Λ_k = ΔV (Eq 3.31) gives, in the thesis's q = -1/p,

    a_k/(1 - ε_kΛ_k) = C_k/q,   i.e.   Λ_k = (1 - a_k q/C_k)/ε_k                      (1)

— Eq 3.37 with C_k/a_k for C_k; a_k = 1 without drops. The a_k depend on the masses, hence on the
Λ_k. Every ln m_0,k is convex in the ΔV split (ln φ_k is convex in ΔV_k, Eq 3.32, and
ln(e^x + f_k) is convex non-decreasing of the convex ln m_0,k+1), so (1) with Eq 3.31 and the
Λ_k >= 1 bound has exactly one solution, the minimum.

Backward pass. Write s_k = a_k q = C_k(1 - ε_kΛ_k). Since a_k = a_{k+1}/r_k with
r_k = m_0,k+1/(m_0,k+1 + f_k), and m_0,k+1 depends only on the stages above k, one number s = s_N
fixes everything from the top down: Λ_N from s_N, m_0,N = (m_pl + f_N)φ_N, r_{N-1},
s_{N-1} = s_N/r_{N-1}, Λ_{N-1}, ... down to s_1 = q. A stage with s_k >= C_k(1-ε_k) would need
Λ_k < 1: it is fixed at Λ_k = 1 (zero mass, ``active = False``) — that is its KKT condition
a_k/(C_k(1-ε_k)) >= 1/q — and the pass goes on (its drop still leaves there). Increasing s
increases every s_k (r_k <= 1 falls with m_0,k+1) and lowers every Λ_k, so

    F(s) = Σ C_k ln Λ_k(s) - ΔV

is continuous and decreasing from F(0+) = Σ C_k ln(1/ε_k) - ΔV > 0 to F(s_hi) = -ΔV < 0 at
s_hi = max C_k(1-ε_k), where every stage is inactive: one root, found by Newton (F' from the same
pass) safeguarded by bisection, as :func:`lvmdo.staging.lagrange._solve_q` does for Eq 3.39. Without
drops r_k = 1, s_k = q for all k and the pass is Eq 3.37 itself.

Derivatives. :func:`backward_pass` carries forward-mode derivatives of every quantity w.r.t.
x = [ΔV, C (N), ε (N), m_pl, f (N), s]; at the root the implicit-function theorem gives
ds/dx = -F_x/F_s and every total derivative is Q_x + Q_s ds/dx
(:func:`lvmdo.staging.component.staging_sensitivities`).
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from lvmdo.staging.errors import StagingInputError

__all__ = ["backward_pass", "solve_drops", "columns"]

_MAX_ITER = 200


def columns(n: int) -> dict:
    """Column layout of the derivative arrays: ΔV, C (N), ε (N), m_pl, f (N), s."""
    return {"dv": 0, "c": slice(1, n + 1), "eps": slice(n + 1, 2 * n + 1), "m_pl": 2 * n + 1,
            "f": slice(2 * n + 2, 3 * n + 2), "s": 3 * n + 2, "size": 3 * n + 3}


def backward_pass(s: float, c, eps, m_pl: float, drops, active=None, derivatives: bool = False) -> dict:
    """Stage 1 first arrays of the pass for the top-stage s = s_N (module docstring).

    ``active`` (N,) bool fixes the active set (default: from the pass, s_k < C_k(1-ε_k)).
    Returns ``s_k`` (= a_k q), ``lam`` (Λ_k), ``one_minus`` (1 - ε_kΛ_k), ``phi`` (φ_k),
    ``initial_mass`` (N + 1: m_0,1..m_0,N and m_pl), ``active``, ``residual_dv`` (Σ C_k ln Λ_k);
    with ``derivatives`` also ``d_<name>`` rows over :func:`columns` (``d_dv`` for Σ C_k ln Λ_k).
    """
    n = len(c)
    col = columns(n)
    nx = col["size"]
    s_k, lam, one_minus, phi = (np.zeros(n) for _ in range(4))
    m0 = np.zeros(n + 1)
    act = np.zeros(n, dtype=bool) if active is None else np.asarray(active, dtype=bool)
    d_s, d_lam, d_m0 = np.zeros((n, nx)), np.zeros((n, nx)), np.zeros((n + 1, nx))
    m0[n] = m_pl
    d_m0[n, col["m_pl"]] = 1.0
    sk, dsk = float(s), np.zeros(nx)
    dsk[col["s"]] = 1.0
    for k in range(n - 1, -1, -1):
        ck, ek = c[k], eps[k]
        s_k[k] = sk
        d_s[k] = dsk
        if active is None:
            act[k] = sk < ck * (1.0 - ek)
        if act[k]:
            lam[k] = (1.0 - sk / ck) / ek  # (1)
            one_minus[k] = sk / ck
            if derivatives:
                d_lam[k] = -dsk / (ck * ek)
                d_lam[k, 1 + k] += sk / (ck**2 * ek)
                d_lam[k, n + 1 + k] -= lam[k] / ek
        else:
            lam[k], one_minus[k] = 1.0, 1.0 - ek
        phi[k] = lam[k] * (1.0 - ek) / one_minus[k]
        b = m0[k + 1] + drops[k]  # B_k
        m0[k] = b * phi[k]
        if derivatives:
            d_phi = (1.0 - ek) / one_minus[k] ** 2 * d_lam[k]
            d_phi[n + 1 + k] += lam[k] * (lam[k] - 1.0) / one_minus[k] ** 2
            d_b = d_m0[k + 1].copy()
            d_b[col["f"].start + k] += 1.0
            d_m0[k] = phi[k] * d_b + b * d_phi
        if k > 0:  # s_{k-1} = s_k / r_{k-1}, r_{k-1} = m_0,k/(m_0,k + f_{k-1})
            f_prev = drops[k - 1]
            r = m0[k] / (m0[k] + f_prev)
            if derivatives:
                d_r = (f_prev * d_m0[k]) / (m0[k] + f_prev) ** 2
                d_r[col["f"].start + k - 1] -= m0[k] / (m0[k] + f_prev) ** 2
                dsk = dsk / r - sk / r**2 * d_r
            sk = sk / r
    out = {"s_k": s_k, "lam": lam, "one_minus": one_minus, "phi": phi, "initial_mass": m0, "active": act,
           "residual_dv": float(np.sum(c * np.log(lam)))}
    if derivatives:
        d_dv = (c / lam)[:, None] * d_lam
        d_dv[np.arange(n), 1 + np.arange(n)] += np.log(lam)
        out.update(d_s_k=d_s, d_lam=d_lam, d_initial_mass=d_m0, d_dv=d_dv.sum(axis=0))
    return out


def _residual(s: float, c, eps, m_pl, drops, dv: float, slope: bool = False):
    """F(s) = Σ C_k ln Λ_k(s) - ΔV (and dF/ds); F(0) = Σ C_k ln(1/ε_k) - ΔV."""
    if s <= 0.0:
        return float(np.sum(c * -np.log(eps)) - dv), -np.inf
    res = backward_pass(s, c, eps, m_pl, drops, derivatives=slope)
    f = res["residual_dv"] - dv
    if not np.isfinite(f):  # s so small that the stack overflows: far below the root
        return np.inf, -np.inf
    return f, (float(res["d_dv"][-1]) if slope else None)


def solve_drops(c, eps, m_pl: float, drops, dv: float) -> tuple[float, int]:
    """The root s = s_N of F (module docstring) and the Newton iterations spent.

    Newton from s = min C_k(1-ε_k) (the thesis's p_0 of App. C.2), kept inside a bisection bracket
    [lo, hi] ⊂ [0, max C_k(1-ε_k)]; stops at |F| <= 1e-13 max(1, ΔV) (as Eq 3.39) plus one Newton
    step, or at a bracket of a few ulps; ``brentq`` if the iteration cap is reached; raises
    StagingInputError if that fails too.
    """
    c, eps, drops = (np.asarray(a, dtype=float) for a in (c, eps, drops))
    lo, hi = 0.0, float(np.max(c * (1.0 - eps)))
    tol = 1e-13 * max(1.0, abs(dv))
    s = float(np.min(c * (1.0 - eps)))
    for it in range(1, _MAX_ITER + 1):
        f, df = _residual(s, c, eps, m_pl, drops, dv, slope=True)
        if abs(f) <= tol:  # one more Newton step (quadratic: to round-off) if it does not do worse
            s_pol = s - f / df
            if lo <= s_pol <= hi and abs(_residual(s_pol, c, eps, m_pl, drops, dv)[0]) <= abs(f):
                return s_pol, it + 1
            return s, it
        if f > 0.0:
            lo = s
        else:
            hi = s
        s_new = s - f / df if (np.isfinite(df) and df < 0.0) else np.nan
        if not (lo < s_new < hi):
            s_new = 0.5 * (lo + hi)
        if hi - lo <= 4.0 * np.finfo(float).eps * hi:
            return s_new, it
        s = s_new
    try:
        s = brentq(lambda x: _residual(x, c, eps, m_pl, drops, dv)[0], lo, hi,
                   xtol=1e-14 * hi, rtol=4.0 * np.finfo(float).eps, maxiter=500)
    except (ValueError, RuntimeError) as exc:
        raise StagingInputError("drop_mass", f"the staging with drop masses {drops.tolist()} kg did not converge "
                                f"({exc})", "finite drop masses >= 0 kg") from None
    return float(s), _MAX_ITER
