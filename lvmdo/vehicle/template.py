"""A launch vehicle from requirements and an architecture (issue 23 item 1): the design study of
one architecture, built instead of read from a vehicle file.

An architecture is a list of stages, bottom first: ``solid`` stages (a propellant of the catalog,
a case material) and, optionally on top, a ``liquid`` stage of the motor catalog (a
``type = "liquid"`` file, e.g. Vega's AVUM). :func:`template_study` turns the requirement (payload,
fairing, target orbit, launch site, path limits: the architecture study's own tables) and one
architecture into a ``kind = "design"`` study dict:

* **Technology of a solid stage** by its position among the solids (Vega's motors: thesis Table
  4.5 and lvmdo/propulsion/data/public_motors.toml): nozzle expansion ratio 16 / 25 / 56, MEOP
  9.5 / 9.5 / 6.7 MPa, nozzle efficiency η_F 0.9625 / 0.9585 / 0.9418 (the values with which
  HTPB 1912's CEA c* gives the thesis's Isp at those ratios, studies/design_vega_peo_coupled_motors
  .toml); the third value for every further stage. Vacuum Isp = η_F C_F,vac(ε) c* / g0 of the
  propellant (:mod:`lvmdo.propulsion.ballistics`).
* **Structure of a solid stage** from its size: the motor's inert mass (case of the chosen
  material at the MEOP, insulation, nozzle, other: :mod:`lvmdo.propulsion.motor_mass`) and the
  stage's interstage, skirts, TVC and wiring (:func:`lvmdo.geometry.vehicle.solid_vehicle`), for a
  case of fineness L/D = 2.5 (P80: 2.5, Zefiro 23: 2.7), a 90 s burn at 0.8 MEOP. The design
  sizes each stage by the power-law MER m_s = a m_p^b through that structure at 0.7 and 1.4 times
  the reference propellant (``structural_mer``), so a stage's structure scales with it.
* **A liquid stage** is the catalog stage as flown (its propellant, structure, engine), not
  resized: the upper module on the designed solids, flown to the transfer orbit with its budget
  (as the Vega designs, thesis Sec 5.1.3 item 7).
* **Nozzle exit**: a solid's sea-level thrust is T_vac − p A_e with the exit area of its reference
  motor (ε × the throat of the 90 s burn at 0.8 MEOP; a catalog motor's own), fixed while the
  design varies the thrust, as the Vega designs keep the vehicle's.
* **Reference sizing** (thesis Fig 5.12): minimum-GLOM Lagrange staging (Eq 3.39) of the solid
  stages for the ΔV of the budget (Eq 3.24, App C.2 loss fits at lift-off T/W 1.6) less the liquid
  stage's own ideal ΔV, iterated with the structure until every ε settles (ε depends on m_p).
* **Phases**: the solids burn one after the other (each dropped at its burnout), the fairing at
  the end of the second burn (of the first when there is one solid); then an all-solid vehicle
  coasts and burns its last stage into the target orbit (Taurus's sequence, thesis Sec 4.4), and a
  vehicle with a liquid stage flies that stage to the transfer orbit whose apogee is the target.
  Drag: the first burn on the generic full-vehicle C_D curve (components/aero/vega_full.toml, the
  OpenTsiolkovsky sample), the second on the upper-composite curve, each on this vehicle's
  largest cross-section; the rest in vacuum.
* **Design**: coupled, constant or shaped thrust (:data:`SHAPED`: the Vega shaped design's
  segments and thrust ratios, every knot within the constant design's thrust bounds), solved
  constant first (Sec 5.2.2.2: fixed 90 s burns without path limits, re-staged); each solid's
  burn time within [60, 120] s (the last solid of an all-solid vehicle [40, 120] s) and its
  thrust within [0.3, 3] × the reference thrust m_p Isp g0 / 90 s (the first stage at least
  lift-off T/W 1.2 of the reference GLOM).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lvmdo.constants import G0
from lvmdo.errors import StudyError
from lvmdo.geometry.vehicle import SolidStage, solid_vehicle
from lvmdo.propulsion.ballistics import thrust_coefficient
from lvmdo.propulsion.motor_mass import CASE_MATERIALS, VOLUMETRIC_LOADING
from lvmdo.propulsion.motors import load_motor
from lvmdo.propulsion.propellants import propellant, propellant_names
from lvmdo.staging import optimal_staging
from lvmdo.staging.budget import delta_v_budget
from lvmdo.vehicle.ideal import stage_delta_v

#: the solid technology by position among the solid stages (Vega's P80, Zefiro 23, Zefiro 9): nozzle
#: expansion ratio, MEOP (Pa), nozzle efficiency (studies/design_vega_peo_coupled_motors.toml)
SOLID_POSITIONS = ((16.0, 9.5e6, 0.9625), (25.0, 9.5e6, 0.9585), (56.0, 6.7e6, 0.9418))
#: case fineness L/D of the reference motor (P80 2.5, Zefiro 23 2.7) and its burn time (s)
CASE_FINENESS = 2.5
BURN_TIME = 90.0
#: lift-off T/W of the budget's loss fits (App C.2) and the first stage's least T/W
LIFTOFF_TW = 1.6
LIFTOFF_TW_MIN = 1.2
#: the designed thrust range, times the reference thrust
THRUST_RANGE = (0.3, 3.0)
#: the staging <-> structure fixed point: passes at most, and the change of every ε at the end
FIXED_POINT_ITER = 60
FIXED_POINT_TOL = 1e-11
#: shaped thrust (segments, T_max/T_min) of the first solid and of the others: the Vega shaped design's
#: (studies/design_vega_peo_coupled_shaped.toml, thesis Sec 5.2.1 and Table 5.6)
SHAPED = ((15, 1.5), (3, 2.2))
#: perigee floor of the transfer orbit a liquid upper stage flies to (as the Vega designs)
TRANSFER_PERIGEE_MIN = 150e3


@dataclass(frozen=True)
class StageChoice:
    """One stage of an architecture: ``kind`` solid or liquid; ``propellant`` and ``case_material``
    (solid) or ``motor`` (liquid: a catalog file of type liquid)."""

    kind: str
    propellant: str = "HTPB1912"
    case_material: str = "carbon_epoxy"
    motor: str | None = None

    def label(self) -> str:
        if self.kind == "liquid":
            return self.motor
        return f"solid as {self.motor}" if self.motor else f"solid {self.propellant} {self.case_material}"

    @property
    def known(self) -> bool:
        """A solid of a catalog motor: its Isp and structural ratio are that stage's (thesis data)."""
        return self.kind == "solid" and self.motor is not None


