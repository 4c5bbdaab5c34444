"""Shared geometry of the per-node components: cross-product matrices, and the inscribed
regular polygons that replace a disc limit |x| ≤ ρ by linear bounds on projections of x
(:class:`~lvmdo.orbits.components.EccentricityPolygonComp`,
:class:`~lvmdo.trajectory.path_terms.AlphaPolygonComp`)."""
import numpy as np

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
