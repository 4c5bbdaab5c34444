"""lvmdo.post.derived against independent calculations.

* a Keplerian arc generated analytically from its elements (elements_to_rv, Eqs B.38-B.39):
  osculating elements constant along it, vis-viva speed, d|v|/dt = -mu/r^2 sin(gamma_i);
* geodetic altitude of a point built by the closed-form geodetic -> ECEF map;
* downrange along the equator: on the WGS-84 equator the geodesic is the equator itself for
  |dlon| < (1 - f) 180 deg (Karney, "Algorithms for geodesics", J. Geod. 2013, Sec 4), so
  1 deg is s = a pi/180 = 111319.49079327357 m (also GeographicLib's Inverse(0,0,0,1));
* local-horizon speeds/angles of hand-made velocity vectors.
"""
import math

import numpy as np
import pytest

from lvmdo.constants import MU_EARTH, OMEGA_EARTH, R_EQUATOR
from lvmdo.earth.geodesy import geodetic_to_ecef
from lvmdo.orbits.elements import elements_to_rv, time_since_periapsis
from lvmdo.post.derived import derive, wrap_pi
from lvmdo.post.solution import PhaseSolution, TrajectorySolution

DEG = math.pi / 180.0
GTO = dict(a=24361140.0, e=0.7308, inc=28.5 * DEG, raan=269.8 * DEG, argp=130.5 * DEG)


def _phase(name, t, r, v, m, u=None, thrust=None, drag=None):
    n = len(t)
    thrust = np.zeros(n) if thrust is None else np.asarray(thrust, float)
    drag = np.zeros(n) if drag is None else np.asarray(drag, float)
    m = np.asarray(m, float) * np.ones(n)
    v_rel = np.linalg.norm(v - np.stack([-OMEGA_EARTH * r[:, 1], OMEGA_EARTH * r[:, 0], 0 * r[:, 0]], -1), axis=1)
    h = np.linalg.norm(r, axis=1) - R_EQUATOR
    rho = 1.225 * np.exp(-np.maximum(h, 0) / 7200.0)
    q = 0.5 * rho * v_rel**2
    data = dict(time=np.asarray(t, float), r=r, v=v, m=m,
                u=np.full((n, 3), np.nan) if u is None else u, h=h, v_rel_mag=v_rel,
                mach=v_rel / 300.0, q=q, heat_flux=q * v_rel, axial_accel=(thrust - drag) / m,
                alpha=np.zeros(n), q_alpha=np.zeros(n), thrust=thrust, rho=rho)
    return PhaseSolution(name, data)


def keplerian_solution(n=41, ta_span=(0.0, 20.0)):
    """A coasting GTO arc (true anomaly 0..20 deg) split into two phases, times from Eq A.13."""
    ta = np.linspace(*ta_span, n) * DEG
    r, v = elements_to_rv(GTO["a"], GTO["e"], GTO["inc"], GTO["raan"], GTO["argp"], ta)
    t = time_since_periapsis(GTO["a"], GTO["e"], ta)
    k = n // 2
    # a thrusting first "phase" along the velocity (u = v/|v|) with a made-up thrust/drag, only
    # to exercise the derived drag / thrust angles; the states are still the Kepler arc
    u = v[: k + 1] / np.linalg.norm(v[: k + 1], axis=1)[:, None]
    p1 = _phase("burn", t[: k + 1], r[: k + 1], v[: k + 1], 5000.0, u=u,
                thrust=np.full(k + 1, 1.0e5), drag=np.full(k + 1, 250.0))
    p2 = _phase("coast", t[k:], r[k:], v[k:], 5000.0)
    return TrajectorySolution([p1, p2], payload_mass=1000.0, final_dry_mass=2000.0), ta


def test_keplerian_arc_elements_constant_and_speeds():
    sol, ta = keplerian_solution()
    d = derive(sol, launch_longitude=-80.6 * DEG)
    n = len(d["time"])
    assert n == 42 and d.phase_names == ["burn", "coast"] and list(d.slices) == ["burn", "coast"]
    assert np.allclose(d["a"], GTO["a"], rtol=1e-9, atol=0)
    assert np.allclose(d["e"], GTO["e"], rtol=0, atol=1e-9)
    for key in ("inc", "raan", "argp"):
        assert np.allclose(d[key], GTO[key], rtol=0, atol=1e-9), key
    ta_nodes = np.concatenate([ta[:21], ta[20:]])
    assert np.allclose(wrap_pi(d["ta"] - ta_nodes), 0.0, atol=1e-9)
    rp, ra = GTO["a"] * (1 - GTO["e"]), GTO["a"] * (1 + GTO["e"])
    assert np.allclose(d["perigee_alt"], rp - R_EQUATOR, rtol=1e-9)
    assert np.allclose(d["apogee_alt"], ra - R_EQUATOR, rtol=1e-9)
    # vis-viva (Eq A.10)
    rm = np.linalg.norm(d["r"], axis=1)
    assert np.allclose(d["v_inertial"], np.sqrt(MU_EARTH * (2 / rm - 1 / GTO["a"])), rtol=1e-12)
    # inertial flight-path angle = atan(e sin ta / (1 + e cos ta)) (Eq A.9)
    gam = np.arctan2(GTO["e"] * np.sin(ta_nodes), 1 + GTO["e"] * np.cos(ta_nodes))
    assert np.allclose(d["fpa_inertial"], gam, atol=1e-12)
    # d|v|/dt on a Kepler orbit: tangential gravity component, -mu/r^2 sin(gamma)
    dvdt = -MU_EARTH / rm**2 * np.sin(gam)
    interior = np.r_[2:19, 23:40]
    assert np.allclose(d["dvdt"][interior], dvdt[interior], rtol=2e-3, atol=1e-4)
    # drag from Eq 4.38 inverted; thrust along v_inertial: elevation == inertial fpa
    assert np.allclose(d["drag"][:21], 250.0, rtol=1e-12) and np.all(d["drag"][21:] == 0.0)
    assert np.allclose(d["thrust_elevation"][:21], gam[:21], atol=1e-12)
    assert np.all(np.isnan(d["psi_vertical"][21:]))
    # per-phase view and the geographic longitude relation
    coast = d.phase_data("coast")
    assert len(coast["time"]) == 21 and coast["time"][0] == d["time"][21]
    assert np.allclose(wrap_pi(d["lon"] - d["lon_rel"] - (-80.6 * DEG)), 0.0, atol=1e-12)
    assert d.boundary_indices() == [21]


