"""Geodesy on the WGS-84 ellipsoid (thesis App. B.1.4, B.2.3; Table 4.1).

All angles are in radians, lengths in metres.  Functions are vectorised with numpy
broadcasting.

Conventions
-----------
* ``delta`` : geocentric latitude (angle of the position vector above the equator).
* ``phi``   : geodetic latitude (angle of the ellipsoid normal above the equator).
* ``lon``   : longitude (identical for geocentric and geodetic coordinates, App. B.1.4).
* ``h``     : geodetic altitude, measured along the ellipsoid normal.

The ellipsoid is defined by ``R_EQUATOR`` and ``ECC_EARTH`` from :mod:`lvmdo.constants`;
the semi-minor axis is derived from them, ``b = a sqrt(1 - e^2)`` (6356752.314 m), which
agrees with the rounded ``R_POLAR`` of Table 4.1 to 0.02 m.
"""
from __future__ import annotations

import numpy as np
from geographiclib.geodesic import Geodesic

from lvmdo.constants import ECC_EARTH, R_EQUATOR

__all__ = [
    "E2",
    "B_POLAR",
    "geocentric_to_geodetic_lat",
    "geodetic_to_geocentric_lat",
    "ellipsoid_radius",
    "geodetic_to_ecef",
    "ecef_to_geodetic",
    "geodetic_altitude",
    "geodetic_height",
    "ground_distance",
    "downrange",
]

#: First eccentricity squared of the WGS-84 ellipsoid.
E2 = ECC_EARTH**2
#: Semi-minor (polar) axis derived from a and e (m).
B_POLAR = R_EQUATOR * np.sqrt(1.0 - E2)


def geocentric_to_geodetic_lat(delta):
    """Geodetic latitude of the surface point at geocentric latitude ``delta``.

    Eq. (B.32): ``tan(phi) = tan(delta) / (1 - e^2)``, written with ``arctan2`` so that it
    holds at the poles.  Valid for points *on the ellipsoid surface* only; for points above
    it use :func:`ecef_to_geodetic`.
    """
    delta = np.asarray(delta, dtype=float)
    return np.arctan2(np.sin(delta), (1.0 - E2) * np.cos(delta))


def geodetic_to_geocentric_lat(phi):
    """Geocentric latitude of the surface point at geodetic latitude ``phi`` (inverse of B.32).

    This is the conversion of the thesis listing App. C.3:
    ``phi0 = atan2((1 - e^2) sin(delta0), cos(delta0))``.
    """
    phi = np.asarray(phi, dtype=float)
    return np.arctan2((1.0 - E2) * np.sin(phi), np.cos(phi))


def ellipsoid_radius(delta):
    """Geocentric radius of the ellipsoid surface at geocentric latitude ``delta`` (Eq. B.33).

    ``R = R_e sqrt(1 - e^2) / sqrt(1 - e^2 cos^2(delta))``.
    """
    delta = np.asarray(delta, dtype=float)
    return R_EQUATOR * np.sqrt(1.0 - E2) / np.sqrt(1.0 - E2 * np.cos(delta) ** 2)


def geodetic_to_ecef(phi, lon, h=0.0):
    """ECEF position (..., 3) of geodetic coordinates (phi, lon, h).

    Standard closed form with the prime-vertical radius ``N = a / sqrt(1 - e^2 sin^2 phi)``.
    """
    phi, lon, h = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (phi, lon, h)))
    sphi = np.sin(phi)
    cphi = np.cos(phi)
    n = R_EQUATOR / np.sqrt(1.0 - E2 * sphi**2)
    x = (n + h) * cphi * np.cos(lon)
    y = (n + h) * cphi * np.sin(lon)
    z = (n * (1.0 - E2) + h) * sphi
    return np.stack([x, y, z], axis=-1)


def ecef_to_geodetic(r, tol=1e-13, max_iter=10):
    """Geodetic (phi, lon, h) of ECEF positions ``r`` (..., 3).

    Bowring's iteration on the parametric (reduced) latitude; it converges to machine
    precision in 2-3 iterations for any point outside ~1 km from the centre of the Earth
    (sub-millimetre already after one).  The altitude uses the form
    ``h = p cos(phi) + z sin(phi) - a sqrt(1 - e^2 sin^2 phi)``, well conditioned at all
    latitudes including the poles.

    Returns
    -------
    phi, lon, h : arrays of shape ``r.shape[:-1]``
    """
    r = np.asarray(r, dtype=float)
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    a = R_EQUATOR
    b = B_POLAR
    ep2 = (a * a - b * b) / (b * b)  # second eccentricity squared
    p = np.hypot(x, y)
    lon = np.arctan2(y, x)
    beta = np.arctan2(a * z, b * p)
    phi = np.arctan2(z + ep2 * b * np.sin(beta) ** 3, p - E2 * a * np.cos(beta) ** 3)
    for _ in range(max_iter):
        beta = np.arctan2(b * np.sin(phi), a * np.cos(phi))
        phi_new = np.arctan2(z + ep2 * b * np.sin(beta) ** 3, p - E2 * a * np.cos(beta) ** 3)
        done = np.all(np.abs(phi_new - phi) < tol)
        phi = phi_new
        if done:
            break
    sphi = np.sin(phi)
    h = p * np.cos(phi) + z * sphi - a * np.sqrt(1.0 - E2 * sphi**2)
    return phi, lon, h


