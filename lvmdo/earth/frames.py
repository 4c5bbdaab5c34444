"""Reference frames and coordinate transformations (thesis App. B.1-B.2, App. C.1.1-C.1.2).

Everything is numpy, vectorised over leading axes: vectors have shape ``(..., 3)``,
scalars ``(...)``.  Angles are radians, lengths metres, speeds m/s.

Frames
------
* **ECI** ``OX_iY_iZ_i`` (B.1.1): Z along the spin axis.  By default the project uses the
  thesis's launch-aligned ECI (Section 4.2.3): the X axis passes through the launch
  meridian at lift-off, i.e. the inertial longitude of the launch site is 0 at ``t0``.
* **ECEF** ``OXYZ`` (B.1.3): rotates with the Earth at ``OMEGA_EARTH`` about Z.  The
  angle between them is the right ascension of the ECEF X axis,
  ``theta_g(t) = theta_g0 + omega_e (t - t0)`` (Eq. B.27 / B.31 with ``lambda_iG = theta_g0``).
  ``theta_g0 = 0`` gives longitudes *relative to the launch meridian* (the thesis's
  convention; add the site longitude afterwards); ``theta_g0 = launch_theta_g0(lon_site)``
  makes ECEF longitudes geographic (Greenwich) longitudes.
* **Local horizon** (vehicle-carried "ENU" of B.1.2, ordered as in the thesis
  ``x_L`` up, ``y_L`` east, ``z_L`` north): :func:`local_horizon_basis`, :func:`r_i2l`.

Spherical coordinates (Table B.2)
---------------------------------
``{r, lon, lat, v, azimuth, fpa}``: ``lat`` is geocentric latitude (declination)
``delta``; ``azimuth`` (A, or heading chi) is measured from north, positive toward east,
in ``[0, 2 pi)``; ``fpa`` (gamma) from the local horizontal, positive up, in
``[-pi/2, pi/2]``.  In the ECEF variant the velocity is the Earth-relative velocity
``v_rel = v - omega x r`` (Eq. B.17) resolved in the rotating frame.  The thesis's
closed forms (B.24)-(B.30) are equivalent; here the conversion goes through rectangular
coordinates, which has no quadrant ambiguity and no division by ``cos A`` or ``sin gamma``.
"""
from __future__ import annotations

import numpy as np

from lvmdo.constants import OMEGA_EARTH, R_EQUATOR
from lvmdo.earth.geodesy import geodetic_to_ecef

__all__ = [
    "rot1",
    "rot3",
    "omega_cross",
    "relative_velocity",
    "inertial_velocity",
    "earth_rotation_angle",
    "eci_to_ecef",
    "ecef_to_eci",
    "local_horizon_basis",
    "r_i2l",
    "cart_to_spherical",
    "spherical_to_cart",
    "eci_to_ecef_spherical",
    "ecef_spherical_to_eci",
    "launch_theta_g0",
    "launch_state",
    "SITE_DEFINITIONS",
]

#: Launch-site definitions accepted by :func:`launch_state`.
SITE_DEFINITIONS = ("geocentric_sphere", "geodetic_oblate")


def _vec(x):
    return np.asarray(x, dtype=float)


def rot3(angle):
    """Elementary frame rotation about the 3rd axis, ``R3(x)`` of App. C.1.4 (shape (...,3,3))."""
    angle = _vec(angle)
    c, s = np.cos(angle), np.sin(angle)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack(
        [np.stack([c, s, z], -1), np.stack([-s, c, z], -1), np.stack([z, z, o], -1)], -2
    )


def rot1(angle):
    """Elementary frame rotation about the 1st axis, ``R1(x)`` of App. C.1.4 (shape (...,3,3))."""
    angle = _vec(angle)
    c, s = np.cos(angle), np.sin(angle)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack(
        [np.stack([o, z, z], -1), np.stack([z, c, s], -1), np.stack([z, -s, c], -1)], -2
    )


def omega_cross(r, omega=OMEGA_EARTH):
    """``omega_e k x r`` (..., 3)."""
    r = _vec(r)
    return np.stack([-omega * r[..., 1], omega * r[..., 0], np.zeros_like(r[..., 0])], -1)


def relative_velocity(r, v, omega=OMEGA_EARTH):
    """Earth-relative velocity ``v - omega x r`` resolved in ECI axes (Eq. B.17)."""
    return _vec(v) - omega_cross(r, omega)