def test_geodetic_altitude_latitude_longitude_of_earth_fixed_points():
    # points fixed on the rotating Earth, at 200 km geodetic height, lat 45 deg, lon 10 deg east
    # of the launch meridian; the ECI position at time t is the ECEF one rotated by omega t
    phi, dlon, hgt = 45.0 * DEG, 10.0 * DEG, 200e3
    t = np.array([0.0, 100.0, 300.0])
    r_ecef = geodetic_to_ecef(phi, dlon, hgt)
    th = OMEGA_EARTH * t
    r = np.stack([np.cos(th) * r_ecef[0] - np.sin(th) * r_ecef[1],
                  np.sin(th) * r_ecef[0] + np.cos(th) * r_ecef[1], np.full(3, r_ecef[2])], -1)
    v = np.stack([-OMEGA_EARTH * r[:, 1], OMEGA_EARTH * r[:, 0], np.zeros(3)], -1)
    sol = TrajectorySolution([_phase("pad", t, r, v, 1.0)], 0.0, 0.0)
    d = derive(sol, launch_longitude=-80.6 * DEG)
    assert np.allclose(d["alt_geodetic"], hgt, atol=1e-6)
    assert np.allclose(d["lat"], phi, atol=1e-12)
    # geocentric latitude of a point at height h: tan(delta) = (N(1-e2)+h) sin phi / ((N+h) cos phi)
    assert np.allclose(np.tan(d["lat_gc"]), r_ecef[2] / np.hypot(r_ecef[0], r_ecef[1]), rtol=1e-12)
    assert np.allclose(d["lon_rel"], dlon, atol=1e-12)
    assert np.allclose(d["lon"], (10.0 - 80.6) * DEG, atol=1e-12)
    assert np.allclose(d["v_rel"], 0.0, atol=1e-9)
    assert np.all(np.isnan(d["heading"])) and np.all(np.isnan(d["fpa"]))  # undefined at rest
    assert np.allclose(d["downrange"], 0.0, atol=1e-6)  # reference = the first node


@pytest.mark.parametrize("site_lon_deg", [0.0, -80.6, 179.5])
def test_downrange_one_degree_along_the_equator(site_lon_deg):
    t = np.array([0.0, 50.0])
    lam = np.array([0.0, 1.0 * DEG]) + OMEGA_EARTH * t  # inertial longitude of ECEF lon 0 / 1 deg
    r = R_EQUATOR * np.stack([np.cos(lam), np.sin(lam), np.zeros(2)], -1)
    v = np.stack([-OMEGA_EARTH * r[:, 1], OMEGA_EARTH * r[:, 0], np.zeros(2)], -1)
    d = derive(TrajectorySolution([_phase("p", t, r, v, 1.0)], 0.0, 0.0), site_lon_deg * DEG)
    assert d["downrange"][0] == pytest.approx(0.0, abs=1e-9)
    assert d["downrange"][1] == pytest.approx(111319.49079327357, abs=1e-6)
    assert d["alt_geodetic"] == pytest.approx([0.0, 0.0], abs=1e-6)
    assert math.degrees(wrap_pi(d["lon"][1] - site_lon_deg * DEG)) == pytest.approx(1.0, abs=1e-12)


def test_relative_heading_and_flight_path_angle_hand_made():
    # on the equator at the launch meridian (ECI = ECEF at t=0): up = +x, east = +y, north = +z
    r = np.array([[R_EQUATOR + 1e5, 0.0, 0.0]] * 2)
    omega_r = OMEGA_EARTH * r[0, 0]
    v_rel = np.array([[300.0, 400.0, 0.0],      # climbing east: fpa atan(3/4), heading 90
                      [0.0, -500.0, 500.0]])    # level, north-west: heading 315
    v = v_rel + np.array([0.0, omega_r, 0.0])
    d = derive(TrajectorySolution([_phase("p", np.array([0.0, 0.0]), r, v, 1.0)], 0.0, 0.0))
    assert d["v_rel"] == pytest.approx([500.0, math.sqrt(5e5)], rel=1e-12)
    assert d["fpa"] == pytest.approx([math.atan2(3, 4), 0.0], abs=1e-12)
    assert np.degrees(d["heading"]) == pytest.approx([90.0, 315.0], abs=1e-10)
    assert d["v_inertial"] == pytest.approx(np.linalg.norm(v, axis=1), rel=1e-12)
    vi_e = 400.0 + omega_r
    assert d["fpa_inertial"][0] == pytest.approx(math.atan2(300.0, vi_e), abs=1e-12)
    assert np.all(np.isnan(d["dvdt"]))  # one distinct time only: no derivative
