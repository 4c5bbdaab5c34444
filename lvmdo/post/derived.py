"""Quantities derived from a solved trajectory, for reports (thesis App. C.3 post-processing).

Pure numpy (no plotting).  :func:`derive` turns a :class:`~lvmdo.post.solution.TrajectorySolution`
into a :class:`DerivedHistory`: a dict ``name -> array`` over the stacked flight (all phases'
nodes concatenated, boundary nodes appear once per phase) with the per-phase slices in
``.slices`` and the units in ``.units``.  Everything is SI, angles in radians.

What the thesis listing (App. C.3) computes and where it is here
-----------------------------------------------------------------
* ``rv2fp``: geocentric radius, longitude change, geocentric latitude ``delta``, Earth-relative
  speed ``vrel``, heading ``chi`` and flight-path angle ``gamma`` -> ``radius``, ``lon_rel``,
  ``lat_gc``, ``v_rel``, ``heading``, ``fpa`` (via :func:`lvmdo.earth.frames.eci_to_ecef_spherical`
  with the launch-aligned ECI, i.e. ECEF longitudes relative to the launch meridian).
* ``long = long0 + dlong``: ``lon`` (geographic longitude = ``lon_rel`` + site longitude,
  wrapped to (-pi, pi]).
* ``distance(..., ellipsoid)``: ``downrange``, WGS-84 geodesic (geographiclib) from the launch
  site to the sub-vehicle point (geodetic latitude).
* ``Ta = rec2sph([r u])``, ``psi1 = Ta1 - chi``, ``psi2 = Ta2 - gamma``: ``thrust_azimuth``,
  ``thrust_elevation``, ``psi_lateral``, ``psi_vertical`` (NaN in coasts).
* ``a = dv/dt / g0``: ``dvdt`` (rate of change of the inertial speed, per phase, on the unique
  node times).
* ``rv2oe``: osculating orbit elements at every node (``a``, ``e``, ``inc``, ``raan``,
  ``argp``, ``ta``, ``perigee_alt``, ``apogee_alt``).

Beyond the listing: geodetic latitude/altitude (:func:`lvmdo.earth.geodesy.ecef_to_geodetic`),
inertial flight-path angle and heading, drag magnitude ``D = T - m a_axial`` (inverting
Eq. 4.38, exact whatever the drag model) and the sensed (non-gravitational) acceleration
``|T u + D_vec| / m`` with ``D_vec`` against the Earth-relative velocity (Eq. 4.15).
"""
from __future__ import annotations

import numpy as np

from lvmdo.constants import MU_EARTH, R_EQUATOR
from lvmdo.earth.frames import (
    cart_to_spherical,
    eci_to_ecef,
    eci_to_ecef_spherical,
    local_horizon_basis,
    relative_velocity,
)
from lvmdo.earth.geodesy import ecef_to_geodetic, ground_distance
from lvmdo.orbits.elements import apsis_altitudes, rv_to_elements
from lvmdo.post.solution import TIMESERIES

__all__ = ["DerivedHistory", "derive", "DERIVED_UNITS", "wrap_pi", "V_REL_UNDEFINED"]

#: Earth-relative speed (m/s) below which heading and flight-path angle are reported as NaN
#: (the direction of a zero vector; at lift-off v_rel = 0 exactly).
V_REL_UNDEFINED = 1e-6

#: unit and description of every derived quantity (SI, angles rad); the solution's own
#: timeseries keep the units of :data:`lvmdo.post.solution.TIMESERIES`.
DERIVED_UNITS = {
    "radius": ("m", "geocentric radius |r|"),
    "alt_sphere": ("m", "altitude above the sphere of radius R_e, |r| - R_e"),
    "lat_gc": ("rad", "geocentric latitude delta"),
    "lat": ("rad", "geodetic latitude (WGS-84)"),
    "lon_rel": ("rad", "ECEF longitude relative to the launch meridian"),
    "lon": ("rad", "geographic longitude (lon_rel + site longitude)"),
    "alt_geodetic": ("m", "geodetic altitude above the WGS-84 ellipsoid"),
    "downrange": ("m", "WGS-84 geodesic distance from the launch site"),
    "v_inertial": ("m/s", "inertial speed |v|"),
    "v_rel": ("m/s", "Earth-relative speed"),
    "fpa": ("rad", "Earth-relative flight-path angle gamma"),
    "heading": ("rad", "Earth-relative heading chi, from north toward east"),
    "fpa_inertial": ("rad", "inertial flight-path angle"),
    "heading_inertial": ("rad", "inertial heading (azimuth)"),
    "thrust_azimuth": ("rad", "azimuth of the thrust direction in the local horizon"),
    "thrust_elevation": ("rad", "elevation of the thrust direction above the local horizon"),
    "psi_lateral": ("rad", "thrust azimuth - heading (App. C.3 psi1)"),
    "psi_vertical": ("rad", "thrust elevation - flight-path angle (App. C.3 psi2)"),
    "drag": ("N", "drag magnitude T - m a_axial"),
    "sensed_accel": ("m/s**2", "non-gravitational acceleration |T u + D| / m"),
    "dvdt": ("m/s**2", "rate of change of the inertial speed (App. C.3 'acceleration')"),
    "a": ("m", "osculating semi-major axis"),
    "e": (None, "osculating eccentricity"),
    "inc": ("rad", "osculating inclination"),
    "raan": ("rad", "osculating right ascension of the ascending node"),
    "argp": ("rad", "osculating argument of perigee"),
    "ta": ("rad", "osculating true anomaly"),
    "perigee_alt": ("m", "osculating perigee altitude above R_e"),
    "apogee_alt": ("m", "osculating apogee altitude above R_e"),
    "energy": ("m**2/s**2", "specific orbital energy"),
}