def geodetic_altitude(r):
    """Geodetic altitude (m) of ECEF (or ECI: it is rotation-invariant about z) positions."""
    return ecef_to_geodetic(r)[2]


def geodetic_height(r, jac=True):
    """(h, dh/dr): height above the WGS-84 ellipsoid of positions ``r`` (n, 3) and its gradient.

    h depends on z and p = sqrt(x² + y²) only, so ECI and ECEF positions give the same value.
    The foot-point latitude φ comes from Bowring's iteration (as :func:`ecef_to_geodetic`); then
    h = p cos φ + z sin φ − a sqrt(1 − e² sin² φ), which is stationary in φ at the foot point,
    so its gradient is the ellipsoid's outward unit normal there,
    dh/dr = (cos φ x/p, cos φ y/p, sin φ). φ is computed from the real part (complex-step safe:
    the stationarity makes the first-order derivative exact).
    """
    r = np.asarray(r)
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    # Bowring's estimate and one iteration on the real part (what ecef_to_geodetic converges to,
    # < 1e-15 rad within 1000 km of the surface), without its convergence loop: this is called
    # at every step of the guess and the re-simulation
    a, b = R_EQUATOR, B_POLAR
    ep2 = (a * a - b * b) / (b * b)
    pr, zr = np.hypot(np.real(x), np.real(y)), np.real(z)
    beta = np.arctan2(a * zr, b * pr)
    for _ in range(2):
        phi = np.arctan2(zr + ep2 * b * np.sin(beta) ** 3, pr - E2 * a * np.cos(beta) ** 3)
        beta = np.arctan2(b * np.sin(phi), a * np.cos(phi))
    p = np.sqrt(x * x + y * y)
    sphi, cphi = np.sin(phi), np.cos(phi)
    h = p * cphi + z * sphi - R_EQUATOR * np.sqrt(1.0 - E2 * sphi**2)
    if not jac:
        return h, None
    safe = np.where(np.real(p) > 0.0, p, 1.0)
    grad = np.stack([cphi * x / safe, cphi * y / safe, sphi + 0.0 * z], axis=-1)
    return h, grad


def ground_distance(lat1, lon1, lat2, lon2):
    """Geodesic distance (m) and initial azimuth (rad) on the WGS-84 ellipsoid.

    Uses ``geographiclib.geodesic.Geodesic.WGS84.Inverse`` (Karney's algorithm; it replaces
    the Vincenty formulas of App. B.2.3 / Matlab ``distance``).  Latitudes are *geodetic*.
    Inputs broadcast; returns ``(s12, azi1)`` arrays.
    """
    lat1, lon1, lat2, lon2 = np.broadcast_arrays(
        *(np.degrees(np.asarray(v, dtype=float)) for v in (lat1, lon1, lat2, lon2))
    )
    s12 = np.empty(lat1.shape)
    azi1 = np.empty(lat1.shape)
    geod = Geodesic.WGS84
    for idx in np.ndindex(lat1.shape):
        sol = geod.Inverse(lat1[idx], lon1[idx], lat2[idx], lon2[idx])
        s12[idx] = sol["s12"]
        azi1[idx] = np.radians(sol["azi1"])
    return s12, azi1


def downrange(lat, lon, lat0=None, lon0=None):
    """Downrange (m): geodesic distance from the launch point to each (lat, lon).

    As in the thesis listing App. C.3 (``distance(lat(1), long(1), lat, long, ellipsoid)``)
    the reference point defaults to the first sample.  Geodetic latitudes, radians.
    """
    lat = np.atleast_1d(np.asarray(lat, dtype=float))
    lon = np.atleast_1d(np.asarray(lon, dtype=float))
    if lat0 is None:
        lat0 = lat.flat[0]
    if lon0 is None:
        lon0 = lon.flat[0]
    return ground_distance(lat0, lon0, lat, lon)[0]
