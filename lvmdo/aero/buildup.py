"""Zero-lift axial-force (drag) coefficient C_A0(M, Re) of an axisymmetric launch vehicle from a
component build-up (issue 22 item 2), referenced to the largest cross-section.

Method: the OpenRocket technical documentation (S. Niskanen, "OpenRocket technical
documentation", 2013, Sec. 3.4 and App. B; openly published), which collects Barrowman's,
Hoerner's (Fluid-Dynamic Drag, 1965) and Stoney's (NACA) relations. With A_ref = pi d_max^2 / 4:

* **Skin friction** (Sec. 3.4.2): turbulent flat plate C_f = 1 / (1.50 ln Re - 5.6)^2 (Eq. 3.78),
  Re = rho v L / mu(T) on the total length L, mu by Sutherland's law (lvmdo.constants); the
  roughness-limited C_f = 0.032 (R_s/L)^0.2 (Eq. 3.80) for Re above the roughness's critical value;
  compressibility factors (1 - 0.1 M^2) subsonic (3.82), (1 + 0.15 M^2)^-0.58 turbulent and
  1/(1 + 0.18 M^2) rough supersonic (3.83, 3.84); the larger corrected value is used (Sec.
  3.4.2); C_D,f = C_fc (1 + 1/(2 f_B)) A_wet / A_ref (3.85), f_B = L / d_max.
* **Nose / fairing pressure and wave drag** (Sec. 3.4.3, App. B.2, B.4, B.5): half-apex angle
  tan eps = d / (2 l); supersonic (M >= 1.3) 2.1 sin^2 eps + 0.5 sin eps / sqrt(M^2 - 1) (B.4,
  Hoerner); C_D(M=1) = sin eps (B.6) with slope 4/(gamma+1) (1 - C_D(1)/2) (B.5); a cubic
  between M = 1 and 1.3 matching values and slopes (B.2: "polynomial interpolation"); subsonic
  a M^b + 0.8 sin^2 phi (3.86, 3.87), phi the joint angle (eps for a cone, 0 for a tangent ogive),
  a, b fitted to the M = 1 value and slope. A tangent ogive has the cone's transonic and
  supersonic drag (B.8 with shape parameter 1: factor 1.0). This piece carries the transonic
  drag rise of the forebody.
* **Flares (shoulders)**: the nose relations of a cone with the flare's angle, on the annulus
  (A_aft - A_fore) (Sec. 3.4.3 "Shoulder pressure drag").
* **Boattails**: C_base(M) f(gamma) on the annulus (A_fore - A_aft), gamma = l / (d_fore - d_aft),
  f = 1 below gamma = 1 and 0 above 3 (Eq. 3.88, Hoerner's wedge data).
* **Base drag** (Sec. 3.4.5, Eq. 3.94): C_base = 0.12 + 0.13 M^2 (M < 1), 0.25 / M (M > 1) on the
  base area; **jet on** (motor burning): on the base area less the nozzle exit area (Sec. 3.4.5,
  after its ref. [18]: "subtracting the area of the thrusting motors from the base reference
  area"; the same form as Fleeman's powered base drag (1 - A_e/S_ref) 0.25/M).

Smoothness (C^1 in Mach and in the geometry; where this departs from the textbook's piecewise
forms): the compressibility factors and C_base switch from their subsonic to their supersonic
forms by a cubic smoothstep over 0.9 <= M <= 1.1 instead of at M = 1 (C_base's two forms meet
at M = 1 with slopes 0.26 and -0.25: a kink; the friction factors jump by 2 %); max(turbulent,
rough) is a smooth max within 5e-6 of C_f; Re has the smooth floor sqrt(Re^2 + 1e4^2) (OpenRocket
holds C_f constant below Re = 1e4); the boattail's linear ramp in gamma is a smoothstep between
gamma = 1 and 3 (same end points, same value 1/2 at gamma = 2). The nose's three Mach pieces are
C^1 by construction. The reference diameter is the largest diameter (not differentiable where
two sections' diameters tie).

Not modelled: protuberances (raceways, antennas), fins, angle-of-attack effects, plume-induced
separation; the boattail and flare relations are subsonic data used at all Mach numbers
(OpenRocket warns of the same). Derivatives are exact (forward mode, lvmdo.aero.forward).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lvmdo.aero import forward as fw
from lvmdo.constants import GAMMA_AIR, SUTHERLAND_BETA, SUTHERLAND_S

__all__ = ["Section", "BodyGeometry", "zero_lift_drag", "sutherland_viscosity", "NODE_INPUTS",
           "DEFAULT_ROUGHNESS"]

#: Surface roughness height R_s (m): "paint in aircraft mass production", 20 um (OpenRocket
#: Table 3.2, after Hoerner p. 5-3).
DEFAULT_ROUGHNESS = 20e-6
#: the Mach window of the subsonic -> supersonic blends (friction factors, base drag)
BLEND_MACH = (0.9, 1.1)
#: lower end of the supersonic cone relation (B.4) and of the M = 1..1.3 cubic
M_SUP = 1.3
#: low-Reynolds floor (OpenRocket: C_f constant below 1e4) and smooth-max width of C_f
RE_FLOOR = 1.0e4
CF_DELTA = 1.0e-5
#: the per-node flight-condition inputs, in this order
NODE_INPUTS = ("mach", "rho", "v_rel_mag", "T")

KINDS = ("nose", "cylinder", "transition")
NOSE_SHAPES = ("ogive", "cone")


@dataclass(frozen=True)
class Section:
    """One body section, nose first. ``length`` (m); ``diameter`` (m) is the aft diameter of a
    ``nose`` or ``transition``; a ``cylinder`` has the diameter of the section before it
    (``diameter`` None). ``shape``: "ogive" (tangent ogive) or "cone", for the nose."""

    name: str
    kind: str
    length: float
    diameter: float | None = None
    shape: str = "ogive"

    def parameters(self):
        """This section's parameter names: ``<name>_length`` and, unless a cylinder,
        ``<name>_diameter``."""
        return [f"{self.name}_length"] + ([] if self.kind == "cylinder" else [f"{self.name}_diameter"])


@dataclass(frozen=True)
class BodyGeometry:
    """Explicit SI geometry: ``sections`` nose first, the base is the last section's aft end;
    ``nozzle_exit_area`` (m^2) for the jet-on base drag; ``roughness`` R_s (m)."""

    sections: tuple
    nozzle_exit_area: float = 0.0
    roughness: float = DEFAULT_ROUGHNESS

    def __post_init__(self):
        secs = tuple(self.sections)
        object.__setattr__(self, "sections", secs)
        if not secs or secs[0].kind != "nose":
            raise ValueError("body geometry: the first section must be the nose")
        names = [s.name for s in secs]
        if len(set(names)) != len(names):
            raise ValueError(f"body geometry: section names must be unique, got {names}")
        for s in secs:
            if s.kind not in KINDS:
                raise ValueError(f"section {s.name!r}: kind must be one of {KINDS}, got {s.kind!r}")
            if s.kind == "nose" and s.shape not in NOSE_SHAPES:
                raise ValueError(f"section {s.name!r}: nose shape must be one of {NOSE_SHAPES}")
            if s.kind == "cylinder" and s.diameter is not None:
                raise ValueError(f"section {s.name!r}: a cylinder takes the diameter of the section before it")
        if any(s.kind == "nose" for s in secs[1:]):
            raise ValueError("body geometry: only the first section is a nose")
        check_values(self, self.values())
        if self.roughness <= 0.0:
            raise ValueError("body geometry: roughness must be > 0")

    def parameter_names(self):
        """Names of the geometry parameters: each section's, then ``nozzle_exit_area``."""
        return [p for s in self.sections for p in s.parameters()] + ["nozzle_exit_area"]

    def values(self):
        """The parameter values in :meth:`parameter_names` order."""
        out = []
        for s in self.sections:
            out.append(float(s.length))
            if s.kind != "cylinder":
                out.append(float(s.diameter))
        return out + [float(self.nozzle_exit_area)]

    def layout(self):
        """((name, kind, shape), ...): the structure, without the numbers."""
        return tuple((s.name, s.kind, s.shape) for s in self.sections)


