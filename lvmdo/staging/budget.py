"""ΔV_mission budget (thesis Sec 3.1.3–3.1.4, Eqs 3.24–3.27, App. A Eqs A.3, A.5, A.10, App. C.2).

ΔV_mission = V_orbit + ΔV_g + ΔV_d + ΔV_p - ΔV_gain + ΔV_m                      (Eq 3.24)

* V_orbit: vis-viva speed (Eq A.10) at the injection radius of the target orbit with
  a = (r_a + r_p)/2 (Eq A.3). For elliptic orbits the injection point is taken at perigee by
  default (Sec 3.1.3: "on the safe side"); App. C.2 allows a separate injection altitude.
* ΔV_g, ΔV_d: gravity and drag losses from the lift-off thrust-to-weight ratio, using the
  quadratic fits of App. C.2 (to the Loftus & Teixeira curves of Fig 3.3)
  ΔV_g = 81.006 (T/W)^2 - 667.62 (T/W) + 1505.4 and ΔV_d = -32.692 (T/W)^2 + 258.86 (T/W) - 226.57,
  or values given directly by the user.
* ΔV_p: steering/pressure loss (App. C.2 default 100 m/s; Sec 3.1.4: 20–50 m/s for LEO at 200 km).
* ΔV_gain = ΔV_rot + V_i (Eq 3.27), with the launch azimuth from cos i = sin A_0 cos δ_0
  (Eq A.5), the Earth's speed V = ω_e r_0 cos δ_0, r_0 = R_e + h_0 (Eq 3.25) and
  ΔV_rot = V_orbit - sqrt((V_orbit sin A_0 - V)^2 + (V_orbit cos A_0)^2) (Eq 3.26);
  V_i is the initial speed relative to the ground (air launch; App. C.2 ``V_0``).
* ΔV_m: margin (App. C.2 default 100 m/s; Sec 3.1.4 suggests 1–2 % of the budget).

All inputs and outputs are SI (m, m/s, rad). The launch-site latitude is geocentric (Eq 3.25).
Defaults of μ, R_e, ω_e come from :mod:`lvmdo.constants` (thesis Table 4.1); App. C.2 itself
uses μ = 398600.4418 km³/s², R = 6378.137 km, Ω = 7.292115e-5 rad/s — pass them explicitly to
reproduce that listing.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from lvmdo.constants import MU_EARTH, OMEGA_EARTH, R_EQUATOR
from lvmdo.staging.errors import StagingInputError

__all__ = ["DeltaVBudget", "delta_v_budget", "gravity_loss_fit", "drag_loss_fit", "launch_azimuth",
           "earth_rotation_speed", "rotation_gain", "orbit_velocity"]

#: App. C.2 default steering/pressure loss V_p (m/s).
DEFAULT_STEERING_LOSS = 100.0
#: App. C.2 default margin V_m (m/s).
DEFAULT_MARGIN = 100.0


def _finite(value, field: str, allowed: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise StagingInputError(field, f"must be a number, got {value!r}", allowed) from None
    if not math.isfinite(x):
        raise StagingInputError(field, f"must be finite, got {value!r}", allowed)
    return x


def gravity_loss_fit(thrust_to_weight: float) -> float:
    """ΔV_g (m/s) = 81.006 (T/W)² - 667.62 (T/W) + 1505.4 (App. C.2 fit of Fig 3.3)."""
    tw = thrust_to_weight
    return 81.006 * tw**2 - 667.62 * tw + 1505.4


def drag_loss_fit(thrust_to_weight: float) -> float:
    """ΔV_d (m/s) = -32.692 (T/W)² + 258.86 (T/W) - 226.57 (App. C.2 fit of Fig 3.3)."""
    tw = thrust_to_weight
    return -32.692 * tw**2 + 258.86 * tw - 226.57


def orbit_velocity(perigee_radius: float, apogee_radius: float, injection_radius: float, mu: float = MU_EARTH) -> float:
    """Vis-viva speed sqrt(μ (2/r - 1/a)) (Eq A.10) with a = (r_a + r_p)/2 (Eq A.3), m/s."""
    a = 0.5 * (apogee_radius + perigee_radius)
    return math.sqrt(mu * (2.0 / injection_radius - 1.0 / a))


def launch_azimuth(inclination: float, latitude: float) -> float:
    """Inertial launch azimuth A_0 (rad, clockwise from north) from cos i = sin A_0 cos δ_0 (Eq A.5).

    Returns the ascending-pass (north-eastward for prograde orbits) root asin(cos i / cos δ_0),
    in [-π/2, π/2]; the other root π - A_0 gives the same Earth-rotation gain (Eq 3.26).
    Raises StagingInputError (field 'inclination') when i < |δ_0| or i > π - |δ_0|: Eq A.5 has no
    solution (App. A.1: achievable inclinations satisfy i >= δ_0).
    """
    i = _finite(inclination, "inclination", "0 <= i <= pi rad")
    d = _finite(latitude, "latitude", "-pi/2 < latitude < pi/2 rad")
    if not (-0.5 * math.pi < d < 0.5 * math.pi):
        raise StagingInputError("latitude", f"must be strictly between -90 and 90 deg, got {math.degrees(d):.6g} deg",
                                "-90 deg < latitude < 90 deg")
    if not (0.0 <= i <= math.pi):
        raise StagingInputError("inclination", f"must be in [0, 180] deg, got {math.degrees(i):.6g} deg",
                                "0 <= i <= 180 deg")
    s = math.cos(i) / math.cos(d)
    if abs(s) > 1.0 + 1e-12:
        lo = math.degrees(abs(d))
        raise StagingInputError(
            "inclination",
            f"{math.degrees(i):.6g} deg is not reachable by direct launch from latitude {math.degrees(d):.6g} deg "
            "(Eq A.5 requires i >= |latitude|; a plane change would be needed)",
            f"{lo:.6g} deg <= i <= {180.0 - lo:.6g} deg")
    return math.asin(max(-1.0, min(1.0, s)))


def earth_rotation_speed(latitude: float, initial_altitude: float = 0.0, r_e: float = R_EQUATOR,
                         omega: float = OMEGA_EARTH) -> float:
    """Eastward speed of the launch point V = ω_e (R_e + h_0) cos δ_0 (Eq 3.25), m/s."""
    return omega * (r_e + initial_altitude) * math.cos(latitude)


def rotation_gain(v_orbit: float, azimuth: float, earth_speed: float) -> float:
    """ΔV_rot = V_orbit - sqrt((V_orbit sin A_0 - V)² + (V_orbit cos A_0)²) (Eq 3.26), m/s."""
    return v_orbit - math.hypot(v_orbit * math.sin(azimuth) - earth_speed, v_orbit * math.cos(azimuth))


@dataclass(frozen=True)
class DeltaVBudget:
    """Terms of Eq 3.24 (m/s) and the geometry behind them.

    total = orbit_velocity + gravity_loss + drag_loss + steering_loss - gain + margin, with
    gain = rotation_gain + initial_speed (Eq 3.27).
    """

    orbit_velocity: float
    gravity_loss: float
    drag_loss: float
    steering_loss: float
    rotation_gain: float
    initial_speed: float
    margin: float
    total: float
    launch_azimuth: float  # rad, Eq A.5
    earth_speed: float  # m/s, Eq 3.25
    injection_radius: float  # m
    semimajor_axis: float  # m, Eq A.3
    thrust_to_weight: float | None  # lift-off T/W used for the fits (None if losses were given)

    @property
    def gain(self) -> float:
        """ΔV_gain = ΔV_rot + V_i (Eq 3.27), m/s."""
        return self.rotation_gain + self.initial_speed

    def as_rows(self) -> list[tuple[str, float, str]]:
        """(name, value in m/s, equation reference) rows, signed as they enter Eq 3.24."""
        return [
            ("orbit velocity V_orbit", self.orbit_velocity, "Eq A.10 (vis-viva at injection)"),
            ("gravity loss dV_g", self.gravity_loss, "Fig 3.3 / App C.2 fit" if self.thrust_to_weight else "user"),
            ("drag loss dV_d", self.drag_loss, "Fig 3.3 / App C.2 fit" if self.thrust_to_weight else "user"),
            ("steering/pressure loss dV_p", self.steering_loss, "Sec 3.1.4, App C.2"),
            ("Earth rotation gain -dV_rot", -self.rotation_gain, "Eqs 3.25-3.26, A.5"),
            ("initial speed gain -V_i", -self.initial_speed, "Eq 3.27"),
            ("margin dV_m", self.margin, "Sec 3.1.4, App C.2"),
            ("mission delta-V dV_mission", self.total, "Eq 3.24"),
        ]


def delta_v_budget(perigee_altitude: float, apogee_altitude: float, inclination: float, latitude: float, *,
                   thrust_to_weight: float | None = None, injection_altitude: float | None = None,
                   gravity_loss: float | None = None, drag_loss: float | None = None,
                   steering_loss: float = DEFAULT_STEERING_LOSS, margin: float = DEFAULT_MARGIN,
                   initial_altitude: float = 0.0, initial_speed: float = 0.0,
                   mu: float = MU_EARTH, r_e: float = R_EQUATOR, omega: float = OMEGA_EARTH) -> DeltaVBudget:
    """ΔV_mission of Eq 3.24 (all SI: m, m/s, rad).

    Parameters
    ----------
    perigee_altitude, apogee_altitude : m
        Target orbit h_p <= h_a above R_e (Eqs A.1–A.2).
    inclination, latitude : rad
        Orbit inclination i and geocentric launch latitude δ_0 (Eq A.5 needs i >= |δ_0|).
    thrust_to_weight : lift-off T/W (> 1, Sec 3.1.4) for the App. C.2 loss fits. Required unless
        both ``gravity_loss`` and ``drag_loss`` are given (they then override the fits).
    injection_altitude : m, default ``perigee_altitude`` (Sec 3.1.3); must lie in [h_p, h_a].
    steering_loss, margin : m/s (App. C.2 defaults 100 and 100).
    initial_altitude : m, launch altitude h_0 (air launch), enters r_0 of Eq 3.25.
    initial_speed : m/s, V_i of Eq 3.27 (carrier-aircraft speed relative to the ground).
    mu, r_e, omega : Earth constants (default thesis Table 4.1 values from lvmdo.constants).
    """
    hp = _finite(perigee_altitude, "perigee_altitude", "h_p > -R_e")
    ha = _finite(apogee_altitude, "apogee_altitude", "h_a >= h_p")
    if r_e + hp <= 0.0:
        raise StagingInputError("perigee_altitude", f"radius R_e + h_p must be > 0, got {r_e + hp}", "h_p > -R_e")
    if ha < hp:
        raise StagingInputError("apogee_altitude", f"{ha} m is below the perigee altitude {hp} m", f"h_a >= {hp} m")
    hinj = hp if injection_altitude is None else _finite(injection_altitude, "injection_altitude", "h_p <= h_inj <= h_a")
    if not (hp <= hinj <= ha):
        raise StagingInputError("injection_altitude", f"{hinj} m is outside the orbit's altitude range",
                                f"{hp} m <= h_inj <= {ha} m")
    for name, val in (("mu", mu), ("r_e", r_e)):
        if not (math.isfinite(val) and val > 0.0):
            raise StagingInputError(name, f"must be finite and > 0, got {val}", "> 0")
    h0 = _finite(initial_altitude, "initial_altitude", "h_0 >= 0 m")
    if h0 < 0.0:
        raise StagingInputError("initial_altitude", f"must be >= 0 m, got {h0}", "h_0 >= 0 m")
    v0 = _finite(initial_speed, "initial_speed", "V_i >= 0 m/s")
    if v0 < 0.0:
        raise StagingInputError("initial_speed", f"must be >= 0 m/s, got {v0}", "V_i >= 0 m/s")
    vp = _finite(steering_loss, "steering_loss", "dV_p >= 0 m/s")
    vm = _finite(margin, "margin", "dV_m >= 0 m/s")
    if vp < 0.0:
        raise StagingInputError("steering_loss", f"must be >= 0 m/s, got {vp}", "dV_p >= 0 m/s")
    if vm < 0.0:
        raise StagingInputError("margin", f"must be >= 0 m/s, got {vm}", "dV_m >= 0 m/s")

    tw = None
    if gravity_loss is None or drag_loss is None:
        if thrust_to_weight is None:
            raise StagingInputError("thrust_to_weight", "is required for the gravity/drag loss fits "
                                    "(or give both gravity_loss and drag_loss)", "T/W > 1")
        tw = _finite(thrust_to_weight, "thrust_to_weight", "T/W > 1")
        if tw <= 1.0:
            raise StagingInputError("thrust_to_weight", f"lift-off T/W must exceed 1 (Sec 3.1.4), got {tw}", "T/W > 1")
    vg = gravity_loss_fit(tw) if gravity_loss is None else _finite(gravity_loss, "gravity_loss", ">= 0 m/s")
    vd = drag_loss_fit(tw) if drag_loss is None else _finite(drag_loss, "drag_loss", ">= 0 m/s")
    if vg < 0.0 or vd < 0.0:
        field = ("gravity_loss" if gravity_loss is not None else "thrust_to_weight") if vg < 0.0 else \
            ("drag_loss" if drag_loss is not None else "thrust_to_weight")
        raise StagingInputError(field, f"gives a negative loss (gravity {vg:.1f} m/s, drag {vd:.1f} m/s); "
                                "the App C.2 fits are only meaningful for T/W of launch vehicles",
                                "losses >= 0 (fits: roughly 1 < T/W < 6.9)")

    r_p, r_a, r_inj = r_e + hp, r_e + ha, r_e + hinj
    v_orb = orbit_velocity(r_p, r_a, r_inj, mu)  # Eq A.10
    az = launch_azimuth(inclination, latitude)  # Eq A.5
    v_earth = earth_rotation_speed(float(latitude), h0, r_e, omega)  # Eq 3.25
    d_rot = rotation_gain(v_orb, az, v_earth)  # Eq 3.26
    total = v_orb + vg + vd + vp - (d_rot + v0) + vm  # Eqs 3.24, 3.27
    return DeltaVBudget(orbit_velocity=v_orb, gravity_loss=vg, drag_loss=vd, steering_loss=vp,
                        rotation_gain=d_rot, initial_speed=v0, margin=vm, total=total, launch_azimuth=az,
                        earth_speed=v_earth, injection_radius=r_inj, semimajor_axis=0.5 * (r_a + r_p),
                        thrust_to_weight=tw)
