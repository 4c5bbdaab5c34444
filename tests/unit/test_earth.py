"""Tests for lvmdo.earth (frames and geodesy), thesis App. B.1-B.2, Eqs. 4.59-4.60."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lvmdo.constants import DEG, ECC_EARTH, OMEGA_EARTH, R_EQUATOR, R_POLAR
from lvmdo.earth import (
    cart_to_spherical,
    ecef_spherical_to_eci,
    ecef_to_eci,
    ecef_to_geodetic,
    eci_to_ecef,
    eci_to_ecef_spherical,
    ellipsoid_radius,
    frames,
    geocentric_to_geodetic_lat,
    geodesy,
    geodetic_to_ecef,
    geodetic_to_geocentric_lat,
    ground_distance,
    launch_state,
    launch_theta_g0,
    local_horizon_basis,
    spherical_to_cart,
)

rng = np.random.default_rng(1234)


# ---------------------------------------------------------------- launch state (Eq 4.59-4.60)
def test_launch_state_geocentric_sphere_eq_4_59():
    # Eq. (4.59): r0 = 6378137 [cos 28.5, 0, sin 28.5]; Eq. (4.60): v0 = omega k x r0.
    r0, v0 = launch_state(28.5 * DEG, -80.6 * DEG, site_def="geocentric_sphere")
    expected = 6378137.0 * np.array([np.cos(28.5 * DEG), 0.0, np.sin(28.5 * DEG)])
    np.testing.assert_allclose(r0, expected, rtol=0, atol=1e-8)
    np.testing.assert_allclose(v0, OMEGA_EARTH * np.array([0.0, expected[0], 0.0]), atol=1e-12)


@pytest.mark.parametrize("site_def", ["geocentric_sphere", "geodetic_oblate"])
def test_launch_state_at_rest_relative_to_earth(site_def):
    # v_rel = v - omega x r must vanish at lift-off (Eq. 4.16 / 4.60), both site definitions.
    r0, v0 = launch_state(28.5 * DEG, -80.6 * DEG, site_def=site_def)
    assert np.linalg.norm(frames.relative_velocity(r0, v0)) < 1e-12
    # in the launch-aligned ECI the site is at inertial longitude 0
    assert abs(r0[1]) < 1e-9


def test_launch_state_geodetic_oblate_matches_listing_c3():
    # App. C.3: phi0 = atan2((1-e^2) sin(d0), cos(d0)); R0 = Re sqrt(1-e^2)/sqrt(1-e^2 cos^2 phi0)
    d0 = 28.5 * DEG
    phi0 = np.arctan2((1 - ECC_EARTH**2) * np.sin(d0), np.cos(d0))
    big_r0 = R_EQUATOR * np.sqrt(1 - ECC_EARTH**2) / np.sqrt(1 - ECC_EARTH**2 * np.cos(phi0) ** 2)
    expected = big_r0 * np.array([np.cos(phi0), 0.0, np.sin(phi0)])
    r0, _ = launch_state(d0, -80.6 * DEG, site_def="geodetic_oblate")
    np.testing.assert_allclose(r0, expected, rtol=0, atol=1e-6)  # micrometres
    # and the point is on the ellipsoid: geodetic altitude 0, geodetic latitude 28.5 deg
    phi, _, h = ecef_to_geodetic(r0)
    assert abs(h) < 1e-6 and abs(phi - d0) < 1e-13


def test_launch_state_vectorised_and_altitude():
    lat = np.array([0.0, 28.5, -45.0]) * DEG
    r0, v0 = launch_state(lat, 0.0, alt=100.0)
    np.testing.assert_allclose(np.linalg.norm(r0, axis=-1), R_EQUATOR + 100.0, rtol=1e-14)
    r1, _ = launch_state(lat, 0.0, alt=100.0, site_def="geodetic_oblate")
    np.testing.assert_allclose(geodesy.geodetic_altitude(r1), 100.0, atol=1e-6)
    with pytest.raises(ValueError):
        launch_state(0.0, site_def="flat")


# ---------------------------------------------------------------- ECI <-> ECEF
def test_eci_ecef_roundtrip_and_relative_velocity():
    r = rng.normal(size=(5, 3)) * 7e6
    v = rng.normal(size=(5, 3)) * 7e3
    t = rng.uniform(0, 5000, size=5)
    theta_g0 = launch_theta_g0(-80.6 * DEG)
    r_e, v_e = eci_to_ecef(r, v, t=t, theta_g0=theta_g0)
    # rotation preserves |r| and |v_rel| (Eq. B.17)
    np.testing.assert_allclose(np.linalg.norm(r_e, axis=-1), np.linalg.norm(r, axis=-1), rtol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(v_e, axis=-1),
                               np.linalg.norm(frames.relative_velocity(r, v), axis=-1), rtol=1e-13)
    r2, v2 = ecef_to_eci(r_e, v_e, t=t, theta_g0=theta_g0)
    np.testing.assert_allclose(r2, r, rtol=0, atol=1e-7)
    np.testing.assert_allclose(v2, v, rtol=0, atol=1e-10)


def test_ecef_longitude_eq_b27():
    # Eq. (B.27): lambda = lambda_i - (lambda_iG + omega t); with the launch-aligned ECI and
    # theta_g0 from launch_theta_g0 the pad is at geographic longitude -80.6 deg at t=0.
    r0, v0 = launch_state(28.5 * DEG, -80.6 * DEG)
    out = eci_to_ecef_spherical(r0, v0, t=0.0, theta_g0=launch_theta_g0(-80.6 * DEG))
    assert abs(out[1] - (-80.6 * DEG)) < 1e-14
    assert abs(out[3]) < 1e-9  # v_rel = 0 on the pad
    # an inertially fixed point drifts west by omega_e t (Eq. B.27, theta_g0 = 0)
    lam_later = eci_to_ecef_spherical(r0, v0, t=1000.0)[1]
    assert abs(lam_later - (-OMEGA_EARTH * 1000.0)) < 1e-14


def test_spherical_roundtrip_and_definitions():
    rm = rng.uniform(6.4e6, 4e7, 20)
    lon = rng.uniform(-np.pi, np.pi, 20)
    lat = rng.uniform(-1.5, 1.5, 20)
    sp = rng.uniform(10, 1e4, 20)
    az = rng.uniform(0, 2 * np.pi, 20)
    fpa = rng.uniform(-1.5, 1.5, 20)
    r, v = spherical_to_cart(rm, lon, lat, sp, az, fpa)
    back = cart_to_spherical(r, v)
    for got, exp in zip(back, (rm, lon, lat, sp, az, fpa)):
        np.testing.assert_allclose(got, exp, rtol=1e-12, atol=1e-10)
    # azimuth 90 deg, fpa 0 at the equator is due east (B.1.2)
    r, v = spherical_to_cart(R_EQUATOR, 0.0, 0.0, 1.0, 90 * DEG, 0.0)
    np.testing.assert_allclose(v, [0, 1, 0], atol=1e-15)
    up, east, north = local_horizon_basis(np.array([0.0, 0.0, 1.0]) * R_POLAR)
    np.testing.assert_allclose(up, [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(np.cross(east, north), up, atol=1e-15)


def test_ecef_spherical_matches_thesis_b24_b26():
    # Closed forms (B.24)-(B.26), evaluated where they are unambiguous (cos A, sin gamma > 0).
    r = np.array([5.0e6, 3.0e6, 2.5e6])
    v = np.array([-2.0e3, 6.5e3, 1.5e3]) + 0.5e3 * r / np.linalg.norm(r)
    rm, lam_i, dec, vi, a_i, g_i = cart_to_spherical(r, v)
    chi = np.arctan(np.tan(a_i) - OMEGA_EARTH * rm * np.cos(dec) / (vi * np.cos(g_i) * np.cos(a_i)))
    if np.sign(np.cos(a_i)) != np.sign(np.cos(chi)):
        chi += np.pi
    gam = np.arctan(np.tan(g_i) * np.cos(chi) / np.cos(a_i))
    vrel = vi * np.sin(g_i) / np.sin(gam)
    out = eci_to_ecef_spherical(r, v)
    assert abs(out[3] - vrel) < 1e-8 * vrel
    assert abs(np.mod(out[4] - chi, 2 * np.pi)) < 1e-12
    assert abs(out[5] - gam) < 1e-12
    r2, v2 = ecef_spherical_to_eci(*out)
    np.testing.assert_allclose(v2, v, atol=1e-9)


# ---------------------------------------------------------------- geodesy (B.2.3)
@settings(max_examples=60, deadline=None)
@given(st.floats(-np.pi / 2, np.pi / 2))
def test_geocentric_geodetic_latitude_roundtrip(phi):
    d = geodetic_to_geocentric_lat(phi)
    assert abs(geocentric_to_geodetic_lat(d) - phi) < 1e-14
    assert abs(d) <= abs(phi) + 1e-15  # geocentric latitude is closer to the equator


def test_ellipsoid_radius_b33():
    # Eq. (B.33) gives R_e at the equator and b at the poles (Table 4.1 R_p = 6356752.3 m).
    assert ellipsoid_radius(0.0) == pytest.approx(R_EQUATOR, abs=1e-9)
    assert ellipsoid_radius(np.pi / 2) == pytest.approx(R_POLAR, abs=0.05)
    # surface points from the closed-form geodetic -> ECEF have that radius
    phi = np.linspace(-1.5, 1.5, 11)
    r = geodetic_to_ecef(phi, 0.3, 0.0)
    d = np.arctan2(r[:, 2], np.hypot(r[:, 0], r[:, 1]))
    np.testing.assert_allclose(np.linalg.norm(r, axis=-1), ellipsoid_radius(d), rtol=0, atol=1e-8)
    np.testing.assert_allclose(d, geodetic_to_geocentric_lat(phi), atol=1e-15)


@settings(max_examples=60, deadline=None)
@given(st.floats(-np.pi / 2, np.pi / 2), st.floats(-np.pi, np.pi), st.floats(-5e3, 4e7))
def test_ecef_geodetic_roundtrip_mm(phi, lon, h):
    # ecef_to_geodetic must invert the closed form to better than 1 mm (brief), incl. poles.
    r = geodetic_to_ecef(phi, lon, h)
    phi2, lon2, h2 = ecef_to_geodetic(r)
    r2 = geodetic_to_ecef(phi2, lon2, h2)
    assert np.linalg.norm(r2 - r) < 1e-3
    assert abs(h2 - h) < 1e-3


def test_geodetic_altitude_on_ellipsoid_and_b34():
    # A point on the ellipsoid has h = 0.  For h > 0 the law of cosines in triangle OSP
    # (Fig. B.4) holds as r^2 = R^2 + h^2 + 2 R h cos(phi - delta0); the printed Eq. (B.34)
    # has the opposite sign on the 2Rh term (a typo: it would put P inside the Earth).
    d0 = 28.5 * DEG
    big_r = ellipsoid_radius(d0)
    p_surf = big_r * np.array([np.cos(d0), 0, np.sin(d0)])
    assert abs(geodesy.geodetic_altitude(p_surf)) < 1e-6
    phi, _, h = ecef_to_geodetic(geodetic_to_ecef(0.7, 1.0, 200e3))
    r = np.linalg.norm(geodetic_to_ecef(0.7, 1.0, 200e3))
    dlt = geodetic_to_geocentric_lat(phi)
    big_r = ellipsoid_radius(dlt)
    assert abs(r**2 - (big_r**2 + h**2 + 2 * big_r * h * np.cos(phi - dlt))) < 1e-12 * r**2


def test_ground_distance_geographiclib():
    # One degree of longitude on the equator of WGS-84: a * pi/180 = 111319.4908 m.
    s, az = ground_distance(0.0, 0.0, 0.0, 1.0 * DEG)
    assert float(s) == pytest.approx(R_EQUATOR * DEG, abs=1e-6)
    assert float(az) == pytest.approx(90 * DEG, abs=1e-12)
    dr = geodesy.downrange(np.array([28.5, 28.0, 27.0]) * DEG, np.array([-80.6, -79.0, -75.0]) * DEG)
    assert dr[0] == 0.0 and np.all(np.diff(dr) > 0)


def test_geodetic_height_against_closest_point_and_its_gradient():
    """h above the WGS-84 ellipsoid (Issue 10 item 5) vs an independent calculation: the closest
    point of the ellipsoid found by a bounded scalar minimisation over the parametric latitude
    (not Bowring's iteration), h = ± the distance to it; dh/dr is the unit normal there."""
    from scipy.optimize import minimize_scalar

    from lvmdo.earth.geodesy import B_POLAR, geodetic_height

    rng = np.random.default_rng(11)
    n = 30
    lat = rng.uniform(-1.5, 1.5, n)
    lon = rng.uniform(-np.pi, np.pi, n)
    rad = R_EQUATOR + rng.uniform(-2.2e4, 3.0e5, n)  # also inside the sphere, like the oblate pad
    r = rad[:, None] * np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)], 1)
    h, grad = geodetic_height(r)
    a, b = R_EQUATOR, B_POLAR
    for k in range(n):
        p, z = np.hypot(r[k, 0], r[k, 1]), r[k, 2]

        def dist2(beta):
            return (p - a * np.cos(beta)) ** 2 + (z - b * np.sin(beta)) ** 2

        beta0 = np.arctan2(a * z, b * p)
        res = minimize_scalar(dist2, bounds=(beta0 - 0.01, beta0 + 0.01), method="bounded",
                              options={"xatol": 1e-13})
        fp, fz = a * np.cos(res.x), b * np.sin(res.x)
        outside = (p / a) ** 2 + (z / b) ** 2 > 1.0
        assert h[k] == pytest.approx((1 if outside else -1) * np.sqrt(dist2(res.x)), abs=1e-4)  # m
        normal = np.array([fp / a**2, fz / b**2])  # the ellipsoid's outward normal at the foot point
        normal /= np.linalg.norm(normal)
        np.testing.assert_allclose([np.hypot(grad[k, 0], grad[k, 1]), grad[k, 2]], normal, atol=1e-7)
    np.testing.assert_allclose(np.linalg.norm(grad, axis=1), 1.0, rtol=1e-14)
    # complex step of each component (h is evaluated with the foot point of the real part)
    for j in range(3):
        dr = np.zeros((n, 3), complex)
        dr[:, j] = 1e-30j
        np.testing.assert_allclose(geodetic_height(r + dr, jac=False)[0].imag / 1e-30, grad[:, j], atol=1e-12)
    # the App C.3 pad (geodetic 28.5 deg on the ellipsoid): h = 0, while |r| - R_e = -4.84 km
    # (Eq B.33 at the geocentric latitude 28.339 deg)
    pad = geodesy.geodetic_to_ecef(np.radians(28.5), 0.0, 0.0)
    assert geodetic_height(pad[None])[0][0] == pytest.approx(0.0, abs=1e-6)
    delta = np.arcsin(pad[2] / np.linalg.norm(pad))
    assert np.linalg.norm(pad) - R_EQUATOR == pytest.approx(geodesy.ellipsoid_radius(delta) - R_EQUATOR, abs=1e-6)
    assert np.linalg.norm(pad) - R_EQUATOR == pytest.approx(-4837.4, abs=0.1)
