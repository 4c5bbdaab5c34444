"""Classical orbital elements <-> ECI state vectors (thesis App. A.1-A.2, B.2.4, C.1.4).

Vectorised numpy over leading axes (``r``, ``v`` have shape ``(..., 3)``).  SI units,
angles in radians.  Angles ``raan``, ``argp``, ``ta`` are returned in ``[0, 2 pi)``,
``inc`` in ``[0, pi]``.

Angle formulas (all ``arctan2``, no ``arccos`` quadrant fixes as in C.1.4)::

    h = r x v,  n = k x h = (-h_y, h_x, 0)
    inc  = atan2(|n|, h_z)
    raan = atan2(h_x, -h_y)
    argp = atan2(|h| e_z, n . e)                 (angle node -> perigee)
    ta   = atan2(|h| (r . v), |h|^2 - mu |r|)    (angle perigee -> r; = atan2(e sin ta, e cos ta)
                                                   scaled by mu |r| > 0)

Conventions for undefined angles (Table A.1)
-------------------------------------------
* equatorial (``sin i < tol_i``): the node is undefined; ``raan = 0`` and the line of
  nodes is taken along the ECI X axis, so ``argp`` becomes the *longitude of periapsis*
  measured from X in the direction of motion;
* circular (``e < tol_e``): ``argp = 0`` and ``ta`` is the *argument of latitude* u (angle
  node -> r in the direction of motion);
* circular and equatorial: ``raan = argp = 0`` and ``ta`` is the *true longitude* (angle
  X -> r in the direction of motion).

With these conventions :func:`elements_to_rv` reproduces ``(r, v)`` in every case.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from lvmdo.constants import MU_EARTH, R_EQUATOR

__all__ = [
    "OrbitalElements",
    "rv_to_elements",
    "elements_to_rv",
    "perifocal_to_eci_matrix",
    "apsides",
    "apsis_altitudes",
    "semi_latus_rectum",
    "vis_viva_speed",
    "circular_velocity",
    "orbital_period",
    "specific_energy",
    "flight_path_angle",
    "time_since_periapsis",
    "TOL_E",
    "TOL_I",
]

TWO_PI = 2.0 * np.pi
#: Eccentricity below which an orbit is treated as circular by :func:`rv_to_elements`.
TOL_E = 1e-11
#: |sin i| below which an orbit is treated as equatorial by :func:`rv_to_elements`.
TOL_I = 1e-11


class OrbitalElements(NamedTuple):
    """Classical elements (App. A.1) plus the vectors they come from."""

    a: np.ndarray  #: semi-major axis (m); negative for hyperbolic orbits
    e: np.ndarray  #: eccentricity
    inc: np.ndarray  #: inclination (rad), [0, pi]
    raan: np.ndarray  #: right ascension of the ascending node (rad), [0, 2pi)
    argp: np.ndarray  #: argument of perigee (rad), [0, 2pi)
    ta: np.ndarray  #: true anomaly theta* (rad), [0, 2pi)
    p: np.ndarray  #: semi-latus rectum h^2/mu (m)
    energy: np.ndarray  #: specific orbital energy (m^2/s^2)
    h_vec: np.ndarray  #: specific angular momentum vector (m^2/s)
    e_vec: np.ndarray  #: eccentricity vector (Eq. B.52)


def _angle_in_plane(ref, x, hhat):
    """Angle from ``ref`` to ``x`` about ``hhat`` (positive in the direction of motion)."""
    s = np.einsum("...i,...i->...", hhat, np.cross(ref, x))
    c = np.einsum("...i,...i->...", ref, x)
    return np.arctan2(s, c)


def rv_to_elements(r, v, mu=MU_EARTH, tol_e=TOL_E, tol_i=TOL_I) -> OrbitalElements:
    """ECI position/velocity -> classical elements (Eqs. B.49-B.60, robust form).

    See the module docstring for formulas and the conventions at ``e = 0`` / ``i = 0``.
    Parabolic orbits (energy = 0) give ``a = inf``.
    """
    r = np.asarray(r, dtype=float)
    v = np.asarray(v, dtype=float)
    rm = np.linalg.norm(r, axis=-1)
    v2 = np.einsum("...i,...i->...", v, v)
    rv = np.einsum("...i,...i->...", r, v)
    h = np.cross(r, v)
    hm = np.linalg.norm(h, axis=-1)
    hhat = h / hm[..., None]
    e_vec = ((v2 - mu / rm)[..., None] * r - rv[..., None] * v) / mu
    e = np.linalg.norm(e_vec, axis=-1)
    energy = 0.5 * v2 - mu / rm
    with np.errstate(divide="ignore"):
        a = -mu / (2.0 * energy)
    p = hm**2 / mu

    n = np.stack([-h[..., 1], h[..., 0], np.zeros_like(hm)], -1)
    nm = np.linalg.norm(n, axis=-1)
    inc = np.arctan2(nm, h[..., 2])
    equatorial = nm < tol_i * hm
    circular = e < tol_e

    x_axis = np.broadcast_to(np.array([1.0, 0.0, 0.0]), n.shape)
    with np.errstate(invalid="ignore", divide="ignore"):
        nhat = np.where(equatorial[..., None], x_axis, n / np.where(nm > 0, nm, 1.0)[..., None])
    raan = np.where(equatorial, 0.0, np.arctan2(h[..., 0], -h[..., 1]))

    # generic formulas (exact where defined)
    argp_gen = np.arctan2(hm * e_vec[..., 2], np.einsum("...i,...i->...", n, e_vec))
    ta_gen = np.arctan2(hm * rv, hm**2 - mu * rm)
    # fall-backs
    argp_eq = _angle_in_plane(nhat, e_vec, hhat)
    u = _angle_in_plane(nhat, r, hhat)  # argument of latitude / true longitude
    argp = np.where(circular, 0.0, np.where(equatorial, argp_eq, argp_gen))
    ta = np.where(circular, u, ta_gen)
    return OrbitalElements(
        a=a, e=e, inc=inc, raan=np.mod(raan, TWO_PI), argp=np.mod(argp, TWO_PI),
        ta=np.mod(ta, TWO_PI), p=p, energy=energy, h_vec=h, e_vec=e_vec,
    )


def perifocal_to_eci_matrix(inc, raan, argp):
    """``R_oe2i = R3(-raan) R1(-inc) R3(-argp)`` (Eqs. B.37, B.40-B.48), shape (..., 3, 3)."""
    inc, raan, argp = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (inc, raan, argp)))
    cO, sO = np.cos(raan), np.sin(raan)
    ci, si = np.cos(inc), np.sin(inc)
    cw, sw = np.cos(argp), np.sin(argp)
    return np.stack(
        [
            np.stack([cO * cw - sO * ci * sw, -cO * sw - sO * ci * cw, sO * si], -1),
            np.stack([sO * cw + cO * ci * sw, -sO * sw + cO * ci * cw, -cO * si], -1),
            np.stack([si * sw, si * cw, ci], -1),
        ],
        -2,
    )


def elements_to_rv(a, e, inc, raan, argp, ta, mu=MU_EARTH):
    """Classical elements -> ECI ``(r, v)`` (Eqs. B.38-B.39, App. C.1.4).

    ``p = a (1 - e^2)`` (for a parabola pass ``a = inf`` is not supported; use e < 1 or e > 1
    with a < 0).  Returns arrays of shape ``broadcast(...) + (3,)``.
    """
    a, e, inc, raan, argp, ta = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (a, e, inc, raan, argp, ta))
    )
    p = a * (1.0 - e * e)
    rm = p / (1.0 + e * np.cos(ta))
    m = perifocal_to_eci_matrix(inc, raan, argp)
    z = np.zeros_like(rm)
    r_pf = rm[..., None] * np.stack([np.cos(ta), np.sin(ta), z], -1)
    v_pf = np.sqrt(mu / p)[..., None] * np.stack([-np.sin(ta), e + np.cos(ta), z], -1)
    r = np.einsum("...ij,...j->...i", m, r_pf)
    v = np.einsum("...ij,...j->...i", m, v_pf)
    return r, v


def apsides(a, e):
    """Periapsis and apoapsis radii ``(r_p, r_a) = (a (1-e), a (1+e))`` (Eqs. A.3-A.4).

    For hyperbolic orbits ``r_a`` is negative (no apoapsis).
    """
    a, e = np.asarray(a, dtype=float), np.asarray(e, dtype=float)
    return a * (1.0 - e), a * (1.0 + e)


def apsis_altitudes(a, e, r_ref=R_EQUATOR):
    """Perigee and apogee altitudes above a sphere of radius ``r_ref`` (default R_e)."""
    rp, ra = apsides(a, e)
    return rp - r_ref, ra - r_ref


def semi_latus_rectum(a, e):
    """``p = a (1 - e^2)`` (m)."""
    return np.asarray(a, dtype=float) * (1.0 - np.asarray(e, dtype=float) ** 2)


def vis_viva_speed(r, a, mu=MU_EARTH):
    """Orbital speed at radius ``r`` on an orbit of semi-major axis ``a`` (Eq. A.10)."""
    return np.sqrt(mu * (2.0 / np.asarray(r, dtype=float) - 1.0 / np.asarray(a, dtype=float)))


def circular_velocity(r, mu=MU_EARTH):
    """Circular orbit speed ``sqrt(mu / r)`` (Eq. A.11)."""
    return np.sqrt(mu / np.asarray(r, dtype=float))


def orbital_period(a, mu=MU_EARTH):
    """Orbital period ``2 pi a^{3/2} / sqrt(mu)`` (Eq. A.12), elliptical orbits."""
    return TWO_PI * np.asarray(a, dtype=float) ** 1.5 / np.sqrt(mu)


def specific_energy(r, v, mu=MU_EARTH):
    """Specific orbital energy ``v^2/2 - mu/r`` (m^2/s^2).

    ``r`` and ``v`` may be vectors (..., 3) or magnitudes (...).
    """
    r = np.asarray(r, dtype=float)
    v = np.asarray(v, dtype=float)
    if r.ndim >= 1 and r.shape[-1] == 3 and v.shape == r.shape:
        rm = np.linalg.norm(r, axis=-1)
        v2 = np.einsum("...i,...i->...", v, v)
    else:
        rm, v2 = r, v * v
    return 0.5 * v2 - mu / rm


def flight_path_angle(e, ta):
    """Flight-path angle from the elements, Eq. (A.9): ``atan(e sin ta / (1 + e cos ta))``."""
    e, ta = np.asarray(e, dtype=float), np.asarray(ta, dtype=float)
    return np.arctan2(e * np.sin(ta), 1.0 + e * np.cos(ta))


def time_since_periapsis(a, e, ta, mu=MU_EARTH):
    """Time from periapsis to true anomaly ``ta`` on an ellipse (Eq. A.13), in [0, period).

    Written with the eccentric anomaly ``E = 2 atan(sqrt((1-e)/(1+e)) tan(ta/2))``, which is
    Eq. (A.13) (``sqrt(1-e^2) e sin ta / (1 + e cos ta) = e sin E``).
    """
    a, e, ta = (np.asarray(x, dtype=float) for x in (a, e, ta))
    ta = np.mod(ta, TWO_PI)
    big_e = 2.0 * np.arctan2(np.sqrt(1.0 - e) * np.sin(ta / 2.0), np.sqrt(1.0 + e) * np.cos(ta / 2.0))
    big_e = np.mod(big_e, TWO_PI)
    return np.sqrt(a**3 / mu) * (big_e - e * np.sin(big_e))
