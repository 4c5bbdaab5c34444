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
  near-circular targets constrain ``r_p``/``r_a`` (or energy and ``e_vec``/e^2); never
  ``argp``/``ta``.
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

__all__ = ["OrbitElementsComp"]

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


def _skew(x):
    """Cross-product matrices [x]_x, shape (n, 3, 3), with [x]_x y = x cross y."""
    z = np.zeros_like(x[:, 0])
    return np.stack(
        [
            np.stack([z, -x[:, 2], x[:, 1]], -1),
            np.stack([x[:, 2], z, -x[:, 0]], -1),
            np.stack([-x[:, 1], x[:, 0], z], -1),
        ],
        -2,
    )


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
        dh = {"r": -_skew(v), "v": _skew(r)}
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


class EccentricitySquaredComp(om.ExplicitComponent):
    """e² = e_vec · e_vec: a near-circular target's shape limit e ≤ e_max (Eq 4.102) as
    e² ≤ e_max², smooth at e = 0 where e = |e_vec| has no derivative (the thesis's "numerical
    difficulties" of zero eccentricity, Sec 4.3.5)."""

    def initialize(self):
        self.options.declare("num_nodes", types=int, default=1, desc="number of nodes")

    def setup(self):
        nn = self.options["num_nodes"]
        self.add_input("e_vec", shape=(nn, 3), units=None, desc="eccentricity vector")
        self.add_output("e_sq", shape=(nn,), units=None, desc="squared eccentricity")
        self.declare_partials("e_sq", "e_vec", rows=np.repeat(np.arange(nn), 3), cols=np.arange(3 * nn))

    def compute(self, inputs, outputs):
        outputs["e_sq"] = np.einsum("ni,ni->n", inputs["e_vec"], inputs["e_vec"])

    def compute_partials(self, inputs, partials):
        partials["e_sq", "e_vec"] = 2.0 * inputs["e_vec"].ravel()