@dataclass(frozen=True)
class SolidTech:
    isp: float  # s, vacuum
    eps_nozzle: float
    meop: float  # Pa
    eta_f: float


def solid_technology(prop_name: str, position: int, motor: str | None = None) -> SolidTech:
    """Vacuum Isp of a solid at ``position`` (0: first solid) from its propellant (module
    docstring), or the catalog ``motor``'s."""
    eps, meop, eta = SOLID_POSITIONS[min(position, len(SOLID_POSITIONS) - 1)]
    if motor is not None:
        return SolidTech(load_motor(motor).isp_vac, eps, meop, eta)
    prop = propellant(prop_name)
    c_f = float(thrust_coefficient(eps, prop.gamma, 0.8 * meop)[0])
    return SolidTech(eta * c_f * prop.c_star / G0, eps, meop, eta)


def _solid_stages(solids, m_p):
    """:class:`SolidStage` inputs of the solids with propellant masses ``m_p`` (kg)."""
    out = []
    for k, (choice, tech) in enumerate(solids):
        prop = propellant(choice.propellant)
        volume = m_p[k] / (prop.rho_p * VOLUMETRIC_LOADING)
        dia = (4.0 * volume / (math.pi * CASE_FINENESS)) ** (1.0 / 3.0)
        mdot = m_p[k] / BURN_TIME
        throat = mdot * prop.c_star / (0.8 * tech.meop)  # p_c A_t = mdot c*
        exit_d = math.sqrt(4.0 * tech.eps_nozzle * throat / math.pi)
        motor = {"meop": tech.meop, "diameter": dia, "length": 1.0, "throat_area": throat, "eps": tech.eps_nozzle,
                 "propellant_mass": m_p[k], "burn_time": BURN_TIME, "material": choice.case_material}
        out.append(SolidStage(motor, exit_d, tech.isp, prop.rho_p))
    return out


def known_ratio(choice: StageChoice) -> float:
    """ε = m_s / (m_s + m_p) of a catalog motor's stage (its stage structural mass, thesis data)."""
    m = load_motor(choice.motor)
    return m.stage_structural_mass / (m.stage_structural_mass + m.propellant_mass)


