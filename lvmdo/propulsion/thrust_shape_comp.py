"""Thrust-time curve of a designed solid motor (thesis Sec 5.2.1, Fig 5.13).

The vacuum thrust is piecewise linear on ``n`` evenly spaced intervals of the burn time t_b:
knot m sits at t_m = m t_b / n (m = 0..n), T_0 = T_i and T_{m+1} = T_m + s_m t_b / n, with the
initial thrust T_i and the slopes s_m (N/s) the design parameters (Fig 5.13). With ``n = 0`` the
thrust is constant (Sec 5.2.2.1) and the component still outputs two knots [T_i, T_i] at the
fractions 0 and 1 of the burn, so a consumer that interpolates the knots linearly at evenly
spaced fractions of t_b treats both cases alike (knots shape ``(max(n, 1) + 1,)``).

Outputs, with h = t_b / n:

* total vacuum impulse I = ∫ T dt = Σ h (T_m + T_m+1)/2 (the trapezoid is exact for a piecewise
  linear curve) = t_b T_i + h² Σ_m (n - m - ½) s_m;
* propellant m_p = I / (Isp g0) (Eqs 4.9, 5.1–5.2: ṁ = T / (Isp g0) integrated over the burn);
* average thrust T_avg = I / t_b (the "average thrust" rows of Tables 5.6, 5.7, 5.13);
* smooth T_max, T_min of the knots (Kreisselmeier–Steinhauser aggregates, for reports and
  objectives; error ≤ ln(n + 1)/ρ × thrust_scale, i.e. conservative: KS_max ≥ max, KS_min ≤ min);
* constraints, all *linear* in the knots and hence smooth:
  - knots ≤ T_max,design (Eqs 5.5, 5.8): constrain the ``knots`` output itself (upper bound);
  - T_max/T_min ≤ TR (Eq 5.3) as ``tr_margin`` = T_j - TR T_k ≤ 0 for every ordered pair j ≠ k
    ((n+1) n rows). It holds for all pairs iff max_j T_j ≤ TR min_k T_k (for positive knots),
    i.e. exactly Eq 5.3; unlike a KS ratio it is linear in the design (IPOPT sees constant
    Jacobian rows, no aggregation error) and the 240 rows of a 15-segment motor are cheap. The
    pairs j = k (T_j (1 - TR) ≤ 0) hold for any TR ≥ 1 and are left out.
  - slope limits (Eqs 5.4, 5.7, 5.10): "−2 % of T_max ≤ Ṫ ≤ 0.5 % of T_max" per second. Read with
    T_max the *given* maximum thrust of Eqs 5.5 / 5.8 (the symbol defined two lines earlier, a
    design limit, not the profile's own maximum), these are constant bounds on each slope:
    −s_lo T_max,d ≤ s_m ≤ s_hi T_max,d (e.g. −70 … +17.5 kN/s for Vega stage 1, T_max,d = 3500 kN).
    ``slope_margin_lo`` = s_m + s_lo T_max,d ≥ 0 and ``slope_margin_hi`` = s_m − s_hi T_max,d ≤ 0;
    since they are bounds on design variables, :func:`slope_bounds` returns the same limits for
    use as desvar bounds (IPOPT then never leaves them), which is the better way to impose them.

The decoupled approach goes the other way (Sec 5.1.1): staging gives m_p, the burn time is
given, and :class:`ConstantThrustComp` returns ṁ = m_p / t_b (Eq 5.1) and T = Isp g0 ṁ (Eq 5.2).

With ``n = 0`` only the knots, impulse, propellant, average thrust and KS outputs exist: TR and the
slope limits "are not applicable to problems with constant thrust" (end of Sec 5.2.1); the thrust
bounds are then bounds on ``thrust_initial``.

Equal burn times across named stages (Taurus, Sec 5.2.3 item 5: t_b,2 = t_b,3) are the linear
equality t_b,i − t_b,first = 0: :class:`EqualBurnTimeComp`.

Partials are exact and sparse (declared ``rows/cols``). All arithmetic is complex-step safe.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from lvmdo.constants import G0
from lvmdo.propulsion.thrust_shape import piecewise_linear_thrust

__all__ = ["ThrustShapeComp", "ConstantThrustComp", "EqualBurnTimeComp", "slope_bounds", "knot_fractions",
           "thrust_at"]

#: Default slope limits of Eqs 5.7 / 5.10 as fractions of T_max,design per second.
SLOPE_LOWER = 0.02
SLOPE_UPPER = 0.005


def knot_fractions(n_segments: int) -> np.ndarray:
    """Fractions of the burn time at which :class:`ThrustShapeComp` places its knots."""
    return np.linspace(0.0, 1.0, max(int(n_segments), 1) + 1)


def thrust_at(knots, burn_time: float, t):
    """Piecewise-linear vacuum thrust at times ``t`` since ignition (0 outside the burn): the
    trajectory's own model, :func:`lvmdo.propulsion.thrust_shape.piecewise_linear_thrust`."""
    knots = np.asarray(knots, dtype=float)
    tt = np.asarray(t, dtype=float)
    val = piecewise_linear_thrust(tt, burn_time, knots)[0]
    return np.where((tt < 0.0) | (tt > burn_time), 0.0, val)