def check_values(geom, values, exit_area=True):
    """ValueError unless lengths and diameters are > 0, transitions change the diameter and (if
    ``exit_area``) the nozzle exit area is within the base."""
    vals = dict(zip(geom.parameter_names(), values))
    for name, v in vals.items():
        if name != "nozzle_exit_area" and not v > 0.0:
            raise ValueError(f"body geometry: {name} must be > 0, got {v}")
    d = None
    for s in geom.sections:
        if s.kind == "transition" and abs(vals[f"{s.name}_diameter"] - d) <= 1e-9 * d:
            raise ValueError(f"section {s.name!r}: a transition must change the diameter (use a cylinder)")
        if s.kind != "cylinder":
            d = vals[f"{s.name}_diameter"]
    a_base = math.pi * d * d / 4.0
    if exit_area and not 0.0 <= vals["nozzle_exit_area"] <= a_base:
        raise ValueError(f"body geometry: nozzle_exit_area must be within [0, {a_base:.4g}] m^2 (the base), "
                         f"got {vals['nozzle_exit_area']}")


def sutherland_viscosity(T):
    """Dynamic viscosity mu = beta T^1.5 / (T + S) (Pa s) of air, Sutherland's law with the US
    Standard Atmosphere 1976 constants (lvmdo.constants); works on arrays and Fwd values."""
    return SUTHERLAND_BETA * T ** 1.5 / (T + SUTHERLAND_S)


