"""The ``[design]`` table of a vehicle-design study (thesis Ch. 5).

A design study is a trajectory study (vehicle, launch, phases, target, path constraints, written
as in ``kind = "trajectory"`` and usually taken from an existing vehicle study by ``[study] base``)
plus this table, which names the stages to design and how:

* ``approach = "coupled"`` (Sec 5.2): one NLP, minimum GLOM, stage propellant masses, thrust levels
  or piecewise-linear thrust shapes and burn times optimized together with the trajectory;
* ``approach = "decoupled"`` (Sec 5.1, Fig 5.1): a loop on ΔV_mission — optimal staging (Ch. 3)
  → constant thrust from the burn times (Eqs 5.1–5.2) → maximum-payload trajectory (Ch. 4) — closed
  by a 1-D solver on max payload − desired payload.

Stage values not given here (Isp, structural ratio) come from the vehicle stage of the same name
(its motor file): "ε and Isp from Vega" (Sec 5.1.3 item 4).
"""
from __future__ import annotations

from typing import Literal

from pydantic import Field

from lvmdo.study.fields import OrderedPair, Quantity, StrictModel


class StructuralMERSpec(StrictModel):
    """A mass-estimating relation m_s = a · m_p^b + c (kg), instead of the structural ratio."""

    a: Quantity(None, gt=0, description="factor a of m_s = a · m_p^b + c (m_p in kg)")
    b: Quantity(None, gt=0, le=2, description="exponent b") = 1.0
    c: Quantity("kg", description="constant c") = 0.0


class MotorDesignSpec(StrictModel):
    """The solid motor of a ``thrust_model = "motor"`` stage (issue 21): its grain, throat,
    expansion ratio, case radius and MEOP are design variables within these bounds (equal bounds fix
    one); thrust, burn time, Isp and propellant come from its burn-back
    (:mod:`lvmdo.propulsion.motor_burnback`), its inert mass from the case, insulation and nozzle
    relations (:mod:`lvmdo.propulsion.motor_mass`)."""

    propellant: str = Field(min_length=1, description="propellant catalog name (lvmdo.propulsion.propellants)")
    grain: Literal["bates", "tube"] = Field("bates", description="grain kind (lvmdo.propulsion.grains): "
                                            "BATES segments (burning core and ends) or a case-bonded tube")
    grain_segments: int = Field(1, ge=1, le=20, description="BATES segments")
    r_case_bounds: OrderedPair("m", gt=0, allow_equal=True) = Field(description="outer radius of the propellant "
                                                                     "(the case's inner radius)")
    r_port_bounds: OrderedPair("m", gt=0) = Field(description="initial port radius")
    length_bounds: OrderedPair("m", gt=0) = Field(description="grain length (of one BATES segment)")
    throat_diameter_bounds: OrderedPair("m", gt=0) = Field(description="nozzle throat diameter")
    expansion_ratio_bounds: OrderedPair(None, ge=1, allow_equal=True) = Field(description="nozzle A_e/A_t")
    meop_bounds: OrderedPair("Pa", gt=0, allow_equal=True) = Field(
        description="case MEOP; the chamber pressure stays below it over the burn")
    nozzle_efficiency: Quantity(None, gt=0.5, le=1.0, description="η_F on the ideal thrust coefficient "
                                "(Sutton & Biblarz Sec 3.5: 0.92-1.00)") = 0.97
    case_material: str = Field("carbon_epoxy", description="case material (lvmdo.propulsion.motor_mass.CASE_MATERIALS)")
    safety_factor: Quantity(None, ge=1.0, le=3.0, description="burst pressure / MEOP of the case") = 1.25
    other_structural_mass: Quantity("kg", ge=0, description="stage structure beyond the motor's inert mass "
                                    "(interstage, skirts, avionics, TVC), fixed") = 0.0
    port_to_throat_min: Quantity(None, gt=1.0, description="port-to-throat area ratio at ignition at least this "
                                 "(erosive burning, choking of the port; 2 is a common design floor, the value "
                                 "motor_p80's fit also uses)") = 2.0
    mass_flux_max: Quantity("kg/m**2/s", gt=0, description="aft-end port mass flux at most this (erosive "
                            "burning). The default is a rule of thumb: about 2 lb/(in^2 s), the order of the "
                            "largest core mass flux recommended for composite propellants without erosive-burning "
                            "data (C. E. Rogers, 'Erosive Burning Design Criteria', High Power Rocketry). Set it "
                            "from the propellant's own characterization") = 1400.0