def slope_bounds(t_max_design: float, lower: float = SLOPE_LOWER, upper: float = SLOPE_UPPER) -> tuple[float, float]:
    """Slope limits (N/s) of Eqs 5.4 / 5.7: (−lower T_max,d, +upper T_max,d)."""
    return -lower * t_max_design, upper * t_max_design


def _tr_pairs(n_knots: int) -> tuple[np.ndarray, np.ndarray]:
    """Ordered pairs (j, k), j ≠ k, row-major in j."""
    j, k = np.meshgrid(np.arange(n_knots), np.arange(n_knots), indexing="ij")
    mask = j != k
    return j[mask], k[mask]


def _ks_max(x, rho):
    """KS aggregate of the max of a real/complex vector and its gradient (weights)."""
    shift = np.max(np.real(x))
    e = np.exp(rho * (x - shift))
    s = np.sum(e)
    return shift + np.log(s) / rho, e / s


class ThrustShapeComp(om.ExplicitComponent):
    """Piecewise-linear thrust curve of one solid motor (Sec 5.2.1, Fig 5.13).

    Options: ``n_segments`` n ≥ 0 (0: constant thrust); ``t_max_design`` (N) the given maximum
    thrust (Eqs 5.5/5.8, needed for the slope margins when n ≥ 1); ``thrust_ratio`` TR (Eq 5.3,
    None: no ``tr_margin``); ``slope_lower``/``slope_upper`` (1/s, Eq 5.7 defaults 0.02/0.005);
    ``ks_rho`` and ``thrust_scale`` (N) of the smooth max/min; ``g0``.

    Inputs: ``thrust_initial`` T_i (N); ``slopes`` (n,) N/s (only if n ≥ 1); ``burn_time`` (s);
    ``isp`` (s, vacuum).
    Outputs: ``knots`` (max(n,1)+1,) N; ``impulse`` N*s; ``propellant_mass`` kg; ``thrust_avg`` N;
    ``thrust_max_ks``, ``thrust_min_ks`` N; if n ≥ 1: ``slope_margin_lo``, ``slope_margin_hi``
    (n,) N/s and, with TR, ``tr_margin`` ((n+1) n,) N.
    """

    def initialize(self):
        self.options.declare("n_segments", types=int, lower=0, desc="linear segments (0: constant thrust)")
        self.options.declare("t_max_design", default=None, types=(float, int), allow_none=True,
                             desc="given maximum thrust T_max (N), Eqs 5.5/5.8; sets the slope limits")
        self.options.declare("thrust_ratio", default=None, types=(float, int), allow_none=True,
                             desc="TR of Eq 5.3 (>= 1); None: no tr_margin output")
        self.options.declare("slope_lower", default=SLOPE_LOWER, types=float, lower=0.0,
                             desc="dT/dt >= -slope_lower T_max,d (1/s), Eq 5.7")
        self.options.declare("slope_upper", default=SLOPE_UPPER, types=float, lower=0.0,
                             desc="dT/dt <= slope_upper T_max,d (1/s), Eq 5.7")
        self.options.declare("ks_rho", default=200.0, types=float, lower=1.0,
                             desc="KS aggregation parameter on knots / thrust_scale")
        self.options.declare("thrust_scale", default=None, types=(float, int), allow_none=True,
                             desc="N; scale of the KS aggregation (default t_max_design, else 1e6 N)")
        self.options.declare("g0", default=G0, types=float)

    def setup(self):
        opt = self.options
        n = opt["n_segments"]
        nk = max(n, 1) + 1
        self._n, self._nk = n, nk
        if n >= 1 and opt["t_max_design"] is None:
            raise ValueError(f"{self.pathname}: t_max_design is required for n_segments >= 1 (slope limits)")
        tr = opt["thrust_ratio"]
        if tr is not None and tr < 1.0:
            raise ValueError(f"{self.pathname}: thrust_ratio must be >= 1, got {tr}")
        scale = opt["thrust_scale"] or opt["t_max_design"] or 1.0e6
        self._scale = float(scale)

        self.add_input("thrust_initial", val=1.0e6, units="N", desc="initial vacuum thrust T_i")
        if n >= 1:
            self.add_input("slopes", val=np.zeros(n), units="N/s", desc="slope of each evenly spaced segment")
        self.add_input("burn_time", val=90.0, units="s", desc="burn time t_b")
        self.add_input("isp", val=280.0, units="s", desc="vacuum specific impulse")

        self.add_output("knots", val=np.full(nk, 1.0e6), units="N",
                        desc="vacuum thrust at fractions linspace(0, 1, max(n,1)+1) of the burn")
        self.add_output("impulse", val=9.0e7, units="N*s", desc="total vacuum impulse I = int T dt")
        self.add_output("propellant_mass", val=3.0e4, units="kg", desc="m_p = I / (Isp g0)")
        self.add_output("thrust_avg", val=1.0e6, units="N", desc="average thrust I / t_b")
        self.add_output("thrust_max_ks", val=1.0e6, units="N", desc="smooth (KS) max of the knots")
        self.add_output("thrust_min_ks", val=1.0e6, units="N", desc="smooth (KS) min of the knots")

        # Structure of the knots in the inputs: K_m = T_i + h S_m, S_m = sum_{l<m} s_l.
        ar_k = np.arange(nk)
        self.declare_partials("knots", "thrust_initial", rows=ar_k, cols=np.zeros(nk, int), val=1.0)
        for out in ("impulse", "propellant_mass", "thrust_avg"):
            self.declare_partials(out, ["thrust_initial", "burn_time"] if (n >= 1 or out != "thrust_avg")
                                  else "thrust_initial")  # constant thrust: T_avg = T_i
        self.declare_partials("propellant_mass", "isp")
        self.declare_partials(["thrust_max_ks", "thrust_min_ks"], "thrust_initial")
        if n >= 1:
            # lower-triangular K_m / s_l for l < m
            km, kl = np.nonzero(np.tril(np.ones((nk, n)), k=-1))
            self._ks_rows, self._ks_cols = km, kl
            self.declare_partials("knots", "slopes", rows=km, cols=kl)
            self.declare_partials("knots", "burn_time", rows=ar_k[1:], cols=np.zeros(nk - 1, int))
            for out in ("impulse", "propellant_mass", "thrust_avg", "thrust_max_ks", "thrust_min_ks"):
                self.declare_partials(out, "slopes")
            self.declare_partials(["thrust_max_ks", "thrust_min_ks"], "burn_time")
            # slope margins: identity in the slopes (the T_max,d term is a constant)
            ar = np.arange(n)
            self.add_output("slope_margin_lo", val=np.ones(n), units="N/s",
                            desc="s_m + slope_lower T_max,d (>= 0)")
            self.add_output("slope_margin_hi", val=-np.ones(n), units="N/s",
                            desc="s_m - slope_upper T_max,d (<= 0)")
            self.declare_partials("slope_margin_lo", "slopes", rows=ar, cols=ar, val=1.0)
            self.declare_partials("slope_margin_hi", "slopes", rows=ar, cols=ar, val=1.0)
            if tr is not None:
                pj, pk = _tr_pairs(nk)
                self._pj, self._pk = pj, pk
                npair = pj.size
                self.add_output("tr_margin", val=-np.ones(npair), units="N",
                                desc="T_j - TR T_k for every ordered knot pair j != k (<= 0, Eq 5.3)")
                rows_i = np.arange(npair)
                self.declare_partials("tr_margin", "thrust_initial", rows=rows_i, cols=np.zeros(npair, int),
                                      val=1.0 - tr)
                # row (j, k) depends on s_l for l < max(j, k); on t_b unless j = k = 0 (never, j != k)
                mx = np.maximum(pj, pk)
                rr, cc = [], []
                for r, m in enumerate(mx):
                    rr.extend([r] * m)
                    cc.extend(range(m))
                self._tr_rows, self._tr_cols = np.asarray(rr, int), np.asarray(cc, int)
                self.declare_partials("tr_margin", "slopes", rows=self._tr_rows, cols=self._tr_cols)
                self.declare_partials("tr_margin", "burn_time", rows=rows_i, cols=np.zeros(npair, int))

    # ------------------------------------------------------------------ helpers
    def _weights(self):
        """w_m = n - m - 1/2: dI/ds_m = h^2 w_m (see module docstring)."""
        n = self._n
        return n - np.arange(n) - 0.5

    def _knots(self, inputs):
        n, nk = self._n, self._nk
        ti = inputs["thrust_initial"][0]
        if n == 0:
            return ti * np.ones(nk)
        s = inputs["slopes"]
        h = inputs["burn_time"][0] / n
        cums = np.concatenate([np.zeros(1, dtype=s.dtype), np.cumsum(s)])
        return ti + h * cums, cums

    def compute(self, inputs, outputs):
        n = self._n
        ti = inputs["thrust_initial"][0]
        tb = inputs["burn_time"][0]
        isp = inputs["isp"][0]
        g0 = self.options["g0"]
        if n == 0:
            knots = self._knots(inputs)
            impulse = tb * ti
        else:
            knots, _ = self._knots(inputs)
            h = tb / n
            impulse = tb * ti + h * h * np.sum(self._weights() * inputs["slopes"])
        outputs["knots"] = knots
        outputs["impulse"] = impulse
        outputs["propellant_mass"] = impulse / (isp * g0)
        outputs["thrust_avg"] = impulse / tb
        rho, sc = self.options["ks_rho"], self._scale
        outputs["thrust_max_ks"] = sc * _ks_max(knots / sc, rho)[0]
        outputs["thrust_min_ks"] = -sc * _ks_max(-knots / sc, rho)[0]
        if n >= 1:
            tmax = float(self.options["t_max_design"])
            s = inputs["slopes"]
            outputs["slope_margin_lo"] = s + self.options["slope_lower"] * tmax
            outputs["slope_margin_hi"] = s - self.options["slope_upper"] * tmax
            tr = self.options["thrust_ratio"]
            if tr is not None:
                outputs["tr_margin"] = knots[self._pj] - tr * knots[self._pk]

    def compute_partials(self, inputs, partials):
        n = self._n
        ti = inputs["thrust_initial"][0]
        tb = inputs["burn_time"][0]
        isp = inputs["isp"][0]
        g0 = self.options["g0"]
        c = 1.0 / (isp * g0)
        rho, sc = self.options["ks_rho"], self._scale
        if n == 0:
            knots = self._knots(inputs)
            impulse = tb * ti
            d_i_ti, d_i_tb = tb, ti
        else:
            knots, cums = self._knots(inputs)
            s = inputs["slopes"]
            w = self._weights()
            h = tb / n
            impulse = tb * ti + h * h * np.sum(w * s)
            d_i_ti = tb
            d_i_tb = ti + 2.0 * tb / n**2 * np.sum(w * s)
            d_i_s = h * h * w
            partials["knots", "slopes"] = np.full(self._ks_rows.size, h)
            partials["knots", "burn_time"] = cums[1:] / n
            for out, f in (("impulse", 1.0), ("propellant_mass", c), ("thrust_avg", 1.0 / tb)):
                partials[out, "slopes"] = f * d_i_s
        partials["impulse", "thrust_initial"] = d_i_ti
        partials["impulse", "burn_time"] = d_i_tb
        partials["propellant_mass", "thrust_initial"] = c * d_i_ti
        partials["propellant_mass", "burn_time"] = c * d_i_tb
        partials["propellant_mass", "isp"] = -impulse * c / isp
        partials["thrust_avg", "thrust_initial"] = d_i_ti / tb
        if n >= 1:  # constant thrust: T_avg = T_i, no burn-time dependence declared
            partials["thrust_avg", "burn_time"] = d_i_tb / tb - impulse / tb**2

        # KS aggregates: d KS / d K_j = weight_j; chain through the knot Jacobian.
        w_max = _ks_max(knots / sc, rho)[1]
        w_min = _ks_max(-knots / sc, rho)[1]
        for out, wt in (("thrust_max_ks", w_max), ("thrust_min_ks", w_min)):
            partials[out, "thrust_initial"] = np.sum(wt)
            if n >= 1:
                # dK_m/ds_l = h for l < m  ->  sum_{m > l} wt_m h
                tail = np.cumsum(wt[::-1])[::-1]  # sum_{m >= j}
                partials[out, "slopes"] = h * tail[1:]
                partials[out, "burn_time"] = np.sum(wt * cums) / n

        if n >= 1 and self.options["thrust_ratio"] is not None:
            tr = self.options["thrust_ratio"]
            pj, pk = self._pj, self._pk
            # d(T_j - TR T_k)/ds_l = h ([l < j] - TR [l < k]) on the declared l < max(j, k)
            rows, cols = self._tr_rows, self._tr_cols
            val = h * ((cols < pj[rows]).astype(float) - tr * (cols < pk[rows]).astype(float))
            partials["tr_margin", "slopes"] = val
            partials["tr_margin", "burn_time"] = (cums[pj] - tr * cums[pk]) / n