def _blend(mach, sub, sup):
    w = fw.smoothstep(mach, *BLEND_MACH)
    return sub + w * (sup - sub)


def base_coefficient(mach):
    """C_base(M): 0.12 + 0.13 M^2 subsonic, 0.25/M supersonic (OpenRocket Eq. 3.94, after its ref.
    [18]), blended over BLEND_MACH."""
    ms = fw.where(mach.v > 0.5, mach, mach * 0.0 + 0.5)  # 0.25/M is used only above M = 0.9
    return _blend(mach, 0.12 + 0.13 * mach * mach, 0.25 / ms)


def cone_pressure_drag(mach, sin_eps, sin_phi):
    """Pressure/wave drag of a nose (or flare) of half-apex angle eps and joint angle phi
    (OpenRocket App. B.2, B.5; Eqs. 3.86, 3.87, B.4-B.6), C^1 in M, on its own base area."""
    g = 2.0 / (GAMMA_AIR + 1.0)
    c0 = 0.8 * sin_phi * sin_phi
    c1 = sin_eps
    c1p = 2.0 * g * (1.0 - 0.5 * c1)
    s2 = sin_eps * sin_eps
    # supersonic (B.4) at M >= 1.3
    msup = fw.where(mach.v >= M_SUP, mach, mach * 0.0 + M_SUP)
    beta = fw.sqrt(msup * msup - 1.0)
    sup = 2.1 * s2 + 0.5 * sin_eps / beta
    # its value and slope at M = 1.3 (the cubic's right end)
    b13 = math.sqrt(M_SUP ** 2 - 1.0)
    p1 = 2.1 * s2 + sin_eps * (0.5 / b13)
    m1 = sin_eps * (-0.5 * M_SUP / b13 ** 3)
    # cubic Hermite on [1, 1.3]
    h = M_SUP - 1.0
    t = fw.where((mach.v > 1.0) & (mach.v < M_SUP), (mach - 1.0) * (1.0 / h), mach * 0.0)
    t2 = t * t
    t3 = t2 * t
    trans = ((2.0 * t3 - 3.0 * t2 + 1.0) * c1 + (t3 - 2.0 * t2 + t) * (h * c1p)
             + (-2.0 * t3 + 3.0 * t2) * p1 + (t3 - t2) * (h * m1))
    # subsonic a M^b + c0, a + c0 = c1, a b = c1p
    a = c1 - c0
    b = c1p / a
    msub = fw.where((mach.v > 1e-6) & (mach.v <= 1.0), mach, mach * 0.0 + 1e-6)
    sub = a * msub ** b + c0
    return fw.where(mach.v >= M_SUP, sup, fw.where(mach.v > 1.0, trans, sub))


