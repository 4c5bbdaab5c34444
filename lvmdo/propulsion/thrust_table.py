"""Tabulated vacuum thrust T_vac(t) of a solid motor, smooth in time (thesis Sec. 4.3.1).

The thesis loads the digitised thrust curves "as tabulated data, and cubic interpolation
was performed" (Sec. 4.3.1).  Here the interpolant is the monotone piecewise-cubic Hermite
(PCHIP, Fritsch-Carlson) through the table: C1 in time, no overshoot (so no negative
thrust in the tail-off), exact piecewise-cubic integral.  Time is measured from the
motor's ignition, ``t_burn = time - ignition_time``; outside ``[t_0, t_end]`` of the table
the thrust is 0 (the curve is C1 inside the table, C0 at its two ends).

Mass flow follows from Eq. 4.9 in :class:`lvmdo.propulsion.thrust.PropulsionComp`
(``m_dot = -T_vac / (Isp g0)``); the altitude correction ``T = T_vac - p A_e`` (Eq. 4.7) is
its ``thrust_model='pressure_corrected'``.  This module only provides ``thrust_vac``.

:class:`PiecewiseCubic` (also used by the C_D(Mach) and NRLMSISE-00 tables) evaluates a
scipy piecewise polynomial with numpy arithmetic only, so it accepts complex input and the
components pass OpenMDAO's complex-step partials check.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om
from scipy.interpolate import PchipInterpolator

__all__ = ["PiecewiseCubic", "ThrustTable", "ThrustTableComp"]


class PiecewiseCubic:
    """Value and derivative of a C1 piecewise cubic given by breaks ``x`` and coefficients.

    ``coef`` has shape (4, n-1) in scipy's PPoly layout (highest power first, local variable
    ``x - x[i]``).  Outside ``[x[0], x[-1]]``: ``extrapolate='zero'`` returns 0 with zero
    slope, ``'clamp'`` the end value with zero slope, ``'linear'`` continues linearly with
    the end slope.  Evaluation is complex-step safe (intervals chosen on the real part).
    """

    def __init__(self, x, coef, extrapolate="clamp"):
        if extrapolate not in ("zero", "clamp", "linear"):
            raise ValueError(f"extrapolate must be 'zero', 'clamp' or 'linear', not {extrapolate!r}")
        self.x = np.asarray(x, dtype=float)
        self.coef = np.asarray(coef, dtype=float)
        self.extrapolate = extrapolate
        c = self.coef
        h = np.diff(self.x)[-1]
        self._end = (c[0, -1] * h**3 + c[1, -1] * h**2 + c[2, -1] * h + c[3, -1],
                     3 * c[0, -1] * h**2 + 2 * c[1, -1] * h + c[2, -1])
        self._start = (c[3, 0], c[2, 0])

    @classmethod
    def pchip(cls, x, y, extrapolate="clamp"):
        """Monotone cubic Hermite (PCHIP) through (x, y)."""
        p = PchipInterpolator(np.asarray(x, float), np.asarray(y, float), extrapolate=False)
        return cls(p.x, p.c, extrapolate)

    @classmethod
    def from_ppoly(cls, ppoly, extrapolate="clamp"):
        return cls(ppoly.x, ppoly.c, extrapolate)

    def __call__(self, xq):
        return self.evaluate(xq)[0]

    def evaluate(self, xq):
        """(value, d value / d x) at ``xq`` (any shape, real or complex)."""
        xq = np.asarray(xq)
        xr = np.real(xq)
        x = self.x
        i = np.minimum(np.maximum(np.searchsorted(x, xr, side="right") - 1, 0), len(x) - 2)  # np.clip is ~10x slower on small arrays
        dx = xq - x[i]
        c0, c1, c2, c3 = self.coef[:, i]  # one gather of the four coefficients
        val = ((c0 * dx + c1) * dx + c2) * dx + c3
        der = (3.0 * c0 * dx + 2.0 * c1) * dx + c2
        below, above = xr < x[0], xr > x[-1]
        if (below | above).any():
            if self.extrapolate == "zero":
                val = np.where(below | above, 0.0, val)
                der = np.where(below | above, 0.0, der)
            elif self.extrapolate == "clamp":
                val = np.where(below, self._start[0], np.where(above, self._end[0], val))
                der = np.where(below | above, 0.0, der)
            else:
                val = np.where(below, self._start[0] + self._start[1] * (xq - x[0]),
                               np.where(above, self._end[0] + self._end[1] * (xq - x[-1]), val))
                der = np.where(below, self._start[1], np.where(above, self._end[1], der))
        return val, der

    def integral(self, a=None, b=None):
        """Exact integral of the cubic pieces over ``[a, b]`` within the breaks (default: all)."""
        from scipy.interpolate import PPoly

        p = PPoly(self.coef, self.x, extrapolate=False)
        a = self.x[0] if a is None else max(a, self.x[0])
        b = self.x[-1] if b is None else min(b, self.x[-1])
        return float(p.integrate(a, b)) if b > a else 0.0


class ThrustTable:
    """Vacuum thrust vs time since ignition: ``ThrustTable(t, thrust_vac)`` (s, N).

    Calling it returns ``T_vac(t_burn)``; :meth:`evaluate` also returns ``dT_vac/dt``.
    ``t_cut`` (s) ends the curve early (0 thrust after it) without changing its shape:
    the tail-off trimming of :meth:`truncated`.
    """

    def __init__(self, t, thrust_vac, t_cut=None):
        t = np.asarray(t, dtype=float)
        f = np.asarray(thrust_vac, dtype=float)
        if t.ndim != 1 or t.shape != f.shape or len(t) < 2:
            raise ValueError("thrust table needs 1-D arrays t, thrust_vac of equal length >= 2")
        if np.any(np.diff(t) <= 0):
            raise ValueError("thrust table times must be strictly increasing")
        if np.any(f < 0):
            raise ValueError("thrust table values must be >= 0")
        self.t = t
        self.thrust_vac = f
        self._pc = PiecewiseCubic.pchip(t, f, extrapolate="zero")
        self.t_cut = float(t[-1]) if t_cut is None else min(float(t_cut), float(t[-1]))

    @property
    def t_end(self):
        """Last time with thrust (s since ignition): the table end or the cut."""
        return self.t_cut

    def __call__(self, t_burn):
        return self.evaluate(t_burn)[0]

    def evaluate(self, t_burn):
        val, der = self._pc.evaluate(t_burn)
        if self.t_cut < self.t[-1]:
            after = np.real(np.asarray(t_burn)) > self.t_cut
            val, der = np.where(after, 0.0, val), np.where(after, 0.0, der)
        return val, der

    def total_impulse(self, t_end=None):
        """Vacuum impulse int T_vac dt (N s) from the table start to ``t_end`` (default: end)."""
        t_end = self.t_cut if t_end is None else min(t_end, self.t_cut)
        return self._pc.integral(None, t_end)

    def truncated(self, t_end):
        """The same curve ending at ``t_end`` (tail-off trimming, thesis Sec. 4.3.2: the last
        table points are removed so the phase ends at ``t_end``)."""
        return ThrustTable(self.t, self.thrust_vac, t_cut=t_end)


class ThrustTableComp(om.ExplicitComponent):
    """``thrust_vac`` (nn,) N of a tabulated motor at ``time - ignition_time``.

    Options: ``num_nodes``; ``table`` (:class:`ThrustTable`, or a pair ``(t, thrust_vac)``).
    Inputs: ``time`` (nn,) s; ``ignition_time`` (1,) s.  Partials are diagonal in ``time``
    and a column in ``ignition_time`` (d/d t_ign = -dT/dt).
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int)
        self.options.declare("table", desc="ThrustTable or (t, thrust_vac) arrays")

    def setup(self):
        nn = self.options["num_nodes"]
        tab = self.options["table"]
        self._table = tab if isinstance(tab, ThrustTable) else ThrustTable(*tab)
        ar = np.arange(nn)
        self.add_input("time", val=np.zeros(nn), units="s", desc="mission time")
        self.add_input("ignition_time", val=0.0, shape=(1,), units="s",
                       desc="mission time of the motor's ignition")
        self.add_output("thrust_vac", shape=(nn,), units="N", desc="vacuum thrust")
        self.declare_partials("thrust_vac", "time", rows=ar, cols=ar)
        self.declare_partials("thrust_vac", "ignition_time", rows=ar, cols=np.zeros(nn, int))

    def compute(self, inputs, outputs):
        outputs["thrust_vac"] = self._table(inputs["time"] - inputs["ignition_time"][0])

    def compute_partials(self, inputs, partials):
        der = self._table.evaluate(inputs["time"] - inputs["ignition_time"][0])[1]
        partials["thrust_vac", "time"] = der
        partials["thrust_vac", "ignition_time"] = -der
