"""Impact points of separated stages (thesis Sec. 4.1.4.2.3, App. C.3.3).

Each jettisoned stage falls ballistically from its separation state: the ascent EOM without
thrust and mass flow (Eqs. 4.24-4.26 with T = 0; same physics as
:func:`lvmdo.trajectory.dynamics.state_derivative`), i.e. Newtonian gravity (Eq. 4.21) plus
drag ``-1/2 rho C_D S |v_rel| v_rel / m`` with the air co-rotating with the Earth
(``v_rel = v - omega x r``, Eq. 4.16), in the launch-aligned ECI frame.  "Nominal impact
points are calculated for the aerodynamically stable attitude" -- no tumbling.  The thesis
integrates with ``ode45`` until ``|r| - R_e = 0``; here ``scipy.integrate.solve_ivp``
(DOP853, the same explicit Runge-Kutta family, tight tolerances).

Altitudes
---------
* The atmosphere is evaluated at the *spherical* altitude ``|r| - R_e`` -- the convention
  of the ascent ODE and the thesis (Sec. 4.1.1.4), so the descent sees the same air.
* The ground-impact event is, by default, the *geodetic* altitude ``h = 0`` on the WGS-84
  ellipsoid (:func:`lvmdo.earth.geodesy.geodetic_altitude`): the impact point is reported as
  a geodetic latitude/longitude, and the sphere of radius R_e lies up to 21 km above the
  ellipsoid at high latitudes (14 km at 45 deg), which would shift the impact point by tens
  of km for a shallow descent.  ``surface='sphere'`` reproduces the thesis's event
  (``|r| = R_e``; App. C.3.3 uses 6378145 m, here R_EQUATOR).

Longitudes
----------
ECI longitude 0 is the launch meridian at lift-off (t = 0), the ECEF frame rotates by
``omega_e t`` (lvmdo.earth.frames); with ``launch_lon`` given, ``theta_g0 =
launch_theta_g0(launch_lon)`` makes the impact longitudes geographic, otherwise they are
relative to the launch meridian.  ``t_sep`` is the *mission* time of separation.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from lvmdo.aero.drag import drag_force
from lvmdo.constants import MU_EARTH, OMEGA_EARTH, R_EQUATOR
from lvmdo.earth.frames import eci_to_ecef, launch_theta_g0
from lvmdo.earth.geodesy import ecef_to_geodetic, geodetic_altitude, ground_distance
from lvmdo.ode.earth_relative import relative_velocity
from lvmdo.ode.gravity import gravity_acceleration

__all__ = ["ImpactPoint", "descent_derivative", "descent_track", "impact_point"]


@dataclass(frozen=True)
class ImpactPoint:
    """Ground impact of a separated stage (SI units, radians)."""

    t: float  # mission time of impact (s)
    time_of_flight: float  # from separation (s)
    r_eci: np.ndarray  # (3,) m
    v_eci: np.ndarray  # (3,) m/s, inertial
    lat: float  # geodetic latitude (rad)
    lon: float  # longitude (rad): geographic if launch_lon given, else from launch meridian
    speed_rel: float  # Earth-relative impact speed (m/s)
    downrange: float | None  # geodesic distance from the launch site (m), if site given
    t_hist: np.ndarray | None = None
    y_hist: np.ndarray | None = None


def descent_derivative(t, y, mass, cd, s_ref, density, speed_of_sound=None,
                       omega=OMEGA_EARTH, mu=MU_EARTH, r_ref=R_EQUATOR, wind=None):
    """d/dt [r, v] of the unpowered stage; ``cd`` a float or a callable of Mach; ``wind(r)`` the
    air's velocity over the Earth (m/s, ECI), or None. The physics functions of the ascent ODE:
    gravity (Eq 4.21), v_rel (Eq 4.16, less the wind), drag (Eq 4.15)."""
    r, v = y[:3], y[3:6]
    acc = gravity_acceleration(r, mu=mu, jac=False)[0]
    if density is not None:
        v_rel = relative_velocity(r, v, omega)
        if wind is not None:
            v_rel = v_rel - wind(r)
        vr = np.sqrt(v_rel @ v_rel)
        h = np.sqrt(r @ r) - r_ref
        c = cd(vr / speed_of_sound(h)) if callable(cd) else cd
        acc = acc + drag_force(float(density(h)), float(c), s_ref, vr, v_rel, jac=False)[0] / mass
    return np.concatenate([v, acc])


def impact_point(r_sep, v_sep, mass, cd=0.0, s_ref=0.0, density=None, speed_of_sound=None,
                 t_sep=0.0, launch_lat=None, launch_lon=None, surface="ellipsoid",
                 omega=OMEGA_EARTH, mu=MU_EARTH, max_time=20000.0, rtol=1e-11, atol=None,
                 keep_history=False, wind=None):
    """Integrate the descent from the separation state to the ground.

    Parameters
    ----------
    r_sep, v_sep : ECI position (m) and inertial velocity (m/s) at separation.
    mass : stage mass (kg); ``cd`` (float or callable of Mach, then ``speed_of_sound(h)`` is
        required) and ``s_ref`` (m**2); ``density(h)`` numpy function of the spherical
        altitude (None = vacuum).
    t_sep : mission time of separation (s, since lift-off).
    launch_lat, launch_lon : geodetic latitude and geographic longitude of the launch site
        (rad).  ``launch_lon`` makes longitudes geographic; both give the downrange.
    wind : ``r -> w`` (m/s, ECI) of the air over the Earth in the drag, or None.
    surface : 'ellipsoid' (geodetic altitude 0, default) or 'sphere' (|r| = R_e, thesis).
    """
    if surface not in ("ellipsoid", "sphere"):
        raise ValueError("surface must be 'ellipsoid' or 'sphere'")
    y0 = np.concatenate([np.asarray(r_sep, float), np.asarray(v_sep, float)])
    if atol is None:
        atol = np.array([1e-4] * 3 + [1e-7] * 3)

    if surface == "sphere":
        def ground(t, y, *_):
            return np.sqrt(y[:3] @ y[:3]) - R_EQUATOR
    else:
        def ground(t, y, *_):
            return float(geodetic_altitude(y[:3]))
    ground.terminal = True
    ground.direction = -1.0
    if ground(t_sep, y0) <= 0.0:
        raise ValueError("separation state is not above the surface")

    sol = solve_ivp(descent_derivative, (t_sep, t_sep + max_time), y0, method="DOP853",
                    events=ground, rtol=rtol, atol=atol, dense_output=False,
                    args=(mass, cd, s_ref, density, speed_of_sound, omega, mu, R_EQUATOR, wind))
    if sol.status != 1 or len(sol.t_events[0]) == 0:
        raise RuntimeError(f"no ground impact within {max_time} s ({sol.message})")
    t_imp = float(sol.t_events[0][0])
    y_imp = sol.y_events[0][0]
    r, v = y_imp[:3], y_imp[3:6]
    theta_g0 = 0.0 if launch_lon is None else float(launch_theta_g0(launch_lon))
    r_e, v_e = eci_to_ecef(r, v, t=t_imp, t0=0.0, theta_g0=theta_g0, omega=omega)
    lat, lon, _ = ecef_to_geodetic(r_e)
    down = None
    if launch_lat is not None and launch_lon is not None:
        down = float(ground_distance(launch_lat, launch_lon, lat, lon)[0])
    return ImpactPoint(t=t_imp, time_of_flight=t_imp - t_sep, r_eci=r, v_eci=v,
                       lat=float(lat), lon=float(lon), speed_rel=float(np.linalg.norm(v_e)),
                       downrange=down, t_hist=sol.t if keep_history else None,
                       y_hist=sol.y if keep_history else None)


def descent_track(ip: ImpactPoint, launch_lon=None, max_points: int = 60, omega=OMEGA_EARTH) -> dict:
    """The descent of an :class:`ImpactPoint` computed with ``keep_history=True`` as a ground
    track: at most ``max_points`` of the integrator's steps (evenly spaced in step index, the
    separation and the impact always kept), for plots (thesis Figs 4.40, 4.58, 4.59).

    Returns numpy arrays: ``t`` mission time (s), ``lat`` geodetic latitude and ``lon``
    longitude (rad; geographic with ``launch_lon``, as in :func:`impact_point`), ``h`` altitude
    above the sphere of radius R_EQUATOR (m, the ascent ODE's altitude) and ``alt_geodetic``
    (m, WGS-84).  The last point is the impact (``ip.lat``, ``ip.lon``, geodetic altitude 0 --
    or |r| = R_e with ``surface='sphere'``).
    """
    if ip.t_hist is None or ip.y_hist is None:
        raise ValueError("the impact point has no history: compute it with keep_history=True")
    n = len(ip.t_hist)
    idx = np.unique(np.round(np.linspace(0, n - 1, min(max_points, n))).astype(int))
    t = np.asarray(ip.t_hist, dtype=float)[idx]
    r = np.asarray(ip.y_hist, dtype=float)[:3, idx].T
    theta_g0 = 0.0 if launch_lon is None else float(launch_theta_g0(launch_lon))
    r_e = eci_to_ecef(r, t=t, t0=0.0, theta_g0=theta_g0, omega=omega)
    lat, lon, alt = ecef_to_geodetic(r_e)
    return {"t": t, "lat": np.asarray(lat, dtype=float), "lon": np.asarray(lon, dtype=float),
            "h": np.linalg.norm(r, axis=1) - R_EQUATOR, "alt_geodetic": np.asarray(alt, dtype=float)}
