"""Piecewise-linear vacuum thrust of a designed solid stage (thesis Sec. 5.2.1, Fig. 5.13).

The thrust profile of a solid motor being designed is given by ``n + 1`` knots
``T_0 … T_n`` (N) at the evenly spaced fractions ``τ_k = k / n`` of the burn time ``t_b``;
between knots the thrust is linear in time:

    τ = t / t_b,  s = n τ,  k = min(floor(s), n − 1),  w = s − k
    T(t) = (1 − w) T_k + w T_{k+1}

with the derivatives (exact, wherever ``s`` is not an integer; at a knot the right-hand
piece's slope is returned)

    ∂T/∂t   =  n (T_{k+1} − T_k) / t_b
    ∂T/∂t_b = −n (T_{k+1} − T_k) t / t_b²
    ∂T/∂T_k = 1 − w,   ∂T/∂T_{k+1} = w   (0 for the other knots).

``τ`` is clamped to [0, 1] (the phase lasting the burn time never leaves it; a round-off
τ = 1 + 1e-16 at the last node reads T_n), so outside the burn the derivatives in t and t_b are
0. The total impulse is the trapezoid sum ``t_b / n · (T_0/2 + T_1 + … + T_{n−1} + T_n/2)``,
which a Radau phase whose segment ends sit on the knots integrates exactly.

Mass flow is Eq. 4.9 with the vacuum thrust (``m_dot = -T_vac / (Isp g0)``), in
:class:`lvmdo.propulsion.thrust.PropulsionComp`; this module only provides ``thrust_vac``.
Evaluation uses numpy arithmetic only (complex-step safe: the piece is chosen on the real part).
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

__all__ = ["piecewise_linear_thrust", "PiecewiseLinearThrust", "PiecewiseLinearThrustComp"]


def piecewise_linear_thrust(t, t_b, knots):
    """Thrust of the knots at times ``t`` (any shape) of a burn lasting ``t_b``.

    Returns ``(T, dT_dt, dT_dtb, dT_dknots)``: ``T``, ``dT_dt`` and ``dT_dtb`` have the shape
    of ``t``; ``dT_dknots`` has shape ``t.shape + (n + 1,)`` (two non-zeros per time).
    """
    knots = np.asarray(knots)
    n = knots.shape[-1] - 1
    if n < 1:
        raise ValueError("piecewise-linear thrust needs at least 2 knots")
    t = np.asarray(t)
    tau_raw = t / t_b
    inside = (np.real(tau_raw) >= 0.0) & (np.real(tau_raw) <= 1.0)
    tau = np.where(inside, tau_raw, np.clip(np.real(tau_raw), 0.0, 1.0))
    s = n * tau
    k = np.minimum(np.maximum(np.floor(np.real(s)).astype(int), 0), n - 1)
    w = s - k
    t_lo, t_hi = knots[k], knots[k + 1]
    slope = t_hi - t_lo
    thrust = t_lo + w * slope
    dt = np.where(inside, n * slope / t_b, 0.0)
    dtb = np.where(inside, -n * slope * t / t_b**2, 0.0)
    dk = np.zeros(t.shape + (n + 1,), dtype=np.result_type(w, float))
    idx = np.indices(t.shape)
    dk[(*idx, k)] = 1.0 - w
    dk[(*idx, k + 1)] = w
    return thrust, dt, dtb, dk


class PiecewiseLinearThrust:
    """Vacuum thrust vs time since the phase start: ``PiecewiseLinearThrust(knots, burn_time)``.

    ``knots`` (N, n + 1 values) at ``times = burn_time · k / n`` (s). Like
    :class:`lvmdo.propulsion.thrust_table.ThrustTable`, calling it returns ``T_vac(t)`` and
    :meth:`evaluate` also returns ``dT_vac/dt``; :attr:`t` are the knot times (segment ends of
    the phase's mesh, :func:`lvmdo.trajectory.phases.segment_ends`).
    """

    def __init__(self, knots, burn_time):
        knots = np.asarray(knots, dtype=float)
        if knots.ndim != 1 or len(knots) < 2:
            raise ValueError("thrust knots must be a 1-D array of at least 2 values")
        if np.any(knots < 0):
            raise ValueError("thrust knots must be >= 0")
        if not burn_time > 0:
            raise ValueError("burn time must be > 0")
        self.knots = knots
        self.burn_time = float(burn_time)

    @property
    def segments(self) -> int:
        return len(self.knots) - 1

    @property
    def t(self) -> np.ndarray:
        """Knot times (s since the phase start)."""
        return self.burn_time * np.arange(len(self.knots)) / self.segments

    def __call__(self, t):
        val = self.evaluate(t)[0]
        return float(val) if np.ndim(val) == 0 else val

    def evaluate(self, t):
        """(T_vac, dT_vac/dt) at ``t`` s since the phase start."""
        val, der, _, _ = piecewise_linear_thrust(t, self.burn_time, self.knots)
        return val, der

    def total_impulse(self) -> float:
        """∫ T_vac dt over the burn (N s): the trapezoid sum of the knots."""
        k = self.knots
        return float(self.burn_time / self.segments * (k.sum() - 0.5 * (k[0] + k[-1])))


class PiecewiseLinearThrustComp(om.ExplicitComponent):
    """``thrust_vac`` (nn,) N from ``thrust_knots`` (n + 1,) N at τ = ``t_phase`` / ``t_duration``.

    Options: ``num_nodes``; ``segments`` (n). In a Dymos phase ``thrust_knots`` is a static
    parameter, ``t_phase`` the time since the phase start and ``t_duration`` the phase duration
    (the burn time). Partials: diagonal in ``t_phase``, a column in ``t_duration``, and an
    (nn, n + 1) block in the knots (declared dense: which two knots a node reads depends on
    the values of t_phase / t_duration, which may be design variables).
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int)
        self.options.declare("segments", types=int, desc="number of linear pieces n (n + 1 knots)")

    def setup(self):
        nn, n = self.options["num_nodes"], self.options["segments"]
        if n < 1:
            raise ValueError("PiecewiseLinearThrustComp needs segments >= 1")
        ar = np.arange(nn)
        self.add_input("thrust_knots", val=np.ones(n + 1), units="N", desc="vacuum thrust at τ_k = k/n")
        self.add_input("t_phase", val=np.zeros(nn), units="s", desc="time since the phase start")
        self.add_input("t_duration", val=1.0, shape=(1,), units="s", desc="phase duration = burn time")
        self.add_output("thrust_vac", shape=(nn,), units="N", desc="vacuum thrust")
        self.declare_partials("thrust_vac", "t_phase", rows=ar, cols=ar)
        self.declare_partials("thrust_vac", "t_duration", rows=ar, cols=np.zeros(nn, int))
        self.declare_partials("thrust_vac", "thrust_knots", rows=np.repeat(ar, n + 1),
                              cols=np.tile(np.arange(n + 1), nn))

    def compute(self, inputs, outputs):
        outputs["thrust_vac"] = piecewise_linear_thrust(inputs["t_phase"], inputs["t_duration"][0],
                                                        inputs["thrust_knots"])[0]

    def compute_partials(self, inputs, partials):
        _, dt, dtb, dk = piecewise_linear_thrust(inputs["t_phase"], inputs["t_duration"][0],
                                                 inputs["thrust_knots"])
        partials["thrust_vac", "t_phase"] = dt
        partials["thrust_vac", "t_duration"] = dtb
        partials["thrust_vac", "thrust_knots"] = dk.ravel()