def solid_dry_masses(solids, m_p, top_diameter: float, fairing: tuple) -> np.ndarray:
    """Dry masses (kg) of the solid stages (bottom first) with propellant ``m_p``: motor inert +
    interstage / skirts + TVC + wiring (:func:`lvmdo.geometry.vehicle.solid_vehicle`); a catalog
    motor's stage at its own structural ratio."""
    dry = np.array(solid_vehicle(_solid_stages(solids, m_p), top_diameter, 0.0, fairing)["dry"], float)
    for k, (choice, _) in enumerate(solids):
        if choice.known:
            e = known_ratio(choice)
            dry[k] = e / (1.0 - e) * m_p[k]
    return dry


def _liquid(choice):
    """(name, propellant, structure, Isp, thrust, exit area, diameter, max burn) of a catalog liquid stage."""
    m = load_motor(choice.motor)
    if m.kind != "liquid":
        raise ValueError(f"motor '{choice.motor}' is a {m.kind} motor, not a liquid stage")
    return m


def _fairing_shape(diameter: float) -> tuple:
    """A fairing (diameter, cylinder, cone) of ``diameter`` for the drag and the stack: cylinder
    1.4 D, a 20° cone (the sizing rule of lvmdo.geometry.shapes), for the body's length only."""
    return (diameter, 1.4 * diameter, 0.5 * diameter / math.tan(math.radians(20.0)))


def reference_sizing(requirement: dict, stages: list[StageChoice], delta_v: float) -> dict:
    """The reference vehicle of an architecture: per solid its Isp, m_p, m_s and diameter, the
    liquid stage's, GLOM, and the ideal GLOM (the staging's, Ch. 3). Raises ValueError when the
    staging has no solution (the ΔV beyond the stages' exhaust velocities)."""
    solids = [(c, solid_technology(c.propellant, k, c.motor)) for k, c in
              enumerate([s for s in stages if s.kind == "solid"])]
    if not solids:
        raise ValueError("an architecture needs at least one solid stage (the launcher's first stage)")
    if any(s.kind == "liquid" for s in stages[:-1]):
        raise ValueError("a liquid stage is the top stage only")
    liquid = _liquid(stages[-1]) if stages[-1].kind == "liquid" else None
    payload = requirement["payload_mass"]
    fairing_m = requirement["fairing_mass"]
    top = payload + fairing_m  # the fairing drops early; the staging carries it on top (conservative)
    dv_solid = delta_v
    if liquid is not None:
        m_up = liquid.propellant_mass + liquid.stage_structural_mass
        dv_up = float(stage_delta_v([liquid.isp_vac], [liquid.propellant_mass], [liquid.stage_structural_mass],
                                    payload, [0.0])[0])
        dv_solid -= dv_up
        top += m_up
    isp = [t.isp for _, t in solids]
    eps = [0.09] * len(solids)  # first pass: Vega's ratio class; the structure then replaces it
    top_d = liquid.stage_diameter if liquid is not None and liquid.stage_diameter else None
    m_p = None
    for _ in range(FIXED_POINT_ITER):
        res = optimal_staging(isp, eps, top, dv_solid)
        m_p = [float(x) for x in res.propellant_mass]
        if not all(math.isfinite(x) and x > 0 for x in m_p):
            raise ValueError(f"the staging of {len(solids)} solid stage(s) cannot give {dv_solid:.0f} m/s")
        sized = _solid_stages(solids, m_p)
        dias = [s.motor["diameter"] for s in sized]
        fair = _fairing_shape(max(top_d or 0.0, requirement.get("fairing_diameter") or 0.0, dias[-1]))
        dry = solid_dry_masses(solids, m_p, top_d or dias[-1], fair)
        new = [float(d / (d + p)) for d, p in zip(dry, m_p)]
        done = max(abs(a - b) for a, b in zip(new, eps)) < FIXED_POINT_TOL
        eps = new
        if done:
            break
    else:
        raise ValueError(f"the sizing of the structure did not settle in {FIXED_POINT_ITER} passes")
    ideal = float(sum(m_p) + sum(dry) + top)
    # the nozzle exit of the reference motor (its thrust at sea level is T_vac - p0 A_e), a catalog motor's own
    exits = [load_motor(c.motor).exit_area if c.known else math.pi * st.exit_diameter ** 2 / 4.0
             for (c, _), st in zip(solids, sized)]
    return {"exit_areas": [float(a) for a in exits], "solids": solids, "liquid": liquid, "m_p": m_p,
            "m_s": [float(x) for x in dry], "eps": eps,
            "diameters": dias, "top_diameter": top_d or dias[-1], "fairing": fair, "glom_ideal": ideal,
            "delta_v": delta_v, "delta_v_solids": dv_solid}


