"""Tabulated vacuum thrust T_vac(t) of a solid motor, smooth in time (thesis Sec. 4.3.1).

The thesis loads the digitised thrust curves "as tabulated data, and cubic interpolation
was performed" (Sec. 4.3.1).  Here the interpolant is the monotone piecewise-cubic Hermite
(PCHIP, Fritsch-Carlson) through the table: C1 in time, no overshoot (so no negative
thrust in the tail-off), exact piecewise-cubic integral.  Time is measured from the
motor's ignition, ``t_burn = time - ignition_time``; outside ``[t_0, t_end]`` of the table
the thrust is 0 (the curve is C1 inside the table, C0 at its two ends).

Mass flow follows from Eq. 4.9 in :class:`lvmdo.propulsion.thrust.PropulsionComp`
(``m_dot = -T_vac / (Isp g0)``); the altitude correction ``T = T_vac - p A_e`` (Eq. 4.7) is
its ``thrust_model='pressure_corrected'``.  This module only provides ``thrust_vac``; its component is
:class:`lvmdo.propulsion.thrust_table_comp.ThrustTableComp`.

:class:`lvmdo.numerics.PiecewiseCubic` (also used by the C_D(Mach) and NRLMSISE-00 tables) evaluates a
scipy piecewise polynomial with numpy arithmetic only, so it accepts complex input and the
components pass OpenMDAO's complex-step partials check.
"""
from __future__ import annotations

import numpy as np

from lvmdo.numerics import PiecewiseCubic

__all__ = ["ThrustTable"]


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