class EqualBurnTimeComp(om.ExplicitComponent):
    """Equal burn times across named stages (Taurus, Sec 5.2.3 item 5: t_b,2 = t_b,3).

    Option ``stages`` (≥ 2 names). Inputs ``burn_time_<name>`` (s) each; output
    ``burn_time_difference`` (len − 1,) s = t_b,name_k − t_b,name_0 for k ≥ 1, constrain to 0.
    """

    def initialize(self):
        self.options.declare("stages", types=(list, tuple), desc="names of the stages with one common burn time")

    def setup(self):
        names = list(self.options["stages"])
        if len(names) < 2 or len(set(names)) != len(names):
            raise ValueError(f"{self.pathname}: stages needs >= 2 distinct names, got {names}")
        m = len(names) - 1
        for name in names:
            self.add_input(f"burn_time_{name}", val=90.0, units="s", desc=f"burn time of {name}")
        self.add_output("burn_time_difference", val=np.zeros(m), units="s",
                        desc=f"t_b of {names[1:]} minus t_b of {names[0]} (= 0)")
        ar = np.arange(m)
        self.declare_partials("burn_time_difference", f"burn_time_{names[0]}", rows=ar, cols=np.zeros(m, int),
                              val=-1.0)
        for k, name in enumerate(names[1:]):
            self.declare_partials("burn_time_difference", f"burn_time_{name}", rows=[k], cols=[0], val=1.0)

    def compute(self, inputs, outputs):
        names = list(self.options["stages"])
        base = inputs[f"burn_time_{names[0]}"][0]
        outputs["burn_time_difference"] = np.array([inputs[f"burn_time_{n}"][0] - base for n in names[1:]])