def structural_mer(solids, k: int, m_p: list, top_diameter: float, fairing) -> tuple[float, float]:
    """(a, b) of m_s = a m_p^b for solid ``k`` through its dry mass at 0.7 and 1.4 m_p (the others fixed)."""
    lo, hi = list(m_p), list(m_p)
    lo[k], hi[k] = 0.7 * m_p[k], 1.4 * m_p[k]
    d_lo = solid_dry_masses(solids, lo, top_diameter, fairing)[k]
    d_hi = solid_dry_masses(solids, hi, top_diameter, fairing)[k]
    b = math.log(d_hi / d_lo) / math.log(2.0)
    return float(d_lo / lo[k] ** b), float(b)


def _pair(v, unit):
    return [float(v), unit]


def template_study(base: dict, requirement: dict, stages: list[StageChoice], name: str,
                   thrust_model: str = "constant") -> dict:
    """The design study dict of one architecture. ``base``: the architecture study's tables that
    every design keeps (launch, environment, target, driver, guess); ``requirement`` SI:
    payload_mass, fairing_mass, target perigee/apogee altitudes and inclination for the budget,
    latitude, optional fairing_diameter, path limits (q_max, alpha_max, axial_accel_max);
    ``thrust_model`` of the solids: constant, or shaped (:data:`SHAPED`)."""
    budget = delta_v_budget(requirement["perigee_altitude"], requirement["apogee_altitude"], requirement["inc"],
                            requirement["latitude"], thrust_to_weight=LIFTOFF_TW)
    ref = reference_sizing(requirement, stages, budget.total)
    solids, liquid = ref["solids"], ref["liquid"]
    n_s = len(solids)
    vstages, dstages = [], []
    for k, ((choice, tech), mp, ms) in enumerate(zip(solids, ref["m_p"], ref["m_s"])):
        sname = f"s{k + 1}"
        vstages.append({"name": sname, "propellant_mass": _pair(mp, "kg"), "structural_mass": _pair(ms, "kg"),
                        "isp": _pair(tech.isp, "s"), "exit_area": _pair(ref["exit_areas"][k], "m**2")})
        t_ref = mp * tech.isp * G0 / BURN_TIME
        lo, hi = THRUST_RANGE[0] * t_ref, THRUST_RANGE[1] * t_ref
        if k == 0:  # at least T/W 1.2 at lift-off with the reference GLOM
            glom_ref = ref["glom_ideal"]
            lo = max(lo, LIFTOFF_TW_MIN * glom_ref * G0)
            hi = max(hi, 2.0 * lo)
        last_solid_direct = liquid is None and k == n_s - 1
        ds = {"name": sname, "burn_time_bounds": [[40.0 if last_solid_direct else 60.0, 120.0], "s"],
              "thrust_bounds": [[lo, hi], "N"]}
        if thrust_model == "shaped":  # every knot within the same bounds, the slopes scaled by their top
            segments, ratio = SHAPED[min(k, 1)]
            ds.update(thrust_model="shaped", segments=segments, thrust_max=[hi, "N"], thrust_ratio_max=ratio)
        if choice.known:  # a catalog stage's own ratio (the vehicle stage's, by default)
            ds["structural_ratio"] = known_ratio(choice)
        else:
            a, b = structural_mer(solids, k, ref["m_p"], ref["top_diameter"], ref["fairing"])
            ds["structural_mer"] = {"a": a, "b": b}
        dstages.append(ds)
    if liquid is not None:
        vstages.append({"name": "upper", "motor": stages[-1].motor})
    limits = {k: requirement[k] for k in ("q_max", "alpha_max", "axial_accel_max") if requirement.get(k) is not None}
    d_ref = max(max(ref["diameters"]), ref["fairing"][0])
    phases = []
    for k in range(n_s):
        ph = {"name": f"b{k + 1}", "burn": {f"s{k + 1}": 1}, "jettison": {f"s{k + 1}": 1},
              "segments": 8 if k == 0 else 6}
        cons = {}
        if k < 2 and (k < n_s - 1 or liquid is not None):  # the first two burns with drag
            ph["cd_table"] = "vega_full" if k == 0 else "vega_upper"
            ph["reference_area"] = _pair(math.pi * (d_ref if k == 0 else max(ref["diameters"][1:] + [ref["fairing"][0]]))
                                         ** 2 / 4.0, "m**2")
            cons.update({f: v for f, v in limits.items()})
        else:
            ph["aero"] = False
            if "axial_accel_max" in limits:
                cons["axial_accel_max"] = limits["axial_accel_max"]
        if cons:
            ph["constraints"] = cons
        phases.append(ph)
    fairing_at = 1 if n_s >= 2 else 0
    if liquid is None:  # the last solid: a coast, then its burn into the orbit (Taurus)
        last = phases.pop()
        last.pop("jettison")
        fairing_at = min(fairing_at, len(phases) - 1) if phases else None
        phases.append({"name": "coast", "duration_bounds": [[10.0, 2000.0], "s"], "aero": False, "segments": 6})
        phases.append(last)
        if fairing_at is None:
            fairing_at = len(phases) - 2  # one solid: the fairing drops in the coast
    else:  # the liquid stage to the transfer orbit, with its budget (Vega designs, Sec 5.1.3 item 7)
        phases.append({"name": "upper", "burn": {"upper": 1}, "aero": False, "segments": 8,
                       "duration_bounds": [[1.0, float(liquid.burn_time)], "s"],
                       "orbit": {"apogee_at_target": True, "perigee_altitude_min": _pair(TRANSFER_PERIGEE_MIN, "m")}})
    if requirement["fairing_mass"] > 0.0:  # no fairing mass: none to drop
        phases[fairing_at]["jettison_fairing"] = True
    vehicle = {"payload_mass": _pair(requirement["payload_mass"], "kg"),
               "fairing_mass": _pair(requirement["fairing_mass"], "kg"), "stages": vstages}
    if liquid is not None:
        vehicle["budget"] = {"stage": "upper"}
    out = {k: v for k, v in base.items() if k in ("launch", "environment", "target", "driver", "guess")}
    # Fig 5.12 / Sec 5.2.2.2: a constant-thrust NLP of fixed 90 s burns without path limits first, the
    # staging solved again for the ΔV it achieves, then the design from that vehicle (from the staging guess
    # alone the Vega-class constant design stopped at a 14 % heavier point)
    out["solve"] = {"strategy": "constant_first"}
    if liquid is not None:  # flown to the transfer orbit: the target gives its plane and apoapsis radius only
        # (its tolerances act on the all-solid architectures' direct insertion only: docs/architecture_search.md)
        out["target"] = {k: v for k, v in out["target"].items()
                         if k in ("a", "e", "perigee_altitude", "apogee_altitude", "inc", "raan")}
    out.update({"study": {"name": name, "kind": "design",
                          "description": "architecture " + " / ".join(s.label() for s in stages)},
                "vehicle": vehicle, "phases": phases,
                "design": {"approach": "coupled", "payload_mass": _pair(requirement["payload_mass"], "kg"),
                           "stages": dstages}})
    out["_reference"] = {"glom_ideal": ref["glom_ideal"], "m_p": ref["m_p"], "m_s": ref["m_s"], "eps": ref["eps"],
                         "isp": [t.isp for _, t in solids], "diameters": ref["diameters"],
                         "exit_areas": ref["exit_areas"],
                         "delta_v": ref["delta_v"], "delta_v_solids": ref["delta_v_solids"]}
    return out


