"""OpenMDAO component computing orbital elements from ECI states, with analytic partials.

``OrbitElementsComp(num_nodes=nn, mu=MU_EARTH)``

Inputs
    ``r`` (nn, 3) m, ``v`` (nn, 3) m/s -- ECI position and inertial velocity.
Outputs
    ``a`` m, ``e`` (-), ``inc`` rad, ``raan`` rad, ``argp`` rad, ``ta`` rad (true anomaly),
    ``energy`` m**2/s**2, ``h_vec`` (nn, 3) m**2/s, ``h_mag`` m**2/s, ``e_vec`` (nn, 3) (-),
    ``r_p`` m, ``r_a`` m, ``hz_over_h`` (-) (= cos i).

Each output at node k depends only on ``r[k]``, ``v[k]``; partials are declared sparse
(one 1x3 or 3x3 block per node).  The formulas are those of :mod:`lvmdo.orbits.elements`
(all angles by ``arctan2``) *without* the degenerate-case fall-backs, so the values agree
with :func:`~lvmdo.orbits.elements.rv_to_elements` wherever the elements are defined.

Conditioning (where gradients blow up or are discontinuous)
-----------------------------------------------------------
* ``energy``, ``h_vec``, ``h_mag``, ``e_vec``, ``hz_over_h``: smooth everywhere |h| > 0
  (``hz_over_h`` is the recommended inclination measure near i = 0 or pi).
* ``a``: smooth except near parabolic orbits (energy -> 0), |da| ~ 1/energy^2.
* ``e``, ``r_p``, ``r_a``: bounded gradients everywhere, but |e_vec| has a cone point at
  e = 0, so their gradient *direction* is undefined at an exactly circular orbit.  For
  near-circular targets use :class:`EccentricityPolygonComp` / :class:`ApsisPolygonComp`
  (below); never ``argp``/``ta``.
* ``inc``: gradient ~ 1/sin i, singular at i = 0 and pi (use ``hz_over_h`` there).
* ``raan``: gradient ~ 1/sin i, undefined at i = 0, pi.
* ``argp``: gradient ~ 1/(e sin i) roughly; singular at e = 0 or i = 0, pi.
* ``ta``: gradient ~ 1/e, singular at e = 0.
At *exactly* degenerate points (e = 0, sin i = 0, energy = 0) the undefined partials are
reported as 0 rather than NaN, so that they cannot poison a linear solve.
Angles are wrapped to [0, 2 pi): the value jumps by 2 pi across 0 but the partials are
continuous; do not put an equality constraint at a target angle of exactly 0.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om
from openmdao.utils import cs_safe

from lvmdo.constants import MU_EARTH
from lvmdo.numerics import POLYGON_SIDES, blocks_of_3, declare_sides, inscribed_factor, polygon_directions, skew

__all__ = ["ApsisPolygonComp", "EccentricityPolygonComp", "FlightPathSineComp", "OrbitElementsComp"]

_SCALARS = {
    "a": "m",
    "e": None,
    "inc": "rad",
    "raan": "rad",
    "argp": "rad",
    "ta": "rad",
    "energy": "m**2/s**2",
    "h_mag": "m**2/s",
    "r_p": "m",
    "r_a": "m",
    "hz_over_h": None,
}
_VECTORS = {"h_vec": "m**2/s", "e_vec": None}


def _norm(x):
    """Complex-step-safe Euclidean norm over the last axis."""
    return np.sqrt(np.einsum("ni,ni->n", x, x))


def _wrap(x):
    """Wrap to [0, 2 pi) acting on the real part only (complex-step safe)."""
    two_pi = 2.0 * np.pi
    return x - two_pi * np.floor(np.real(x) / two_pi)


def _sdiv(num, den):
    """``num / den[:, None]`` with 0 where ``den == 0`` (exactly degenerate orbits)."""
    den = den[:, None]
    ok = den != 0.0
    return np.where(ok, num / np.where(ok, den, 1.0), 0.0)


class OrbitElementsComp(om.ExplicitComponent):
    """Classical and well-conditioned orbit quantities of ECI states (see module docstring)."""

    def initialize(self):
        self.options.declare("num_nodes", types=int, default=1, desc="number of nodes")
        self.options.declare("mu", types=float, default=MU_EARTH,
                             desc="gravitational parameter (m**3/s**2)")

    def setup(self):
        nn = self.options["num_nodes"]
        self.add_input("r", val=np.tile([7.0e6, 0.0, 0.0], (nn, 1)), shape=(nn, 3), units="m",
                       desc="ECI position")
        self.add_input("v", val=np.tile([0.0, 7.5e3, 0.0], (nn, 1)), shape=(nn, 3), units="m/s",
                       desc="ECI inertial velocity")
        for name, units in _SCALARS.items():
            self.add_output(name, shape=(nn,), units=units)
        for name, units in _VECTORS.items():
            self.add_output(name, shape=(nn, 3), units=units)

        ar = np.arange(nn)
        rows_s = np.repeat(ar, 3)
        cols_s = np.arange(3 * nn)
        rows_v = np.repeat(np.arange(3 * nn), 3)
        cols_v = (3 * ar[:, None, None] + np.zeros((1, 3, 1), int) + np.arange(3)[None, None, :]).ravel()
        for of in _SCALARS:
            for wrt in ("r", "v"):
                self.declare_partials(of, wrt, rows=rows_s, cols=cols_s)
        for of in _VECTORS:
            for wrt in ("r", "v"):
                self.declare_partials(of, wrt, rows=rows_v, cols=cols_v)

    # ------------------------------------------------------------------ shared quantities
    def _basic(self, r, v):
        mu = self.options["mu"]
        q = {}
        q["rm"] = _norm(r)
        q["v2"] = np.einsum("ni,ni->n", v, v)
        q["rv"] = np.einsum("ni,ni->n", r, v)
        q["h"] = np.cross(r, v)
        q["hm"] = _norm(q["h"])
        q["e_vec"] = ((q["v2"] - mu / q["rm"])[:, None] * r - q["rv"][:, None] * v) / mu
        q["e"] = _norm(q["e_vec"])
        q["energy"] = 0.5 * q["v2"] - mu / q["rm"]
        q["a"] = -mu / (2.0 * q["energy"])
        h = q["h"]
        q["nm"] = np.sqrt(h[:, 0] ** 2 + h[:, 1] ** 2)
        q["n_dot_e"] = -h[:, 1] * q["e_vec"][:, 0] + h[:, 0] * q["e_vec"][:, 1]
        return q

    def compute(self, inputs, outputs):
        mu = self.options["mu"]
        r, v = inputs["r"], inputs["v"]
        q = self._basic(r, v)
        h, ev, hm = q["h"], q["e_vec"], q["hm"]
        outputs["a"] = q["a"]
        outputs["e"] = q["e"]
        outputs["energy"] = q["energy"]
        outputs["h_vec"] = h
        outputs["h_mag"] = hm
        outputs["e_vec"] = ev
        outputs["hz_over_h"] = h[:, 2] / hm
        atan2 = cs_safe.arctan2
        outputs["inc"] = atan2(q["nm"], h[:, 2])
        outputs["raan"] = _wrap(atan2(h[:, 0], -h[:, 1]))
        outputs["argp"] = _wrap(atan2(hm * ev[:, 2], q["n_dot_e"]))
        outputs["ta"] = _wrap(atan2(hm * q["rv"], hm**2 - mu * q["rm"]))
        outputs["r_p"] = q["a"] * (1.0 - q["e"])
        outputs["r_a"] = q["a"] * (1.0 + q["e"])

    def compute_partials(self, inputs, partials):
        mu = self.options["mu"]
        r, v = inputs["r"], inputs["v"]
        n = r.shape[0]
        q = self._basic(r, v)
        h, ev, hm, rm, rv, e = q["h"], q["e_vec"], q["hm"], q["rm"], q["rv"], q["e"]
        eye = np.broadcast_to(np.eye(3), (n, 3, 3))

        # Jacobians of the vector quantities, (n, 3, 3): d(out_i)/d(in_j)
        dh = {"r": -skew(v), "v": skew(r)}
        rhat = r / rm[:, None]
        de = {
            "r": ((q["v2"] - mu / rm)[:, None, None] * eye
                  + mu * np.einsum("ni,nj->nij", r, rhat) / rm[:, None, None] ** 2
                  - np.einsum("ni,nj->nij", v, v)) / mu,
            "v": (2.0 * np.einsum("ni,nj->nij", r, v) - rv[:, None, None] * eye
                  - np.einsum("ni,nj->nij", v, r)) / mu,
        }
        # gradients of scalars, (n, 3)
        g_rm = {"r": rhat, "v": np.zeros_like(r)}
        g_rv = {"r": v, "v": r}
        g_energy = {"r": mu * r / rm[:, None] ** 3, "v": v}
        hhat = _sdiv(h, hm)
        ehat = _sdiv(ev, e)
        energy = q["energy"]
        a = q["a"]
        nm = q["nm"]
        nde = q["n_dot_e"]
        s_w = hm * ev[:, 2]
        s_t = hm * rv
        c_t = hm**2 - mu * rm

        for wrt in ("r", "v"):
            jh, je = dh[wrt], de[wrt]
            g_hm = np.einsum("ni,nij->nj", hhat, jh)
            g_e = np.einsum("ni,nij->nj", ehat, je)
            g_a = _sdiv(0.5 * mu * g_energy[wrt], energy**2)
            partials["energy", wrt] = g_energy[wrt].ravel()
            partials["a", wrt] = g_a.ravel()
            partials["e", wrt] = g_e.ravel()
            partials["h_vec", wrt] = jh.ravel()
            partials["e_vec", wrt] = je.ravel()
            partials["h_mag", wrt] = g_hm.ravel()
            partials["r_p", wrt] = ((1.0 - e)[:, None] * g_a - a[:, None] * g_e).ravel()
            partials["r_a", wrt] = ((1.0 + e)[:, None] * g_a + a[:, None] * g_e).ravel()
            partials["hz_over_h", wrt] = _sdiv(
                jh[:, 2, :] - _sdiv(h[:, 2:3], hm) * g_hm, hm).ravel()
            # inc = atan2(nm, hz)
            g_nm = _sdiv(h[:, 0, None] * jh[:, 0, :] + h[:, 1, None] * jh[:, 1, :], nm)
            partials["inc", wrt] = _sdiv(
                h[:, 2, None] * g_nm - nm[:, None] * jh[:, 2, :], hm**2).ravel()
            # raan = atan2(hx, -hy)
            partials["raan", wrt] = _sdiv(
                -h[:, 1, None] * jh[:, 0, :] + h[:, 0, None] * jh[:, 1, :], nm**2).ravel()
            # argp = atan2(hm e_z, n.e),  n.e = -hy ex + hx ey
            g_s = ev[:, 2, None] * g_hm + hm[:, None] * je[:, 2, :]
            g_c = (-h[:, 1, None] * je[:, 0, :] - ev[:, 0, None] * jh[:, 1, :]
                   + h[:, 0, None] * je[:, 1, :] + ev[:, 1, None] * jh[:, 0, :])
            partials["argp", wrt] = _sdiv(
                nde[:, None] * g_s - s_w[:, None] * g_c, s_w**2 + nde**2).ravel()
            # ta = atan2(hm rv, hm^2 - mu rm)
            g_st = rv[:, None] * g_hm + hm[:, None] * g_rv[wrt]
            g_ct = 2.0 * hm[:, None] * g_hm - mu * g_rm[wrt]
            partials["ta", wrt] = _sdiv(
                c_t[:, None] * g_st - s_t[:, None] * g_ct, s_t**2 + c_t**2).ravel()


class EccentricityPolygonComp(om.ExplicitComponent):
    """A near-circular target's shape limit e ≤ e_max (Eq 4.102) as an inscribed regular polygon.

    In the orbit plane the eccentricity vector has, in the local frame of the state, the exact
    components e cos θ* = h²/(μ r) − 1 and e sin θ* = (r·v) h / (μ r) (θ* the true anomaly).
    Both are smooth functions of the state whose curvature is O(1): a 1 m/s change of velocity
    moves them by ~3e-4 almost linearly.  The disc e ≤ e_max is replaced by the regular
    ``sides``-gon inscribed in it: the projections ``e_proj[k]`` of (e cos θ*, e sin θ*) on the
    directions kπ/(sides/2), k = 0 … sides/2 − 1, bounded by ± e_max cos(π/sides), which imply
    e ≤ e_max (the octagon keeps 92 % of the disc's radius).

    Why not e² ≤ e_max² (the form used until Dec 2026): e² changes by its own size for a
    ~0.4 m/s velocity change at e ≈ 1e-4, a relative curvature of 1/e that a limited-memory
    quasi-Newton Hessian cannot follow; on Vega PEO IPOPT's primal infeasibility jumped by 1e2
    every few tens of iterations and never converged.  ``e`` itself has a cone point at 0.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, default=1, desc="number of nodes")
        declare_sides(self.options)
        self.options.declare("mu", types=float, default=MU_EARTH,
                             desc="gravitational parameter (m**3/s**2)")

    @staticmethod
    def bound(e_max: float, sides: int = POLYGON_SIDES) -> float:
        """The bound on |e_proj[k]| for a polygon inscribed in the disc e ≤ e_max."""
        return e_max * inscribed_factor(sides)

    def setup(self):
        nn, k = self.options["num_nodes"], self.options["sides"] // 2
        self._dirs = polygon_directions(self.options["sides"])  # (k, 2)
        self.add_input("r", val=np.tile([7.0e6, 0.0, 0.0], (nn, 1)), shape=(nn, 3), units="m",
                       desc="ECI position")
        self.add_input("v", val=np.tile([0.0, 7.5e3, 0.0], (nn, 1)), shape=(nn, 3), units="m/s",
                       desc="ECI inertial velocity")
        self.add_output("e_proj", shape=(nn, k), units=None,
                        desc="projections of (e cos ta, e sin ta) on the polygon's directions")
        rows, cols = blocks_of_3(nn, k)
        for wrt in ("r", "v"):
            self.declare_partials("e_proj", wrt, rows=rows, cols=cols)

    def _parts(self, r, v):
        mu = self.options["mu"]
        rm = _norm(r)
        hv = np.cross(r, v)
        hm = _norm(hv)
        sig = np.einsum("ni,ni->n", r, v)
        ec = hm**2 / (mu * rm) - 1.0
        es = sig * hm / (mu * rm)
        return mu, rm, hv, hm, sig, ec, es

    def compute(self, inputs, outputs):
        *_, ec, es = self._parts(inputs["r"], inputs["v"])
        outputs["e_proj"] = np.stack([ec, es], axis=1) @ self._dirs.T

    def compute_partials(self, inputs, partials):
        r, v = inputs["r"], inputs["v"]
        mu, rm, hv, hm, sig, ec, es = self._parts(r, v)
        rhat = r / rm[:, None]
        dh = {"r": np.cross(v, hv) / hm[:, None], "v": np.cross(hv, r) / hm[:, None]}
        dsig = {"r": v, "v": r}
        drm = {"r": rhat, "v": np.zeros_like(r)}
        c = 1.0 / (mu * rm)
        for wrt in ("r", "v"):
            d_ec = (2.0 * hm * c)[:, None] * dh[wrt] - (hm**2 * c / rm)[:, None] * drm[wrt]
            d_es = (c[:, None] * (dsig[wrt] * hm[:, None] + sig[:, None] * dh[wrt])
                    - (sig * hm * c / rm)[:, None] * drm[wrt])
            d = np.stack([d_ec, d_es], axis=1)  # (nn, 2, 3)
            partials["e_proj", wrt] = np.einsum("kc,ncj->nkj", self._dirs, d).ravel()


