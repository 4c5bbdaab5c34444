"""Terminal orbit constraints (thesis Eqs 4.61–4.66, 4.101–4.102) on the final state.

An orbit given by (a, e, i, Ω, ω) is constrained through those elements (well-conditioned
when e is far from 0, as for GTO); a near-circular target given by perigee/apogee altitudes
through r_p, r_a and the inclination, which stay smooth at e ≈ 0.
"""
from __future__ import annotations

import numpy as np

from lvmdo.constants import R_EQUATOR
from lvmdo.orbits.components import EccentricityPolygonComp

#: scaling of each constrained output (ref): metres by 1e6, angles by 1 rad
_REFS = {"a": 1.0e7, "e": 1.0, "inc": 1.0, "raan": 1.0, "argp": 1.0, "r_p": 1.0e6, "r_a": 1.0e6}


def terminal_constraints(target) -> list[dict]:
    """A list of ``dict(name, equals | lower/upper, ref)`` for the orbit-elements outputs."""
    out = []

    def eq(name, value, tol=0.0):
        if tol > 0:
            out.append(dict(name=name, lower=value - tol, upper=value + tol, ref=_REFS[name]))
        else:
            out.append(dict(name=name, equals=value, ref=_REFS[name]))

    if target.perigee_altitude is not None and target.perigee_altitude == target.apogee_altitude \
            and target.altitude_tolerance > 0:  # circular ± tol: r_p, r_a through the polygon
        r, tol = R_EQUATOR + target.perigee_altitude, target.altitude_tolerance
        out.append(dict(name="r_poly", lower=r - tol, upper=r + tol, ref=_REFS["r_p"]))
    elif target.perigee_altitude is not None:
        eq("r_p", R_EQUATOR + target.perigee_altitude, target.altitude_tolerance)
        eq("r_a", R_EQUATOR + target.apogee_altitude, target.altitude_tolerance)
    else:
        if target.a is not None:
            eq("a", target.a, target.a_tolerance)
        if target.e is not None:
            eq("e", target.e)
        elif target.e_max is not None:  # Eq 4.102 as the inscribed octagon, EccentricityPolygonComp
            b = EccentricityPolygonComp.bound(target.e_max)
            out.append(dict(name="e_proj", lower=-b, upper=b, ref=target.e_max))
    if target.inc is not None:
        eq("inc", target.inc, target.inc_tolerance)
    if target.raan is not None:
        eq("raan", _wrap(target.raan))
    if target.argp is not None:
        eq("argp", _wrap(target.argp))
    return out


def plane_constraints(target) -> list[dict]:
    """The target's orbit-plane constraints only (inclination, RAAN)."""
    return [c for c in terminal_constraints(target) if c["name"] in ("inc", "raan")]


def _wrap(angle: float) -> float:
    """Angles in [0, 2π), the convention of :func:`lvmdo.orbits.elements.rv_to_elements`."""
    return float(np.mod(angle, 2.0 * np.pi))


def target_elements(target):
    """(a, e, inc, raan, argp) of the target with defaults for the free ones (for guesses)."""
    if target.perigee_altitude is not None:
        rp, ra = R_EQUATOR + target.perigee_altitude, R_EQUATOR + target.apogee_altitude
        a, e = 0.5 * (rp + ra), (ra - rp) / (ra + rp)
    else:
        a, e = target.a, target.e if target.e is not None else 0.0
    return a, e, target.inc, target.raan, target.argp


def transfer_apogee_radius(orbit, target) -> float | None:
    """The apogee radius of an intermediate orbit: given, the target's apoapsis, or None."""
    if orbit.apogee_altitude is not None:
        return R_EQUATOR + orbit.apogee_altitude
    if orbit.apogee_at_target:
        a, e, *_ = target_elements(target)
        return a * (1 + e)
    return None


def transfer_radii(orbit, target) -> tuple[float, float]:
    """(r_p, r_a) of an intermediate orbit for guidance and estimates: the apogee radius of
    :func:`transfer_apogee_radius` or the target's apoapsis; the perigee given, else its minimum,
    else the target's periapsis — never above the apogee."""
    a, e, *_ = target_elements(target)
    r_a = transfer_apogee_radius(orbit, target) or a * (1 + e)
    h_p = orbit.perigee_altitude if orbit.perigee_altitude is not None else orbit.perigee_altitude_min
    r_p = R_EQUATOR + h_p if h_p is not None else a * (1 - e)
    return min(r_p, r_a), r_a


def phase_orbit_constraints(orbit, target) -> list[dict]:
    """Constraints on the orbit at the end of an intermediate phase (transfer orbit, Eqs 4.99–4.100):
    apogee radius (given or the target's apoapsis, ± tolerance), perigee altitude (± tolerance) or
    a minimum perigee altitude."""
    out = []
    tol = orbit.altitude_tolerance
    r_a = transfer_apogee_radius(orbit, target)
    r_p = R_EQUATOR + orbit.perigee_altitude if orbit.perigee_altitude is not None else None
    for name, r in (("r_a", r_a), ("r_p", r_p)):
        if r is None:
            continue
        out.append(dict(name=name, lower=r - tol, upper=r + tol, ref=_REFS[name]) if tol > 0
                   else dict(name=name, equals=r, ref=_REFS[name]))
    if orbit.perigee_altitude_min is not None:
        out.append(dict(name="r_p", lower=R_EQUATOR + orbit.perigee_altitude_min, ref=_REFS["r_p"]))
    return out