def inertial_velocity(r, v_rel, omega=OMEGA_EARTH):
    """Inertial velocity ``v_rel + omega x r`` (Eq. B.17), ECI axes."""
    return _vec(v_rel) + omega_cross(r, omega)


def earth_rotation_angle(t=0.0, t0=0.0, theta_g0=0.0, omega=OMEGA_EARTH):
    """Right ascension of the ECEF X axis at time ``t``: ``theta_g0 + omega (t - t0)``."""
    return theta_g0 + omega * (_vec(t) - t0)


def eci_to_ecef(r, v=None, t=0.0, t0=0.0, theta_g0=0.0, omega=OMEGA_EARTH):
    """Rotate ECI position (and velocity) into ECEF.

    ``r_ecef = R3(theta_g) r``; ``v_ecef = R3(theta_g) (v - omega x r)`` (Earth-relative
    velocity in ECEF axes).  Returns ``r_ecef`` or ``(r_ecef, v_ecef)``.
    """
    r = _vec(r)
    m = rot3(earth_rotation_angle(t, t0, theta_g0, omega))
    r_e = np.einsum("...ij,...j->...i", m, r)
    if v is None:
        return r_e
    v_e = np.einsum("...ij,...j->...i", m, relative_velocity(r, v, omega))
    return r_e, v_e


def ecef_to_eci(r_ecef, v_ecef=None, t=0.0, t0=0.0, theta_g0=0.0, omega=OMEGA_EARTH):
    """Inverse of :func:`eci_to_ecef` (``v_ecef`` is the Earth-relative velocity)."""
    r_ecef = _vec(r_ecef)
    m = np.swapaxes(rot3(earth_rotation_angle(t, t0, theta_g0, omega)), -1, -2)
    r = np.einsum("...ij,...j->...i", m, r_ecef)
    if v_ecef is None:
        return r
    v_rel = np.einsum("...ij,...j->...i", m, _vec(v_ecef))
    return r, inertial_velocity(r, v_rel, omega)


def r_i2l(lon, lat):
    """Matrix from the (ECI or ECEF) frame to the local horizon frame, Eq. (B.5).

    ``R_i2L = R2(-lat) R3(lon)``; rows are the up, east and north unit vectors.
    """
    lon, lat = np.broadcast_arrays(_vec(lon), _vec(lat))
    cl, sl, cd, sd = np.cos(lon), np.sin(lon), np.cos(lat), np.sin(lat)
    z = np.zeros_like(cl)
    return np.stack(
        [
            np.stack([cd * cl, cd * sl, sd], -1),
            np.stack([-sl, cl, z], -1),
            np.stack([-sd * cl, -sd * sl, cd], -1),
        ],
        -2,
    )


def local_horizon_basis(r):
    """Unit vectors ``(up, east, north)`` at position ``r`` (each (..., 3)).

    At the poles the east direction is the one of longitude ``atan2(y, x)`` (=0 for x=y=0).
    """
    r = _vec(r)
    lon = np.arctan2(r[..., 1], r[..., 0])
    lat = np.arctan2(r[..., 2], np.hypot(r[..., 0], r[..., 1]))
    m = r_i2l(lon, lat)
    return m[..., 0, :], m[..., 1, :], m[..., 2, :]


def cart_to_spherical(r, v):
    """Rectangular -> spherical coordinates in the same frame (Eqs. B.1-B.8).

    Returns ``(rmag, lon, lat, speed, azimuth, fpa)``; lon in (-pi, pi], lat geocentric,
    azimuth in [0, 2 pi) from north toward east, fpa in [-pi/2, pi/2].
    """
    r, v = _vec(r), _vec(v)
    rmag = np.linalg.norm(r, axis=-1)
    lon = np.arctan2(r[..., 1], r[..., 0])
    lat = np.arctan2(r[..., 2], np.hypot(r[..., 0], r[..., 1]))
    m = r_i2l(lon, lat)
    v_l = np.einsum("...ij,...j->...i", m, v)
    speed = np.linalg.norm(v, axis=-1)
    azimuth = np.mod(np.arctan2(v_l[..., 1], v_l[..., 2]), 2.0 * np.pi)
    fpa = np.arctan2(v_l[..., 0], np.hypot(v_l[..., 1], v_l[..., 2]))
    return rmag, lon, lat, speed, azimuth, fpa