class ApsisPolygonComp(om.ExplicitComponent):
    """Perigee and apogee radii of a near-circular orbit through :class:`EccentricityPolygonComp`:
    ``r_poly`` = a (1 + e_proj[k]/c) for every k, then a (1 − e_proj[k]/c), c = cos(π/sides).

    With all of them in [R − tol, R + tol], r_a = a (1 + e) ≤ R + tol and r_p = a (1 − e) ≥ R − tol
    (the polygon's circumscribed radius max|e_proj|/c bounds e), which for a circular target
    r_p = r_a = R ± tol is the whole constraint set; smooth where r_p, r_a have e's cone at e = 0.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, default=1, desc="number of nodes")
        declare_sides(self.options, desc="sides of the polygon of the EccentricityPolygonComp it follows")

    def setup(self):
        nn, k = self.options["num_nodes"], self.options["sides"] // 2
        self._c = inscribed_factor(self.options["sides"])
        self.add_input("a", val=7.0e6, shape=(nn,), units="m", desc="semi-major axis")
        self.add_input("e_proj", shape=(nn, k), units=None, desc="EccentricityPolygonComp projections")
        self.add_output("r_poly", shape=(nn, 2 * k), units="m",
                        desc="polygon over-estimates of r_a, then under-estimates of r_p")
        self.declare_partials("r_poly", "a", rows=np.arange(2 * k * nn), cols=np.repeat(np.arange(nn), 2 * k))
        node, j = np.divmod(np.arange(2 * k * nn), 2 * k)
        self.declare_partials("r_poly", "e_proj", rows=np.arange(2 * k * nn), cols=node * k + j % k)

    def compute(self, inputs, outputs):
        a, p = inputs["a"][:, None], inputs["e_proj"] / self._c
        outputs["r_poly"] = np.concatenate([a * (1.0 + p), a * (1.0 - p)], axis=1)

    def compute_partials(self, inputs, partials):
        a, p = inputs["a"][:, None], inputs["e_proj"] / self._c
        partials["r_poly", "a"] = np.concatenate([1.0 + p, 1.0 - p], axis=1).ravel()
        one = np.ones_like(p)
        partials["r_poly", "e_proj"] = np.concatenate([a * one, -a * one], axis=1).ravel() / self._c


class FlightPathSineComp(om.ExplicitComponent):
    """sin of the inertial flight-path angle, ``sin_fpa = r·v / (|r| |v|)`` per node: < 0 before a
    periapsis, > 0 after it, smooth wherever r, v ≠ 0 (unlike ``ta`` near e = 0 or its wrap at 0)."""

    def initialize(self):
        self.options.declare("num_nodes", types=int, default=1, desc="number of nodes")

    def setup(self):
        nn = self.options["num_nodes"]
        self.add_input("r", val=np.tile([7.0e6, 0.0, 0.0], (nn, 1)), shape=(nn, 3), units="m", desc="ECI position")
        self.add_input("v", val=np.tile([0.0, 7.5e3, 0.0], (nn, 1)), shape=(nn, 3), units="m/s",
                       desc="ECI inertial velocity")
        self.add_output("sin_fpa", shape=(nn,), units=None, desc="sin of the inertial flight-path angle")
        rows, cols = np.repeat(np.arange(nn), 3), np.arange(3 * nn)
        for wrt in ("r", "v"):
            self.declare_partials("sin_fpa", wrt, rows=rows, cols=cols)

    def compute(self, inputs, outputs):
        r, v = inputs["r"], inputs["v"]
        outputs["sin_fpa"] = np.einsum("ni,ni->n", r, v) / (_norm(r) * _norm(v))

    def compute_partials(self, inputs, partials):
        r, v = inputs["r"], inputs["v"]
        rn, vn = _norm(r)[:, None], _norm(v)[:, None]
        s = np.einsum("ni,ni->n", r, v)[:, None] / (rn * vn)
        partials["sin_fpa", "r"] = (v / (rn * vn) - s * r / rn ** 2).ravel()
        partials["sin_fpa", "v"] = (r / (rn * vn) - s * v / vn ** 2).ravel()
