"""Smooth forms of the angle-of-attack path constraints (thesis Eqs 4.81–4.83).

The total angle α = ∠(u, v_rel) has a kink at α = 0 (|u × v_rel| is not differentiable there),
which is exactly where a gravity turn flies; IPOPT with a quasi-Newton Hessian did not converge
on Vega LETO with ``alpha ≤ 5°`` / ``q α ≤ 60 kPa·deg`` written on α itself. The squares are
smooth: with c = cos α = u·v_rel / (|u| |v_rel|),

    α² = acos(c)² = 2x + x²/3 + 8x³/45 + …,  x = 1 − c   (analytic at c = 1),

so this component outputs

* ``alpha_sq_w`` = α² · V² / (V² + V_c²) — α² faded out below V_c (default 10 m/s) where the
  air-relative velocity, hence α, is undefined (the first second after lift-off); constrain
  ``alpha_sq_w ≤ α_max²`` (Eqs 4.81, 4.83);
* ``q_alpha_sq`` = (q α)² — constrain ≤ (q α)_max² (Eq 4.82); it vanishes as V⁴ at low speed.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

#: below this |1 - cos α| the series of acos² is used (its first neglected term is ~1e-17)
_SERIES_X = 1.0e-4
#: regularisation of |v_rel| (m/s) at v_rel = 0
_EPS_V = 1.0e-3


def acos_sq(c):
    """(acos(c)², d/dc) for c in [-1, 1], accurate through c = 1."""
    c = np.clip(c, -1.0, 1.0)
    x = 1.0 - c
    small = x < _SERIES_X
    xs = np.where(small, x, 0.0)
    f_s = 2.0 * xs + xs**2 / 3.0 + 8.0 * xs**3 / 45.0
    d_s = -(2.0 + 2.0 * xs / 3.0 + 8.0 * xs**2 / 15.0)
    cl = np.where(small, 0.0, c)
    th = np.arccos(cl)
    sn = np.sqrt(np.maximum(1.0 - cl * cl, 1e-300))
    f = np.where(small, f_s, th * th)
    d = np.where(small, d_s, -2.0 * th / sn)
    return f, d


class AlphaSquaredComp(om.ExplicitComponent):
    """Inputs u (nn,3), v_rel (nn,3) m/s, q (nn,) Pa; outputs alpha_sq_w (rad²), q_alpha_sq (Pa²·rad²)."""

    def initialize(self):
        self.options.declare("num_nodes", types=int)
        self.options.declare("blend_speed", default=10.0, types=float,
                             desc="V_c (m/s): alpha_sq_w fades out below it")

    def setup(self):
        nn = self.options["num_nodes"]
        self.add_input("u", val=np.tile([1.0, 0.0, 0.0], (nn, 1)), units=None)
        self.add_input("v_rel", shape=(nn, 3), units="m/s")
        self.add_input("q", shape=(nn,), units="Pa")
        self.add_output("alpha_sq_w", shape=(nn,), units="rad**2")
        self.add_output("q_alpha_sq", shape=(nn,), units="Pa**2*rad**2")
        rows = np.repeat(np.arange(nn), 3)
        cols = np.arange(3 * nn)
        for out in ("alpha_sq_w", "q_alpha_sq"):
            self.declare_partials(out, ["u", "v_rel"], rows=rows, cols=cols)
        ar = np.arange(nn)
        self.declare_partials("q_alpha_sq", "q", rows=ar, cols=ar)

    def _terms(self, inputs):
        u, v = inputs["u"], inputs["v_rel"]
        nu = np.sqrt(np.sum(u * u, axis=1))
        v2 = np.sum(v * v, axis=1)
        nv = np.sqrt(v2 + _EPS_V**2)
        c = np.sum(u * v, axis=1) / (nu * nv)
        vc2 = self.options["blend_speed"] ** 2
        w = v2 / (v2 + vc2)
        return u, v, nu, nv, v2, c, w, vc2

    def compute(self, inputs, outputs):
        _, _, _, _, _, c, w, _ = self._terms(inputs)
        h, _ = acos_sq(c)
        outputs["alpha_sq_w"] = h * w
        outputs["q_alpha_sq"] = inputs["q"] ** 2 * h

    def compute_partials(self, inputs, partials):
        u, v, nu, nv, v2, c, w, vc2 = self._terms(inputs)
        h, dh = acos_sq(c)
        dc_du = v / (nu * nv)[:, None] - (c / nu**2)[:, None] * u
        dc_dv = u / (nu * nv)[:, None] - (c / nv**2)[:, None] * v
        dw_dv = (2.0 * vc2 / (v2 + vc2) ** 2)[:, None] * v
        q = inputs["q"]
        partials["alpha_sq_w", "u"] = ((dh * w)[:, None] * dc_du).ravel()
        partials["alpha_sq_w", "v_rel"] = ((dh * w)[:, None] * dc_dv + h[:, None] * dw_dv).ravel()
        partials["q_alpha_sq", "u"] = ((q**2 * dh)[:, None] * dc_du).ravel()
        partials["q_alpha_sq", "v_rel"] = ((q**2 * dh)[:, None] * dc_dv).ravel()
        partials["q_alpha_sq", "q"] = 2.0 * q * h