def check_choice(where: str, choice: StageChoice, fields: dict | None = None) -> None:
    """StudyError on an unknown propellant, case material or liquid stage; ``fields`` renames the
    field (propellant, case_material, motor) under ``where``."""
    f = {"propellant": "propellant", "case_material": "case_material", "motor": "motor", **(fields or {})}
    if choice.known:
        try:
            m = load_motor(choice.motor)
        except (ValueError, OSError, KeyError, StudyError) as exc:
            msg = exc.problem if isinstance(exc, StudyError) else str(exc).split(" (allowed")[0]
            raise StudyError(f"{where}.{f['motor']}", msg, "a solid motor of the catalog (lvmdo list)") from None
        if m.kind != "solid":
            raise StudyError(f"{where}.{f['motor']}", f"'{choice.motor}' is a {m.kind} stage", "a solid motor of the catalog")
    elif choice.kind == "solid":
        if choice.propellant not in propellant_names():
            raise StudyError(f"{where}.{f['propellant']}", f"'{choice.propellant}' is not in the propellant catalog",
                             ", ".join(propellant_names()))
        if choice.case_material not in CASE_MATERIALS:
            raise StudyError(f"{where}.{f['case_material']}", f"'{choice.case_material}' is not a case material",
                             ", ".join(CASE_MATERIALS))
    else:
        try:
            _liquid(choice)
        except (ValueError, OSError, KeyError, StudyError) as exc:
            msg = exc.problem if isinstance(exc, StudyError) else str(exc).split(" (allowed")[0]
            raise StudyError(f"{where}.{f['motor']}", msg,
                             "a liquid stage of the motor catalog (lvmdo list: motors of type liquid)") from None
