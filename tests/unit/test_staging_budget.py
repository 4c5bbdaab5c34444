"""ΔV_mission budget (Eqs 3.24-3.27, A.3, A.5, A.10, App. C.2) against hand calculations."""
import math

import pytest

from lvmdo.constants import DEG
from lvmdo.staging import StagingInputError
from lvmdo.staging.budget import delta_v_budget, drag_loss_fit, gravity_loss_fit, launch_azimuth

# App. C.2 constants (the listing's own values, used only to reproduce it).
C2_MU = 398600.4418e9  # m^3/s^2 ("GM = 398600.4418 km^3/s^2")
C2_RE = 6378137.0  # m ("R = 6378.137 km")
C2_OMEGA = 7.292115e-5  # rad/s


def test_appendix_c2_default_inputs_hand_calculation():
    """App. C.2 listing inputs: 200 km circular, i = 28.5 deg, phi_0 = 28.5 deg, h_0 = 9.1 km,
    V_0 = 152.4 m/s, T/W = 1.8, V_p = V_m = 100 m/s.

    Hand calculation:
      r = 6378.137 + 200 = 6578.137 km, a = r  -> V_orbit = sqrt(398600.4418/6578.137) km/s = 7784.2617 m/s
      A_0 = asin(cos 28.5 / cos 28.5) = 90 deg
      V_phi = 7.292115e-5 * 6387237 m * cos 28.5 deg = 409.3220 m/s; with A_0 = 90 deg, Eq 3.26 gives dV_rot = V_phi
      dV_g = 81.006*1.8^2 - 667.62*1.8 + 1505.4 = 262.45944 - 1201.716 + 1505.4 = 566.14344 m/s
      dV_d = -32.692*1.8^2 + 258.86*1.8 - 226.57 = -105.92208 + 465.948 - 226.57 = 133.45592 m/s
      total = 7784.2617 + 566.14344 + 133.45592 + 100 - (409.3220 + 152.4) + 100 = 8122.1391 m/s
    """
    v_orb = math.sqrt(398600.4418 / 6578.137) * 1e3
    v_phi = 7.292115e-5 * 6387237.0 * math.cos(28.5 * DEG)
    assert abs(v_orb - 7784.2617) < 1e-4 and abs(v_phi - 409.3220) < 1e-4  # the hand numbers above
    b = delta_v_budget(200e3, 200e3, 28.5 * DEG, 28.5 * DEG, thrust_to_weight=1.8, initial_altitude=9.1e3,
                       initial_speed=152.4, steering_loss=100.0, margin=100.0, mu=C2_MU, r_e=C2_RE, omega=C2_OMEGA)
    assert abs(b.orbit_velocity - v_orb) < 1e-9
    assert abs(b.launch_azimuth - 90 * DEG) < 1e-6
    assert abs(b.earth_speed - v_phi) < 1e-9
    assert abs(b.rotation_gain - v_phi) < 1e-6  # A_0 = 90 deg: Eq 3.26 reduces to V_phi
    assert abs(b.gravity_loss - 566.14344) < 1e-9
    assert abs(b.drag_loss - 133.45592) < 1e-9
    assert abs(b.total - 8122.1391) < 1e-3
    assert abs(b.total - (b.orbit_velocity + b.gravity_loss + b.drag_loss + b.steering_loss - b.gain + b.margin)) < 1e-9
    rows = b.as_rows()
    assert rows[-1][0].startswith("mission") and rows[-1][1] == b.total and rows[-1][2] == "Eq 3.24"
    # signed rows add up to the total (Eq 3.24)
    assert abs(sum(v for _, v, _ in rows[:-1]) - b.total) < 1e-9