def _nose_wetted_area(length, radius, shape):
    if shape == "cone":
        return math.pi * radius * fw.sqrt(radius * radius + length * length)
    rho_o = (radius * radius + length * length) / (2.0 * radius)  # tangent ogive radius
    return 2.0 * math.pi * rho_o * (length - (rho_o - radius) * fw.asin(length / rho_o))


def _model(layout, par, flight, jet_on, roughness):
    """Build-up on Fwd values: ``par`` maps parameter names to Fwd, ``flight`` the NODE_INPUTS."""
    mach, rho, vel, temp = (flight[k] for k in NODE_INPUTS)
    lengths, diams, fore = [], [], []
    d_prev = None
    for name, kind, _ in layout:
        lengths.append(par[f"{name}_length"])
        d = d_prev if kind == "cylinder" else par[f"{name}_diameter"]
        fore.append(d_prev)
        diams.append(d)
        d_prev = d
    d_max = fw.pick_max(diams)
    a_ref = (math.pi / 4.0) * d_max * d_max
    length = lengths[0]
    for ln in lengths[1:]:
        length = length + ln

    # skin friction (Sec. 3.4.2)
    wet = 0.0
    for (name, kind, shape), ln, d, d0 in zip(layout, lengths, diams, fore):
        if kind == "nose":
            wet = wet + _nose_wetted_area(ln, 0.5 * d, shape)
        elif kind == "cylinder":
            wet = wet + math.pi * d * ln
        else:
            dr = 0.5 * (d - d0)
            wet = wet + 0.5 * math.pi * (d0 + d) * fw.sqrt(ln * ln + dr * dr)
    reynolds = rho * vel * length / sutherland_viscosity(temp)
    re_eff = fw.sqrt(reynolds * reynolds + RE_FLOOR ** 2)
    cf_turb = 1.0 / (1.50 * fw.log(re_eff) - 5.6) ** 2
    cf_rough = 0.032 * (roughness / length) ** 0.2
    m2 = mach * mach
    sub = 1.0 - 0.1 * m2
    cf_c = fw.smooth_max(cf_turb * _blend(mach, sub, (1.0 + 0.15 * m2) ** -0.58),
                         cf_rough * _blend(mach, sub, 1.0 / (1.0 + 0.18 * m2)), CF_DELTA)
    cd_friction = cf_c * (1.0 + 0.5 * d_max / length) * wet / a_ref

    # pressure / wave drag of the nose, flares and boattails (Sec. 3.4.3)
    c_base = base_coefficient(mach)
    cd_pressure = mach * 0.0
    for (name, kind, shape), ln, d, d0 in zip(layout, lengths, diams, fore):
        if kind == "nose":
            sin_eps = fw.sin(fw.atan(0.5 * d / ln))
            sin_phi = sin_eps if shape == "cone" else sin_eps * 0.0
            cd_pressure = cd_pressure + cone_pressure_drag(mach, sin_eps, sin_phi) * (d * d) / (d_max * d_max)
        elif kind == "transition" and d.v[0] > d0.v[0]:  # flare
            sin_eps = fw.sin(fw.atan(0.5 * (d - d0) / ln))
            cd_pressure = cd_pressure + cone_pressure_drag(mach, sin_eps, sin_eps) * (d * d - d0 * d0) / (d_max * d_max)
        elif kind == "transition":  # boattail
            gam = ln / (d0 - d)
            f = 1.0 - fw.smoothstep(gam, 1.0, 3.0)
            cd_pressure = cd_pressure + c_base * f * (d0 * d0 - d * d) / (d_max * d_max)

    # base drag (Sec. 3.4.5), jet on: base area less the nozzle exit area
    a_base = (math.pi / 4.0) * diams[-1] * diams[-1]
    if jet_on:  # less the nozzle exit, not below zero (a nozzle wider than the base: no base drag)
        a_base = a_base - par["nozzle_exit_area"]
        a_base = fw.where(a_base.v > 0.0, a_base, a_base * 0.0)
    cd_base = c_base * a_base / a_ref
    cd = cd_friction + cd_pressure + cd_base
    return {"cd": cd, "cd_friction": cd_friction, "cd_pressure": cd_pressure, "cd_base": cd_base,
            "s_ref": a_ref, "reynolds": reynolds, "length": length, "wetted_area": wet}