def wrap_pi(x):
    """Wrap angles to (-pi, pi]."""
    x = np.asarray(x, dtype=float)
    return np.pi - np.mod(np.pi - x, 2.0 * np.pi)


class DerivedHistory(dict):
    """``name -> array`` over the stacked flight, plus per-phase views.

    ``phase_names`` lists the phases in order, ``slices[name]`` indexes a phase's nodes,
    ``phase`` (array of str) names the phase of every node and ``units[name]`` gives the
    unit string (``None`` = dimensionless).
    """

    def __init__(self, data, phase_names, slices, units, launch):
        super().__init__(data)
        self.phase_names = list(phase_names)
        self.slices = dict(slices)
        self.units = dict(units)
        self.launch = dict(launch)
        self.phase = np.concatenate(
            [[n] * (s.stop - s.start) for n, s in self.slices.items()]
        ) if self.slices else np.array([], dtype=str)

    def phase_data(self, name: str) -> dict:
        s = self.slices[name]
        return {k: v[s] for k, v in self.items()}

    def by_phase(self) -> dict:
        return {n: self.phase_data(n) for n in self.phase_names}

    def boundary_indices(self) -> list[int]:
        """Index of the first node of every phase after the first (the staging events)."""
        return [self.slices[n].start for n in self.phase_names[1:]]