class DesignStageSpec(StrictModel):
    """One designed stage (a solid motor, Sec 5.2.1): sizing, thrust model and burn time."""

    name: str = Field(min_length=1, description="the [[vehicle.stages]] entry this designs")
    isp: Quantity("s", gt=0, description="vacuum Isp (default: the vehicle stage's)") | None = None
    structural_ratio: Quantity(None, gt=0, lt=1, description="ε = m_s/(m_s + m_p), Eq 3.12 "
                                "(default: the vehicle stage's)") | None = None
    structural_mer: StructuralMERSpec | None = None
    thrust_model: Literal["constant", "shaped", "motor"] = Field(
        "constant", description="constant thrust, a piecewise-linear shape of segments pieces (Sec 5.2.1), or a "
        "solid motor designed from its grain, nozzle and case ([design.stages.motor]; its thrust is flown "
        "at segments + 1 evenly spaced knots of its burn)")
    motor: MotorDesignSpec | None = Field(None, description="thrust_model = 'motor': the motor's propellant, grain, "
                                          "nozzle and case bounds")
    segments: int = Field(1, ge=1, le=40, description="shaped: linear pieces on evenly spaced intervals "
                          "of the burn time (Fig 5.13)")
    burn_time: Quantity("s", gt=0, description="fixed burn time (constant thrust: Sec 5.2.2.1); with neither "
                        "burn_time nor burn_time_bounds (nor a decoupled fixed thrust) the burn time is a fixed "
                        "90 s (Sec 5.1.3 item 9)") | None = None
    thrust: Quantity("N", gt=0, description="decoupled: fixed vacuum thrust, the burn time follows as "
                     "t_b = Isp g0 m_p / T (ṁ fixed, Sec 5.1.1; Delta III, Table 5.2)") | None = None
    burn_time_bounds: OrderedPair("s", gt=0) | None = Field(
        None, description="free burn time within [low, high] (Sec 5.2.2.2 item 3)")
    thrust_bounds: OrderedPair("N", gt=0) | None = Field(
        None, description="vacuum thrust (constant) or every knot (shaped) within [low, high]. A coupled "
        "constant-thrust stage needs them (Sec 5.2.1: set by the user); a decoupled stage takes none (the "
        "staging sizes it, T = Isp g0 m_p / t_b). Shaped default: "
        "[T_max/(2 TR), T_max] with TR = thrust_ratio_max, or 2 when not given: with TR every knot is "
        ">= max/TR already (Eq 5.3), so this floor binds only if the whole profile stays below T_max/2; it "
        "keeps the knots positive, where the linear TR rows T_j - TR T_k <= 0 equal Eq 5.3. "
        "[solve] strategy = 'constant_first' flies the stage at a constant thrust within the same bounds in its "
        "first step. summary.json records the bounds used and their source (design.stages[k].limits)")
    propellant_mass_bounds: OrderedPair("kg", gt=0, allow_equal=True) | None = Field(
        None, description="coupled: the stage's propellant within [low, high] (a motor case's loading limit; "
        "equal values fix it: an existing case whose thrust shape and burn time are designed)")
    thrust_max: Quantity("N", gt=0, description="T_max of the thrust shape (Eqs 5.5, 5.8), required for "
                         "shaped: every knot <= T_max, and the scale of the slope limits (Eq 5.7 read as % of "
                         "this given T_max, not of the profile's own maximum); on a constant stage it caps "
                         "thrust_bounds") | None = None
    thrust_ratio_max: Quantity(None, ge=1, description="T_max/T_min <= TR over the knots (Eq 5.3), shaped "
                               "stages (Sec 5.2.1: not applicable to a constant thrust); not given: no TR "
                               "constraint, and the default knot floor uses TR = 2") | None = None
    slope_bounds: OrderedPair("1/s", allow_equal=True) = Field(
        default_factory=lambda: [-0.02, 0.005],
        description="shaped: dT/dt within [low, high] × T_max per second, T_max the given thrust_max "
                    "(Eqs 5.4, 5.7: -2 %/s ... +0.5 %/s, the default)")


class DecoupledSpec(StrictModel):
    """The decoupled loop (Sec 5.1): ΔV_mission of the designed stages solved for payload = desired."""

    delta_v_bracket: OrderedPair("m/s", gt=0) | None = Field(
        None, description="hard limits of the ΔV searched (default ±30 % of the reference ΔV)")
    payload_tolerance: Quantity("kg", gt=0, description="the loop ends when |max payload - desired payload| <= this") = 1.0
    max_iter: int = Field(12, ge=1, le=50, description="loop evaluations (inner trajectory optimizations) at most")