def spherical_to_cart(rmag, lon, lat, speed, azimuth, fpa):
    """Spherical -> rectangular coordinates (Eqs. B.9-B.16). Returns ``(r, v)``."""
    rmag, lon, lat, speed, azimuth, fpa = np.broadcast_arrays(
        *(_vec(x) for x in (rmag, lon, lat, speed, azimuth, fpa))
    )
    cd = np.cos(lat)
    r = rmag[..., None] * np.stack([cd * np.cos(lon), cd * np.sin(lon), np.sin(lat)], -1)
    v_l = speed[..., None] * np.stack(
        [np.sin(fpa), np.cos(fpa) * np.sin(azimuth), np.cos(fpa) * np.cos(azimuth)], -1
    )
    m = r_i2l(lon, lat)
    v = np.einsum("...ji,...j->...i", m, v_l)  # R_L2i = R_i2L^T (Eq. B.15)
    return r, v


def eci_to_ecef_spherical(r, v, t=0.0, t0=0.0, theta_g0=0.0, omega=OMEGA_EARTH):
    """ECI rectangular ``(r, v)`` -> ECEF spherical ``{r, lon, lat, v_rel, chi, gamma}``.

    ``lon`` is the ECEF longitude (Eq. B.27), ``v_rel``/``chi``/``gamma`` the speed, heading
    and flight-path angle of the Earth-relative velocity (Eqs. B.24-B.26).
    """
    r_e, v_e = eci_to_ecef(r, v, t, t0, theta_g0, omega)
    return cart_to_spherical(r_e, v_e)


def ecef_spherical_to_eci(rmag, lon, lat, v_rel, chi, gamma, t=0.0, t0=0.0, theta_g0=0.0,
                          omega=OMEGA_EARTH):
    """ECEF spherical coordinates -> ECI rectangular ``(r, v)`` (inverse, Eqs. B.28-B.31)."""
    r_e, v_e = spherical_to_cart(rmag, lon, lat, v_rel, chi, gamma)
    return ecef_to_eci(r_e, v_e, t, t0, theta_g0, omega)


def launch_theta_g0(lon_site, inertial_lon0=0.0):
    """``theta_g0`` that puts a site of geographic longitude ``lon_site`` at inertial
    longitude ``inertial_lon0`` at ``t0`` (so ECEF longitudes become geographic)."""
    return inertial_lon0 - _vec(lon_site)


def launch_state(lat, lon=0.0, alt=0.0, site_def="geocentric_sphere", inertial_lon0=0.0,
                 omega=OMEGA_EARTH):
    """Inertial position and velocity of a vehicle at rest on the launch pad (Eqs. 4.59-4.60).

    Parameters
    ----------
    lat : latitude (rad).  *Geocentric* for ``'geocentric_sphere'``, *geodetic* for
        ``'geodetic_oblate'``.
    lon : geographic longitude (rad).  Only used when ``inertial_lon0 is None``; by default
        the launch meridian is at inertial longitude 0 (thesis Section 4.2.3).
    alt : height above the reference surface (m).
    site_def :
        * ``'geocentric_sphere'`` -- |r0| = R_e + alt on a sphere of radius R_EQUATOR,
          Eq. (4.59): ``r0 = R_e [cos lat, 0, sin lat]``.  This is the GPOPS-II Delta III
          launch site with which the thesis's 7530 kg / 924.1 s optimum is obtained.
        * ``'geodetic_oblate'`` -- the App. C.3 listing: geodetic latitude converted to
          geocentric, radius of the WGS-84 ellipsoid (Eq. B.33); ``alt`` is geodetic height.
    inertial_lon0 : inertial longitude of the site at lift-off (rad); ``None`` = ``lon``.

    Returns
    -------
    r0, v0 : (..., 3) arrays; ``v0 = omega k x r0`` so that the Earth-relative velocity is 0.
    """
    if site_def not in SITE_DEFINITIONS:
        raise ValueError(f"site_def must be one of {SITE_DEFINITIONS}, got {site_def!r}")
    lat, lon, alt = np.broadcast_arrays(_vec(lat), _vec(lon), _vec(alt))
    lam_i = lon if inertial_lon0 is None else np.full_like(lat, inertial_lon0)
    if site_def == "geocentric_sphere":
        rm = R_EQUATOR + alt
        cd = np.cos(lat)
        r0 = rm[..., None] * np.stack([cd * np.cos(lam_i), cd * np.sin(lam_i), np.sin(lat)], -1)
    else:
        r0 = geodetic_to_ecef(lat, lam_i, alt)
    return r0, omega_cross(r0, omega)
