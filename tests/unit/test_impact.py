"""Impact points of separated stages (thesis Sec. 4.1.4.2.3, App. C.3.3)."""
import numpy as np
import pytest

from lvmdo.constants import DEG, MU_EARTH, OMEGA_EARTH, R_EQUATOR
from lvmdo.earth.frames import ecef_to_eci, launch_theta_g0
from lvmdo.earth.geodesy import geodetic_to_ecef
from lvmdo.post.impact import impact_point
from lvmdo.trajectory.dynamics import exponential_density


def kepler_sphere_impact(r0, v0, radius, mu=MU_EARTH):
    """Independent two-body solution: first descending crossing of |r| = radius."""
    h = np.cross(r0, v0)
    rn = np.linalg.norm(r0)
    e_vec = np.cross(v0, h) / mu - r0 / rn
    e = np.linalg.norm(e_vec)
    p = h @ h / mu
    a = p / (1 - e**2)
    nu0 = np.arctan2(np.cross(e_vec, r0) @ h / np.linalg.norm(h), e_vec @ r0)
    nu1 = 2 * np.pi - np.arccos((p / radius - 1) / e)  # descending branch

    def mean_anom(nu):
        ecc = 2 * np.arctan(np.sqrt((1 - e) / (1 + e)) * np.tan(nu / 2))
        return ecc - e * np.sin(ecc)

    nu0 = nu0 % (2 * np.pi)
    dm = (mean_anom(nu1) - mean_anom(nu0)) % (2 * np.pi)
    tof = dm / np.sqrt(mu / a**3)
    dnu = nu1 - nu0
    x_hat = r0 / rn
    y_hat = np.cross(h / np.linalg.norm(h), x_hat)
    return tof, radius * (np.cos(dnu) * x_hat + np.sin(dnu) * y_hat)


def test_vacuum_no_rotation_matches_kepler():
    # suborbital state at 120 km, 3 km/s, 20 deg flight path (a typical Z23 separation)
    r0 = np.array([R_EQUATOR + 120e3, 0.0, 0.0])
    g = 20 * DEG
    v0 = 3000.0 * np.array([np.sin(g), np.cos(g) * np.cos(30 * DEG), np.cos(g) * np.sin(30 * DEG)])
    imp = impact_point(r0, v0, mass=2486.0, omega=0.0, surface="sphere")
    tof, r_imp = kepler_sphere_impact(r0, v0, R_EQUATOR)
    assert imp.time_of_flight == pytest.approx(tof, abs=1e-3)
    assert np.linalg.norm(imp.r_eci - r_imp) < 1.0  # metres
    # energy conservation: impact speed from vis-viva
    v_imp = np.sqrt(v0 @ v0 + 2 * MU_EARTH * (1 / R_EQUATOR - 1 / np.linalg.norm(r0)))
    assert np.linalg.norm(imp.v_eci) == pytest.approx(v_imp, rel=1e-9)


def test_drop_from_rest_lands_below_site_geographic_longitude():
    # Kourou ELA1 geodetic 5.236 N, 52.775 W (thesis Sec. 4.3.2); released at rest relative
    # to the Earth 1 km above it, vacuum: Coriolis deflection (1/3) omega g t^3 cos(lat) ~ 0.7 m
    lat, lon = 5.236 * DEG, -52.775 * DEG
    th0 = float(launch_theta_g0(lon))
    r_ecef = geodetic_to_ecef(lat, lon, 1000.0)
    r0, v0 = ecef_to_eci(r_ecef, np.zeros(3), t=0.0, theta_g0=th0)
    imp = impact_point(r0, v0, mass=1000.0, launch_lat=lat, launch_lon=lon)
    assert imp.lat == pytest.approx(lat, abs=1e-6)  # 1e-6 rad = 6 m
    assert imp.lon == pytest.approx(lon, abs=1e-6)
    assert imp.downrange < 3.0
    t_fall = np.sqrt(2 * 1000.0 / 9.78)  # free fall, local g ~ 9.78 m/s^2 at the equator
    assert imp.time_of_flight == pytest.approx(t_fall, rel=5e-3)
    assert imp.speed_rel == pytest.approx(np.sqrt(2 * 9.78 * 1000.0), rel=5e-3)


def test_ellipsoid_vs_sphere_and_drag():
    # at 45 deg the ellipsoid is ~14 km below the R_e sphere: the ellipsoid impact is later
    lat, lon = 45 * DEG, 0.0
    r0, v0 = ecef_to_eci(geodetic_to_ecef(lat, lon, 80e3), np.array([0.0, 0.0, 1500.0]))
    a = impact_point(r0, v0, 8533.0, surface="ellipsoid", launch_lat=lat, launch_lon=lon)
    b = impact_point(r0, v0, 8533.0, surface="sphere", launch_lat=lat, launch_lon=lon)
    assert a.t > b.t and a.downrange > b.downrange
    # drag (thesis App. C.3.3 settings: rho0 = 1.225, H = 7200 m, C_D 0.5; P80 S = 7.07 m^2)
    rho = exponential_density(1.225, 7200.0)
    c = impact_point(r0, v0, 8533.0, cd=0.5, s_ref=7.07, density=rho, launch_lat=lat, launch_lon=lon)
    assert c.downrange < a.downrange and c.speed_rel < 0.5 * a.speed_rel


def test_mach_dependent_cd_and_errors():
    from lvmdo.aero.cd_table import load_cd_table
    from lvmdo.atmosphere.us76 import us76

    tab = load_cd_table("vega_stage1")
    r0 = np.array([R_EQUATOR + 60e3, 0.0, 0.0])
    v0 = np.array([300.0, 1700.0 + OMEGA_EARTH * r0[0], 0.0])  # P80 jettison ~53 km, 1.7 km/s
    imp = impact_point(r0, v0, 8533.0, cd=tab, s_ref=tab.s_ref,
                       density=lambda h: us76(np.array([h]))[0][0],
                       speed_of_sound=lambda h: us76(np.array([h]))[3][0])
    vac = impact_point(r0, v0, 8533.0)
    assert 0.0 < imp.lon < vac.lon  # drag shortens the (Earth-fixed) ground track
    assert imp.speed_rel < 400.0  # decelerated to near terminal speed
    with pytest.raises(ValueError):
        impact_point(np.array([R_EQUATOR - 10.0, 0, 0]), np.zeros(3), 1.0)


def test_descent_wind_acts_through_the_air_relative_velocity():
    """A wind w moves the air: the drag on a stage flying v in a wind w is the drag on one flying
    v − w in still air (Eq 4.15 reads v_rel = v − ω × r − w only); gravity is the same."""
    from lvmdo.post.impact import descent_derivative
    from lvmdo.trajectory.dynamics import exponential_density

    r = np.array([6.40e6, 0.5e6, 0.8e6])
    v = np.array([-300.0, 900.0, 150.0])
    w = np.array([3.0, -12.0, 5.0])
    rho = exponential_density(1.225, 7200.0)
    windy = descent_derivative(0.0, np.concatenate([r, v]), 2000.0, 0.5, 3.0, rho, wind=lambda rr: w)
    still = descent_derivative(0.0, np.concatenate([r, v - w]), 2000.0, 0.5, 3.0, rho)
    np.testing.assert_allclose(windy[3:], still[3:], rtol=1e-13)
    assert not np.allclose(windy[3:], descent_derivative(0.0, np.concatenate([r, v]), 2000.0, 0.5, 3.0, rho)[3:])