def test_elliptic_perigee_injection_and_inclined_azimuth():
    """350 km x 1000 km orbit (Table 3.2's 2000 kg mission), injection at perigee (Sec 3.1.3),
    i = 51.6 deg from latitude 45.6 deg, ground launch, T/W = 1.5, V_p = 50, V_m = 0.

    Hand calculation (mu = 398600.4e9, R_e = 6378137, omega = 7.29211585e-5):
      r_p = 6728137 m, r_a = 7378137 m, a = 7053137 m
      V_orbit = sqrt(mu (2/r_p - 1/a)) = 7872.34 m/s (vis-viva, Eq A.10)
      sin A_0 = cos 51.6 / cos 45.6 = 0.621148 / 0.699663 = 0.887781 (Eq A.5)
      V_e = omega R_e cos 45.6 = 465.101 * 0.699663 = 325.414 m/s (Eq 3.25)
      dV_rot = V - sqrt(V^2 - 2 V V_e sin A_0 + V_e^2)  (Eq 3.26 expanded)
    """
    mu, re, om = 398600.4e9, 6378137.0, 7.29211585e-5
    rp, ra = re + 350e3, re + 1000e3
    a = 0.5 * (rp + ra)
    v = math.sqrt(mu * (2 / rp - 1 / a))
    sin_a = math.cos(51.6 * DEG) / math.cos(45.6 * DEG)
    ve = om * re * math.cos(45.6 * DEG)
    d_rot = v - math.sqrt(v * v - 2 * v * ve * sin_a + ve * ve)
    vg = 81.006 * 1.5**2 - 667.62 * 1.5 + 1505.4  # = 686.8335
    vd = -32.692 * 1.5**2 + 258.86 * 1.5 - 226.57  # = 88.2630
    expected = v + vg + vd + 50.0 - d_rot
    assert abs(v - 7872.34) < 0.01 and abs(sin_a - 0.887781) < 1e-6 and abs(ve - 325.414) < 1e-3
    b = delta_v_budget(350e3, 1000e3, 51.6 * DEG, 45.6 * DEG, thrust_to_weight=1.5, steering_loss=50.0, margin=0.0,
                       mu=mu, r_e=re, omega=om)
    assert abs(b.orbit_velocity - v) < 1e-9
    assert abs(math.sin(b.launch_azimuth) - sin_a) < 1e-12
    assert abs(b.rotation_gain - d_rot) < 1e-8
    assert abs(b.total - expected) < 1e-8
    # perigee is the fastest point of the orbit (App A.2): injecting at apogee needs less
    b_apo = delta_v_budget(350e3, 1000e3, 51.6 * DEG, 45.6 * DEG, thrust_to_weight=1.5, injection_altitude=1000e3)
    assert b_apo.orbit_velocity < b.orbit_velocity


def test_loss_fits_and_overrides():
    """App. C.2 fits at T/W = 1.3 and 2.0 (hand): g = 136.90014 - 867.906 + 1505.4 = 774.39414,
    d = -55.24948 + 336.518 - 226.57 = 54.69852; T/W 2: g = 494.184, d = 160.382."""
    assert abs(gravity_loss_fit(1.3) - 774.39414) < 1e-9 and abs(drag_loss_fit(1.3) - 54.69852) < 1e-9
    assert abs(gravity_loss_fit(2.0) - 494.184) < 1e-9 and abs(drag_loss_fit(2.0) - 160.382) < 1e-9
    b = delta_v_budget(200e3, 200e3, 0.0, 0.0, gravity_loss=1200.0, drag_loss=150.0)
    assert b.gravity_loss == 1200.0 and b.drag_loss == 150.0 and b.thrust_to_weight is None


def test_retrograde_rotation_is_a_loss():
    """SSO-like i = 98 deg: sin A_0 < 0, Earth's rotation costs ΔV (Eq 3.26 gives dV_rot < 0)."""
    b = delta_v_budget(500e3, 500e3, 98 * DEG, 5 * DEG, thrust_to_weight=1.5)
    assert b.launch_azimuth < 0 and b.rotation_gain < 0


def test_equatorial_launch_into_equatorial_orbit_gets_full_earth_speed():
    """i = δ_0 = 0: A_0 = 90 deg, ΔV_rot = ω R_e = 465.10 m/s (Eq 3.25 hand: 7.29211585e-5 * 6378137)."""
    b = delta_v_budget(300e3, 300e3, 0.0, 0.0, thrust_to_weight=1.5)
    assert abs(b.rotation_gain - 7.29211585e-5 * 6378137.0) < 1e-6


@pytest.mark.parametrize("kwargs, field", [
    (dict(inclination=20 * DEG, latitude=28.5 * DEG), "inclination"),  # Eq A.5: i < latitude
    (dict(inclination=170 * DEG, latitude=28.5 * DEG), "inclination"),  # i > 180 - latitude
    (dict(inclination=28.5 * DEG, latitude=90 * DEG), "latitude"),
    (dict(thrust_to_weight=0.9), "thrust_to_weight"),  # T/W must exceed 1 (Sec 3.1.4)
    (dict(thrust_to_weight=None), "thrust_to_weight"),
    (dict(thrust_to_weight=7.5), "thrust_to_weight"),  # drag fit negative beyond T/W ~ 6.9
    (dict(apogee_altitude=100e3), "apogee_altitude"),
    (dict(injection_altitude=900e3), "injection_altitude"),
    (dict(initial_speed=-1.0), "initial_speed"),
    (dict(margin=-1.0), "margin"),
])
def test_budget_bad_inputs(kwargs, field):
    args = dict(perigee_altitude=200e3, apogee_altitude=200e3, inclination=28.5 * DEG, latitude=28.5 * DEG,
                thrust_to_weight=1.8)
    args.update(kwargs)
    with pytest.raises(StagingInputError) as exc:
        delta_v_budget(**args)
    assert exc.value.field == field and exc.value.allowed


def test_azimuth_boundary():
    """i = δ_0 exactly: A_0 = 90 deg (due east), Eq A.5."""
    assert abs(launch_azimuth(28.5 * DEG, 28.5 * DEG) - 90 * DEG) < 1e-6