class GeometryDesignSpec(StrictModel):
    """``[design.geometry]``: the vehicle's shape around the designed motors, for drag from
    geometry (``[design] aero = "geometry"``) and structure from geometry (``mass = "geometry"``).
    The designed stages are the bottom of the stack, bottom first in phase order; above the top one
    sits the upper module (the vehicle's undesigned stages, Vega's AVUM) inside the fairing
    (lvmdo.geometry.body, docs/geometry.md)."""

    fairing_diameter: Quantity("m", gt=0, description="outer diameter of the fairing (default: sized for the "
                               "payload envelope)") | None = None
    fairing_cylinder_length: Quantity("m", gt=0, description="fairing cylinder length (default: sized for the "
                                      "payload envelope)") | None = None
    fairing_nose_length: Quantity("m", gt=0, description="fairing cone length (default: sized for the payload "
                                  "envelope, 20 deg half-angle)") | None = None
    payload_envelope_diameter: Quantity("m", gt=0, description="usable payload envelope diameter: the fairing "
                                        "is sized for it, or must hold it") | None = None
    payload_envelope_height: Quantity("m", gt=0, description="usable payload envelope height (cylinder part)") | None = None
    boattail_length: Quantity("m", ge=0, description="the fairing's lower cone down to the upper module's "
                              "diameter (taken from the fairing cylinder)") = 0.8
    top_diameter: Quantity("m", gt=0, description="diameter of the upper module on the top designed stage (Vega: "
                           "the AVUM, 1.9 m)")
    top_protrusion: Quantity("m", ge=0, description="how far the upper module's engine reaches into the top "
                             "interstage") = 0.0
    interstage_material: Literal["aluminium", "composite"] = Field(
        "aluminium", description="interstage and skirt material (areal density, lvmdo.geometry.structure)")
    stage_length_max: Quantity("m", gt=0, le=40, description="every stage's length (nozzle exit to the top of its "
                               "interstage) at most this; 40 m bounds any one stage (the segmented Shuttle SRB "
                               "is ~38 m, lvmdo.geometry.shapes.STAGE_LENGTH_MAX)") = 40.0
    roughness: Quantity("m", gt=0, le=1e-3, description="surface roughness height for the skin friction "
                        "(OpenRocket Table 3.2: 20 um, mass-production paint)") = 20e-6


class DesignSpec(StrictModel):
    approach: Literal["coupled", "decoupled"] = Field("coupled", description="coupled: one NLP, min GLOM (Sec 5.2); decoupled: the staging-trajectory loop on ΔV (Sec 5.1)")
    payload_mass: Quantity("kg", gt=0, description="desired payload (fixed)")
    stages: list[DesignStageSpec] = Field(min_length=1)
    equal_burn_times: list[list[str]] = Field(default_factory=list,
                                              description="groups of stage names with t_b equal (Sec 5.2.3 item 5)")
    serial_equivalent: bool = Field(False, description="design the serial equivalent of the vehicle (one "
                                    "stage per phase, Sec 5.1.2: Delta III as 4SLV, stages serial1..N) and "
                                    "convert the optimum back to its boosters and core (Table 5.2)")
    fairing: Literal["separate", "in_stage"] = Field(
        "separate", description="bookkeeping of the payload fairing: 'separate' — a fixed mass "
        "(vehicle.fairing_mass) dropped at its own jettison event (phases[].jettison_fairing), what a new "
        "vehicle has; 'in_stage' — the thesis's (Table 5.12, Sec 5.1.3): counted in the structural ratio of "
        "the designed stage it leaves with, so it scales with that stage (Vega: ε2 = (2486 + 540)/26300 "
        "from the base vehicle's masses when that stage's structural_ratio is not given; a given one is "
        "taken to hold the fairing). 'in_stage' needs the fairing to drop with a designed stage's structure "
        "and that stage sized by a ratio (no structural_mer); the trajectory then flies no separate fairing "
        "mass, and a fairing heat-flux limit still applies at the jettison")
    aero: Literal["table", "geometry"] = Field(
        "table", description="drag of the design NLP: the phases' C_D tables (or [aero]), or the zero-lift "
        "build-up from the designed vehicle's geometry (lvmdo.aero.buildup, [design.geometry]; needs every "
        "designed stage a motor). The constant_first step always flies the tables")
    mass: Literal["ratio", "geometry"] = Field(
        "ratio", description="a designed motor stage's structure beyond its motor: the fixed "
        "other_structural_mass, or interstage, skirts, TVC and wiring from the geometry and loads "
        "(lvmdo.geometry.structure, [design.geometry]); ε is then an output of the design")
    geometry: GeometryDesignSpec | None = Field(None, description="the vehicle's shape for aero / mass = "
                                                "'geometry'")
    reference_delta_v: Quantity("m/s", gt=0, description="ΔV of the designed stages for the reference "
                                "staging (default: the ideal ΔV of the base vehicle's stages)") | None = None
    decoupled: DecoupledSpec = Field(default_factory=DecoupledSpec)