class ConstantThrustComp(om.ExplicitComponent):
    """Constant thrust of stages sized by staging (decoupled approach, Eqs 5.1–5.2), vectorized.

    Option ``num_stages`` n. Inputs ``propellant_mass`` (n,) kg, ``burn_time`` (n,) s, ``isp`` (n,) s.
    Outputs ``mass_flow`` (n,) kg/s = m_p / t_b (Eq 5.1), ``thrust`` (n,) N = Isp g0 ṁ (Eq 5.2).
    Partials diagonal.
    """

    def initialize(self):
        self.options.declare("num_stages", types=int, lower=1)
        self.options.declare("g0", default=G0, types=float)

    def setup(self):
        n = self.options["num_stages"]
        ar = np.arange(n)
        self.add_input("propellant_mass", val=np.full(n, 1.0e4), units="kg", desc="propellant mass per stage")
        self.add_input("burn_time", val=np.full(n, 90.0), units="s", desc="burn time per stage")
        self.add_input("isp", val=np.full(n, 280.0), units="s", desc="vacuum specific impulse per stage")
        self.add_output("mass_flow", val=np.full(n, 100.0), units="kg/s", desc="m_p / t_b (Eq 5.1)")
        self.add_output("thrust", val=np.full(n, 3.0e5), units="N", desc="Isp g0 m_dot (Eq 5.2)")
        self.declare_partials("mass_flow", ["propellant_mass", "burn_time"], rows=ar, cols=ar)
        self.declare_partials("thrust", ["propellant_mass", "burn_time", "isp"], rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        mdot = inputs["propellant_mass"] / inputs["burn_time"]
        outputs["mass_flow"] = mdot
        outputs["thrust"] = inputs["isp"] * self.options["g0"] * mdot

    def compute_partials(self, inputs, partials):
        mp, tb, isp = inputs["propellant_mass"], inputs["burn_time"], inputs["isp"]
        c = isp * self.options["g0"]
        partials["mass_flow", "propellant_mass"] = 1.0 / tb
        partials["mass_flow", "burn_time"] = -mp / tb**2
        partials["thrust", "propellant_mass"] = c / tb
        partials["thrust", "burn_time"] = -c * mp / tb**2
        partials["thrust", "isp"] = self.options["g0"] * mp / tb