def zero_lift_drag(geom, mach, rho, v_rel_mag, T, *, jet_on=False, values=None, jac=False):
    """C_A0 of ``geom`` (:class:`BodyGeometry`) at the flight conditions (arrays broadcast to
    (n,): Mach, density kg/m^3, air-relative speed m/s, temperature K), coast (``jet_on`` False)
    or burning. ``values`` overrides the geometry's parameter values (same order; each a scalar or
    an (n,) array, per node; the checks read the first node's).

    Returns ``(cd, parts, partials)``: ``parts`` has cd_friction, cd_pressure, cd_base, s_ref
    (m^2), reynolds, length (m), wetted_area (m^2), all (n,); ``partials`` (None unless ``jac``)
    maps each output of ``parts`` and "cd" to {input name: (n,) derivative} over NODE_INPUTS and
    the geometry's parameter names.
    """
    if values is not None and any(np.iscomplexobj(v) for v in values) or \
            any(np.iscomplexobj(v) for v in (mach, rho, v_rel_mag, T)):
        return _complex_step(geom, mach, rho, v_rel_mag, T, jet_on, values, jac)
    vals = geom.values() if values is None else [np.asarray(v, float) for v in values]
    # the exit area is checked by BodyGeometry; here (an optimizer's iterate) a nozzle wider than
    # the base leaves no base area (below)
    check_values(geom, [float(np.ravel(v)[0]) for v in vals], exit_area=False)
    names = geom.parameter_names()
    flight = np.broadcast_arrays(*[np.atleast_1d(np.asarray(x, float)) for x in (mach, rho, v_rel_mag, T)])
    n = flight[0].shape[0]
    if np.any(flight[0] < 0.0) or np.any(flight[1] < 0.0) or np.any(flight[3] <= 0.0):
        raise ValueError("zero_lift_drag: Mach and density must be >= 0 and the temperature > 0")
    xs = fw.variables(list(flight) + [np.broadcast_to(v, (n,)) for v in vals])
    flight_vars = dict(zip(NODE_INPUTS, xs[:4]))
    out = _model(geom.layout(), dict(zip(names, xs[4:])), flight_vars, jet_on, geom.roughness)
    parts = {k: out[k].v for k in out if k != "cd"}
    if not jac:
        return out["cd"].v, parts, None
    keys = list(NODE_INPUTS) + names
    partials = {k: {w: out[k].d[:, i] for i, w in enumerate(keys)} for k in out}
    return out["cd"].v, parts, partials


def _complex_step(geom, mach, rho, v_rel_mag, T, jet_on, values, jac):
    """Complex inputs (an OpenMDAO complex-step check through the ascent ODE): the forward-mode
    derivatives at the real parts give f(x + i h) = f(x) + i h f'(x) to round-off, which is
    what the complex step evaluates (the build-up's branches and clips are not complex-safe)."""
    flight = (mach, rho, v_rel_mag, T)
    vals = geom.values() if values is None else list(values)
    real = [np.real(v) for v in vals]
    cd, parts, pd = zero_lift_drag(geom, *(np.real(x) for x in flight), jet_on=jet_on, values=real, jac=True)
    imag = dict(zip(NODE_INPUTS, (np.imag(x) for x in flight)))
    imag.update(zip(geom.parameter_names(), (np.imag(v) for v in vals)))

    def step(key, val):
        return val + 1j * sum(pd[key][w] * imag[w] for w in imag)

    return step("cd", cd), {k: step(k, v) for k, v in parts.items()}, (pd if jac else None)
