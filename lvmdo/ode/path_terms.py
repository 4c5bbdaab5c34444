"""Angle-of-attack path limits (thesis Eqs 4.81–4.83) in a form a quasi-Newton NLP can follow.

The total angle α = ∠(u, v_rel) has a kink at α = 0 (|u × v_rel| is not differentiable there),
which is exactly where a gravity turn flies: IPOPT did not converge on Vega LETO with
``alpha ≤ 5°`` / ``q α ≤ 60 kPa·deg`` written on α itself.  The squares α², (q α)² (the form
used until Dec 2026) are smooth but their gradient vanishes at α = 0, so the linearisation
sees no limit until it is overshot: on Vega PEO (q α)² was the worst violation at every jump
of IPOPT's primal infeasibility and the solve never converged; LETO needed 247 iterations.

:class:`AlphaPolygonComp` writes the limits as an inscribed polygon on the thrust direction's
components normal to v_rel, which are linear in the control u: LETO then converges in 69
iterations and PEO/SSO converge at all.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from lvmdo.numerics import POLYGON_SIDES, blocks_of_3, declare_sides, inscribed_factor, polygon_directions, skew

#: regularisation of |v_rel| (m/s) at v_rel = 0
_EPS_V = 1.0e-3


def _unit(x):
    """(x/|x|, d(x/|x|)/dx) for (n, 3) vectors."""
    n = np.sqrt(np.sum(x * x, axis=1))
    y = x / n[:, None]
    return y, (np.eye(3)[None] - np.einsum("ni,nj->nij", y, y)) / n[:, None, None]


def _basis(vr, r, v):
    v2 = np.sum(vr * vr, axis=1)
    nv = np.sqrt(v2 + _EPS_V**2)
    vh = vr / nv[:, None]
    n = np.cross(r, v)
    s = np.sum(n * vh, axis=1)
    e2, D2 = _unit(n - s[:, None] * vh)
    e1 = np.cross(vh, e2)
    return v2, nv, vh, n, s, e1, e2, D2


def alpha_polygon(u, v_rel, r, v, dirs, blend_speed=10.0, jac=True):
    """Projections P (n, k) of the thrust direction's pitch/yaw components (a1, a2) on the
    polygon directions ``dirs`` (k, 2), and the lift-off fade w = V²/(V² + V_c²) (n,).

    Returns ``(P, w, dP, dw_dv_rel)``; dP maps ``u``, ``v_rel``, ``r``, ``v`` to (n, k, 3)
    Jacobians (None with ``jac=False``). See :class:`AlphaPolygonComp`.
    """
    v2, nv, vh, n, s, e1, e2, D2 = _basis(v_rel, r, v)
    a = np.stack([np.sum(u * e1, 1), np.sum(u * e2, 1)], axis=1)
    p = a @ dirs.T
    vc2 = blend_speed ** 2
    w = v2 / (v2 + vc2)
    if not jac:
        return p, w, None, None
    J_vh = np.eye(3)[None] / nv[:, None, None] - np.einsum("ni,nj->nij", v_rel, v_rel) / nv[:, None, None] ** 3
    eye = np.eye(3)[None]
    # n_p = n - (n·v̂) v̂:  ∂/∂n = I - v̂v̂ᵀ,  ∂/∂v̂ = -(v̂ nᵀ + s I)
    de2_dn = D2 @ (eye - np.einsum("ni,nj->nij", vh, vh))
    de2_dvh = -D2 @ (np.einsum("ni,nj->nij", vh, n) + s[:, None, None] * eye)
    de1_dvh = -skew(e2) + skew(vh) @ de2_dvh
    de1_dn = skew(vh) @ de2_dn
    # a = (u·e1, u·e2) → (nn, 2, 3) Jacobians
    da_dvh = np.stack([np.einsum("ni,nij->nj", u, de1_dvh), np.einsum("ni,nij->nj", u, de2_dvh)], 1)
    da_dn = np.stack([np.einsum("ni,nij->nj", u, de1_dn), np.einsum("ni,nij->nj", u, de2_dn)], 1)
    jac_a = {"u": np.stack([e1, e2], 1),
             "v_rel": da_dvh @ J_vh,
             "r": da_dn @ -skew(v),  # n = r × v: ∂n/∂r = -[v]ₓ, ∂n/∂v = [r]ₓ
             "v": da_dn @ skew(r)}
    dp = {k: np.einsum("kc,ncj->nkj", dirs, J) for k, J in jac_a.items()}
    dw_dv = (2.0 * vc2 / (v2 + vc2) ** 2)[:, None] * v_rel
    return p, w, dp, dw_dv


class AlphaPolygonComp(om.ExplicitComponent):
    """The angle-of-attack limits α ≤ α_max and q α ≤ (q α)_max (Eqs 4.81–4.83) as polygons.

    In the plane normal to v̂ = v_rel/|v_rel| take e2, the unit projection of the orbit normal
    r × v, and e1 = v̂ × e2 (in the trajectory plane).  The thrust direction's components
    a1 = u·e1 (pitch) and a2 = u·e2 (yaw) satisfy a1² + a2² = sin² α for |u| = 1, and they are
    *linear* in u.  The disc sin α ≤ sin α_max is replaced by the inscribed regular
    ``sides``-gon: its projections P_k = a1 cos φ_k + a2 sin φ_k, φ_k = kπ/(sides/2), bounded by
    ± sin α_max cos(π/sides), imply α ≤ α_max (u·v̂ > 0: the thrust never points backwards).

    Outputs
        ``alpha_proj`` = w P (w = V²/(V² + V_c²) fades the limit out at lift-off, where v_rel
        and α are undefined), ``q_alpha_proj`` = q P (Pa): with |q_alpha_proj| ≤
        (q α)_max cos(π/sides), q sin α ≤ (q α)_max — q α itself to within α²/6 (0.05 % at 3°).

    Why not α²: its gradient vanishes at α = 0, where a gravity turn
    flies, so a quasi-Newton step of 1° in u overshoots q α ≤ 60 kPa·deg at 60 kPa with no
    warning from the linearisation; on Vega PEO (q α)² was the worst violation at every jump of
    IPOPT's primal infeasibility (to 15–40× the limit²).  r × v is never parallel to v_rel on an
    ascent from a rotating Earth (away from the poles), so e2 is defined at every node.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int)
        declare_sides(self.options)
        self.options.declare("blend_speed", default=10.0, types=float,
                             desc="V_c (m/s): alpha_proj fades out below it")

    @staticmethod
    def bound(limit: float, sides: int = POLYGON_SIDES) -> float:
        """The bound on |P_k| for a limit on sin α (or on q α)."""
        return limit * inscribed_factor(sides)

    def setup(self):
        nn, k = self.options["num_nodes"], self.options["sides"] // 2
        self._dirs = polygon_directions(self.options["sides"])  # (k, 2)
        self.add_input("u", val=np.tile([1.0, 0.0, 0.0], (nn, 1)), units=None)
        self.add_input("v_rel", shape=(nn, 3), units="m/s")
        self.add_input("r", shape=(nn, 3), units="m")
        self.add_input("v", shape=(nn, 3), units="m/s")
        self.add_input("q", shape=(nn,), units="Pa")
        self.add_output("alpha_proj", shape=(nn, k), units=None, desc="w × projections of (a1, a2)")
        self.add_output("q_alpha_proj", shape=(nn, k), units="Pa", desc="q × projections of (a1, a2)")
        rows, cols = blocks_of_3(nn, k)
        for out in ("alpha_proj", "q_alpha_proj"):
            self.declare_partials(out, ["u", "v_rel", "r", "v"], rows=rows, cols=cols)
        self.declare_partials("q_alpha_proj", "q", rows=np.arange(nn * k), cols=np.repeat(np.arange(nn), k))

    def _eval(self, inputs, jac):
        return alpha_polygon(inputs["u"], inputs["v_rel"], inputs["r"], inputs["v"], self._dirs,
                             self.options["blend_speed"], jac)

    def compute(self, inputs, outputs):
        p, w, _, _ = self._eval(inputs, False)
        outputs["alpha_proj"] = w[:, None] * p
        outputs["q_alpha_proj"] = inputs["q"][:, None] * p

    def compute_partials(self, inputs, partials):
        p, w, dp, dw_dv = self._eval(inputs, True)
        q = inputs["q"]
        for wrt, d in dp.items():
            alpha = w[:, None, None] * d
            if wrt == "v_rel":
                alpha = alpha + p[:, :, None] * dw_dv[:, None, :]
            partials["alpha_proj", wrt] = alpha.ravel()
            partials["q_alpha_proj", wrt] = (q[:, None, None] * d).ravel()
        partials["q_alpha_proj", "q"] = p.ravel()
