"""Shared numeric helpers of lvmdo (numpy and scipy only, no OpenMDAO).

* Sparsity patterns for per-node partials between (nn,) and (nn, 3) variables (below).
* Geometry of the per-node components: cross-product matrices and the inscribed regular
  polygons that replace a disc limit by linear bounds (:func:`skew`, :func:`polygon_directions`).
* :class:`PiecewiseCubic`: a complex-step safe C1 piecewise cubic (the thrust, C_D(Mach) and
  NRLMSISE-00 tables).

Sparsity patterns for per-node partials between (nn,) and (nn, 3) variables.

OpenMDAO flattens an (nn, 3) variable row-major, so component ``a`` of node ``i``
sits at flat index ``3*i + a``. The value arrays that go with each pattern are
laid out in the same order:

- :func:`vec_to_scalar`: (nn,) output wrt (nn, 3) input; values shaped (nn, 3).
- :func:`scalar_to_vec`: (nn, 3) output wrt (nn,) input; values shaped (nn, 3).
- :func:`vec_diag`: (nn, 3) wrt (nn, 3), element-wise; values shaped (nn, 3).
- :func:`vec_block`: (nn, 3) wrt (nn, 3), a dense 3x3 block per node;
  values shaped (nn, 3, 3) with ``[i, a, b] = d out[i, a] / d in[i, b]``.

All values are passed to OpenMDAO as ``values.ravel()``.
"""
from __future__ import annotations

import numpy as np


def vec_to_scalar(nn):
    """rows, cols of d(out[i]) / d(in[i, a])."""
    return np.repeat(np.arange(nn), 3), np.arange(3 * nn)


def scalar_to_vec(nn):
    """rows, cols of d(out[i, a]) / d(in[i])."""
    return np.arange(3 * nn), np.repeat(np.arange(nn), 3)


def vec_diag(nn):
    """rows, cols of d(out[i, a]) / d(in[i, a])."""
    ar = np.arange(3 * nn)
    return ar, ar


def vec_block(nn):
    """rows, cols of d(out[i, a]) / d(in[i, b]) for all a, b."""
    rows = np.repeat(np.arange(3 * nn), 3)
    cols = np.tile(np.arange(3), 3 * nn) + 3 * np.repeat(np.arange(nn), 9)
    return rows, cols


# --- geometry: Shared geometry of the per-node components: cross-product matrices, and the inscribed
# regular polygons that replace a disc limit |x| ≤ ρ by linear bounds on projections of x
# (:class:`~lvmdo.orbits.components.EccentricityPolygonComp`,
# :class:`~lvmdo.ode.path_terms.AlphaPolygonComp`).


#: sides of the inscribed polygons (an octagon keeps cos(π/8) = 92 % of the disc's radius)
POLYGON_SIDES = 8


def skew(x):
    """Cross-product matrices [x]ₓ, shape (n, 3, 3), with [x]ₓ y = x × y."""
    z = np.zeros_like(x[:, 0])
    return np.stack([np.stack([z, -x[:, 2], x[:, 1]], -1),
                     np.stack([x[:, 2], z, -x[:, 0]], -1),
                     np.stack([-x[:, 1], x[:, 0], z], -1)], -2)


def polygon_directions(sides: int) -> np.ndarray:
    """(sides/2, 2) unit directions kπ/(sides/2): bounding the projections of a 2-vector on them
    by ± b confines it to the regular ``sides``-gon of apothem b."""
    k = sides // 2
    phi = np.pi * np.arange(k) / k
    return np.stack([np.cos(phi), np.sin(phi)], axis=1)


def inscribed_factor(sides: int) -> float:
    """Apothem / circumradius of a regular ``sides``-gon: the bound on the projections is the
    disc's radius times this for the polygon to lie inside the disc."""
    return float(np.cos(np.pi / sides))


def check_even(name, value):
    """OpenMDAO option check: the number of polygon sides must be even."""
    if value % 2:
        raise ValueError(f"{name} must be even, got {value}")


def declare_sides(options, desc="sides of the inscribed polygon (even)"):
    options.declare("sides", types=int, default=POLYGON_SIDES, lower=4, check_valid=check_even, desc=desc)


def blocks_of_3(nn: int, k: int):
    """rows, cols of d(out[i, j]) / d(in[i, a]) for an (nn, k) output and an (nn, 3) input; values
    shaped (nn, k, 3)."""
    rows = np.repeat(np.arange(nn * k), 3)
    cols = (3 * np.repeat(np.arange(nn), k)[:, None] + np.arange(3)[None, :]).ravel()
    return rows, cols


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
        # deferred: scipy.interpolate (25 ms) only where a table is built, not on the `lvmdo staging` path
        from scipy.interpolate import PchipInterpolator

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
        from scipy.interpolate import PPoly  # deferred: as in pchip

        p = PPoly(self.coef, self.x, extrapolate=False)
        a = self.x[0] if a is None else max(a, self.x[0])
        b = self.x[-1] if b is None else min(b, self.x[-1])
        return float(p.integrate(a, b)) if b > a else 0.0