def _phase_time_derivative(t, y):
    """dy/dt at the nodes of one phase; duplicated node times (segment ends) are merged."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if len(t) < 2:
        return np.full_like(y, np.nan)
    tu, inv = np.unique(t, return_inverse=True)
    if len(tu) < 2:
        return np.full_like(y, np.nan)
    yu = np.bincount(inv, weights=y, minlength=len(tu)) / np.bincount(inv, minlength=len(tu))
    edge = 2 if len(tu) >= 3 else 1
    return np.gradient(yu, tu, edge_order=edge)[inv]


def _angles_of_direction(r, u):
    """Azimuth (from north toward east) and elevation of unit vectors ``u`` at positions ``r``."""
    up, east, north = local_horizon_basis(r)
    cu = np.einsum("...i,...i->...", u, up)
    ce = np.einsum("...i,...i->...", u, east)
    cn = np.einsum("...i,...i->...", u, north)
    az = np.mod(np.arctan2(ce, cn), 2.0 * np.pi)
    el = np.arctan2(cu, np.hypot(ce, cn))
    return az, el


def _sensed_accel(r, v, u, thrust, drag, m):
    """|T u + D_vec| / m, D_vec = -drag v_rel / |v_rel| (zero where v_rel = 0 or no thrust)."""
    vr = relative_velocity(r, v)
    vm = np.linalg.norm(vr, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        vhat = np.where(vm[:, None] > 0, vr / np.where(vm > 0, vm, 1.0)[:, None], 0.0)
    tu = np.zeros_like(r) if u is None else np.where(np.isfinite(u), u, 0.0) * thrust[:, None]
    return np.linalg.norm(tu - drag[:, None] * vhat, axis=-1) / m


def derive(solution, launch_longitude: float = 0.0, launch_latitude: float | None = None,
           *, mu: float = MU_EARTH, r_ref: float = R_EQUATOR) -> DerivedHistory:
    """Derived time histories of a :class:`~lvmdo.post.solution.TrajectorySolution`.

    Parameters
    ----------
    solution : the solved trajectory (phases in flight order; ``time`` since lift-off).
    launch_longitude : geographic longitude of the launch site (rad).  The project's ECI is
        launch-aligned (inertial longitude 0 at lift-off), so the thesis adds the site longitude
        to the ECEF longitudes (Sec 4.2.3): ``lon = lon_rel + launch_longitude``.
    launch_latitude : *geodetic* latitude (rad) of the downrange reference point, which is
        then (launch_latitude, launch_longitude).  ``None`` (default) uses the sub-vehicle
        point of the first node, i.e. the modelled launch point whatever the site definition
        (a geocentric 28.5 deg on a sphere is geodetic 28.67 deg).  App. C.3 measures from
        the nominal site coordinates instead (pass them to reproduce that).
    mu, r_ref : gravitational parameter and reference radius for the orbit elements and
        perigee/apogee altitudes.

    Returns
    -------
    DerivedHistory with the solution's timeseries (``time``, ``r``, ``v``, ``m``, ``u``, ...)
    and the quantities of :data:`DERIVED_UNITS`.
    """
    names = [p.name for p in solution.phases]
    slices, k = {}, 0
    for p in solution.phases:
        n = len(p["time"])
        slices[p.name] = slice(k, k + n)
        k += n
    data = {key: np.asarray(solution.stacked(key), dtype=float)
            for key in TIMESERIES if all(key in p.data for p in solution.phases)}
    t, r, v = data["time"], data["r"], data["v"]
    t0 = float(t[0]) if len(t) else 0.0

    rmag, lon_rel, lat_gc, v_rel, chi, gamma = eci_to_ecef_spherical(r, v, t, t0, 0.0)
    _, _, _, v_in, chi_i, gamma_i = cart_to_spherical(r, v)
    r_ecef = eci_to_ecef(r, t=t, t0=t0, theta_g0=0.0)
    lat, _, alt_gd = ecef_to_geodetic(r_ecef)
    lon = wrap_pi(lon_rel + launch_longitude)

    if launch_latitude is None:  # the modelled lift-off point
        lat0, lon0 = (float(lat[0]), float(lon[0])) if len(t) else (0.0, float(launch_longitude))
    else:
        lat0, lon0 = float(launch_latitude), float(wrap_pi(launch_longitude))
    drange = ground_distance(lat0, lon0, lat, lon)[0] if len(t) else np.empty(0)

    oe = rv_to_elements(r, v, mu=mu)
    hp, ha = apsis_altitudes(oe.a, oe.e, r_ref)

    out = dict(data)
    out.update(
        radius=rmag, alt_sphere=rmag - r_ref, lat_gc=lat_gc, lat=lat, lon_rel=lon_rel, lon=lon,
        alt_geodetic=alt_gd, downrange=drange, v_inertial=v_in, v_rel=v_rel, fpa=gamma,
        heading=chi, fpa_inertial=gamma_i, heading_inertial=chi_i,
        a=oe.a, e=oe.e, inc=oe.inc, raan=oe.raan, argp=oe.argp, ta=oe.ta,
        perigee_alt=hp, apogee_alt=ha, energy=oe.energy,
    )

    # heading and flight-path angle are undefined at rest relative to the Earth (lift-off)
    at_rest = v_rel < V_REL_UNDEFINED
    for key in ("fpa", "heading"):
        out[key] = np.where(at_rest, np.nan, out[key])
    chi, gamma = out["heading"], out["fpa"]

    # thrust direction angles (App. C.3 psi1/psi2); u is NaN in coasts -> NaN angles
    if "u" in data:
        u = data["u"]
        az, el = _angles_of_direction(r, u)
        out.update(thrust_azimuth=az, thrust_elevation=el,
                   psi_lateral=wrap_pi(az - chi), psi_vertical=el - gamma)

    # drag and sensed acceleration (Eqs 4.15, 4.38)
    if all(k in data for k in ("thrust", "axial_accel", "m")):
        thrust, m = data["thrust"], data["m"]
        drag = thrust - m * data["axial_accel"]
        drag = np.where(np.abs(drag) < 1e-9 * np.maximum(thrust, 1.0), 0.0, drag)
        out["drag"] = drag
        out["sensed_accel"] = _sensed_accel(r, v, data.get("u"), thrust, drag, m)

    dvdt = np.empty_like(v_in)
    for s in slices.values():
        dvdt[s] = _phase_time_derivative(t[s], v_in[s])
    out["dvdt"] = dvdt

    units = {k: u for k, (u, _) in TIMESERIES.items()}
    units.update({k: u for k, (u, _) in DERIVED_UNITS.items()})
    launch = {"longitude": lon0, "latitude": lat0, "t0": t0}
    return DerivedHistory(out, names, slices, units, launch)
