"""Designed thrust profile vs a reference motor's thrust table (for Figs 5.26–5.32; no plotting).

The thesis compares the optimised piecewise-linear vacuum thrust of each designed stage with the
reference motor (P80, Zefiro 23/9; Castor 120, Orion 50SG/50/38) by eye. Burn times differ (e.g.
96.85 s vs P80's 106.7 s), so the metrics are taken on the normalised time τ = t / t_b of each
curve, τ ∈ [0, 1]:

* ``rms_difference`` = sqrt(∫₀¹ (T_d(τ) − T_r(τ))² dτ) (N) and ``rms_relative`` = that / T_avg,r;
* ``shape_rms`` = sqrt(∫₀¹ (T_d/T_avg,d − T_r/T_avg,r)² dτ): the size-independent shape error;
* ``max_abs_difference`` (N, on the samples), ``correlation`` (Pearson over continuous τ; None if
  a curve is constant);
* each curve's impulse I = ∫ T dt (exact: the reference's piecewise cubic, the design's trapezoid),
  T_avg = I / t_b, maximum thrust and its τ, and the minimum over the burn before the tail-off
  (τ ≤ ``tail_fraction``), whose ratio is the Eq 5.3 thrust ratio TR of the curve.

The reference burn time defaults to the motor's trim time (the thesis phase end: tail-off trimmed,
Sec 4.3.2) or the table end. Integrals over τ are exact: on every interval between the breaks of
both curves (the table's knots, its cut, the design knots) the integrands are polynomials of degree
≤ 6 (squares and products of a cubic and a line), integrated by 4-point Gauss–Legendre (exact to
degree 7). ``samples`` only sets the returned arrays and the max/argmax.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvmdo.propulsion.thrust_shape_comp import knot_fractions, thrust_at
from lvmdo.propulsion.thrust_table import ThrustTable

__all__ = ["ProfileComparison", "compare_thrust_profile"]


@dataclass(frozen=True)
class ProfileComparison:
    tau: np.ndarray  # normalised time samples in [0, 1]
    thrust_reference: np.ndarray  # N at tau * burn_time_reference
    thrust_design: np.ndarray  # N at tau * burn_time_design
    burn_time_reference: float  # s
    burn_time_design: float  # s
    impulse_reference: float  # N*s
    impulse_design: float  # N*s
    thrust_avg_reference: float  # N
    thrust_avg_design: float  # N
    thrust_max_reference: float  # N
    thrust_max_design: float  # N
    tau_max_reference: float
    tau_max_design: float
    thrust_ratio_reference: float  # max / min before the tail-off (Eq 5.3)
    thrust_ratio_design: float
    rms_difference: float  # N
    rms_relative: float  # rms_difference / thrust_avg_reference
    shape_rms: float  # of T / T_avg
    max_abs_difference: float  # N
    correlation: float | None


_GL_X, _GL_W = np.polynomial.legendre.leggauss(4)


def _gauss(breaks):
    """Nodes and weights on [0, 1] of 4-point Gauss-Legendre on each interval between ``breaks``."""
    b = np.unique(np.clip(np.concatenate([[0.0, 1.0], breaks]), 0.0, 1.0))
    a, c = b[:-1], b[1:]
    half = 0.5 * (c - a)
    x = (0.5 * (a + c))[:, None] + half[:, None] * _GL_X[None, :]
    w = half[:, None] * _GL_W[None, :]
    return x.ravel(), w.ravel()


def _as_table(reference):
    """(ThrustTable, default burn time) from a Motor, a ThrustTable or a (t, thrust) pair."""
    if isinstance(reference, ThrustTable):
        return reference, reference.t_end
    if hasattr(reference, "trimmed_table"):  # lvmdo.propulsion.motors.Motor
        tab = reference.trimmed_table()
        return tab, tab.t_end
    t, f = reference
    tab = ThrustTable(t, f)
    return tab, tab.t_end


def compare_thrust_profile(reference, knots, burn_time: float, reference_burn_time: float | None = None,
                           samples: int = 2001, tail_fraction: float = 0.9) -> ProfileComparison:
    """Compare the designed ``knots`` (N, at evenly spaced fractions of ``burn_time``) with ``reference``
    (a :class:`~lvmdo.propulsion.motors.Motor`, a :class:`ThrustTable` or ``(t, thrust_vac)``)."""
    tab, tb_ref_default = _as_table(reference)
    tb_r = float(tb_ref_default if reference_burn_time is None else reference_burn_time)
    tb_d = float(burn_time)
    knots = np.asarray(knots, dtype=float)
    if knots.ndim != 1 or knots.size < 2:
        raise ValueError("knots must be a 1-D array of >= 2 thrust values (N)")
    if not (tb_r > 0 and tb_d > 0):
        raise ValueError(f"burn times must be > 0 s, got reference {tb_r}, design {tb_d}")
    # sample points: uniform plus the design knots (exact corners of the piecewise-linear curve)
    tau = np.union1d(np.linspace(0.0, 1.0, samples), knot_fractions(knots.size - 1))
    t_r = tab(tau * tb_r)
    t_d = thrust_at(knots, tb_d, tau * tb_d)

    i_r = float(tab.total_impulse(tb_r) - tab.total_impulse(0.0))
    h = tb_d / (knots.size - 1)
    i_d = float(h * (knots.sum() - 0.5 * (knots[0] + knots[-1])))
    avg_r, avg_d = i_r / tb_r, i_d / tb_d
    body = tau <= tail_fraction

    def ratio(y):
        lo = float(np.min(y[body]))
        return float(np.max(y[body])) / lo if lo > 0 else float("inf")

    diff = t_d - t_r
    # exact integrals over τ (see module docstring)
    xq, wq = _gauss(np.concatenate([tab.t / tb_r, [tab.t_end / tb_r], knot_fractions(knots.size - 1)]))
    q_r, q_d = tab(xq * tb_r), thrust_at(knots, tb_d, xq * tb_d)
    rms = float(np.sqrt(np.sum(wq * (q_d - q_r) ** 2)))
    shape = float(np.sqrt(np.sum(wq * (q_d / avg_d - q_r / avg_r) ** 2)))
    mean_r, mean_d = np.sum(wq * q_r), np.sum(wq * q_d)  # = T_avg of each curve
    var_r, var_d = np.sum(wq * (q_r - mean_r) ** 2), np.sum(wq * (q_d - mean_d) ** 2)
    corr = None
    if var_r > 1e-24 * mean_r**2 and var_d > 1e-24 * mean_d**2:
        corr = float(np.sum(wq * (q_r - mean_r) * (q_d - mean_d)) / np.sqrt(var_r * var_d))
    return ProfileComparison(
        tau=tau, thrust_reference=t_r, thrust_design=t_d, burn_time_reference=tb_r, burn_time_design=tb_d,
        impulse_reference=i_r, impulse_design=i_d, thrust_avg_reference=avg_r, thrust_avg_design=avg_d,
        thrust_max_reference=float(t_r.max()), thrust_max_design=float(t_d.max()),
        tau_max_reference=float(tau[np.argmax(t_r)]), tau_max_design=float(tau[np.argmax(t_d)]),
        thrust_ratio_reference=ratio(t_r), thrust_ratio_design=ratio(t_d),
        rms_difference=rms, rms_relative=rms / avg_r,
        shape_rms=shape, max_abs_difference=float(np.max(np.abs(diff))),
        correlation=corr)
