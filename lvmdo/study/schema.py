"""The study file schema (TOML), validated by pydantic.

Every quantity is stored in SI (angles in rad); in the file a value is a bare SI number or a
``[value, "unit"]`` pair. Unknown keys are errors. Cross-field rules (timeline, stage names,
infeasible ΔV, ...) live in :mod:`lvmdo.study.checks`, which raises errors naming the field.
"""
from __future__ import annotations

from typing import Literal

from pydantic import Field, PrivateAttr, model_validator

from lvmdo.propulsion.motor_catalog import fill_stage_from_motor
from lvmdo.study.architecture_spec import ArchitectureSpec, RequirementSpec
from lvmdo.study.design_spec import DesignSpec
from lvmdo.study.dispersion_spec import DispersionSpec
from lvmdo.study.fields import ComponentRef, DriverName, OrderedPair, Quantity, QuantityList, StrictModel
from lvmdo.study.motor_spec import MotorSpec
from lvmdo.study.sensitivity_spec import SensitivitySpec

StudyKind = Literal["staging", "trajectory", "design", "doe", "motor", "architecture", "dispersion"]


class StudyMeta(StrictModel):
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$", description="study name, used for reports/<name>/")
    kind: StudyKind = Field(description="which pipeline runs the study")
    description: str = Field("", description="free text, shown in the report")


# --------------------------------------------------------------------------- staging (Ch. 3)
class MissionBudget(StrictModel):
    """Inputs of the ΔV_mission budget (thesis Sec 3.1.4, App C.2)."""

    injection_altitude: Quantity("m", ge=0, description="altitude of the orbit injection (Eq 3.24)")
    perigee_altitude: Quantity("m", ge=0, description="perigee altitude of the target orbit")
    apogee_altitude: Quantity("m", ge=0, description="apogee altitude of the target orbit")
    inclination: Quantity("rad", ge=0, le=3.141592653589793, description="target orbit inclination (launch azimuth, Eq A.5)")
    launch_latitude: Quantity("rad", ge=-1.5707963267948966, le=1.5707963267948966, description="latitude of the launch site (Earth-rotation gain, Eqs 3.25-3.26)")
    thrust_to_weight: Quantity(None, gt=1.0, description="lift-off T/W for the loss fits of App C.2")
    initial_altitude: Quantity("m", ge=0, description="altitude of the launch point (Eq 3.25)") = 0.0
    initial_speed: Quantity("m/s", ge=0, description="speed at ignition, e.g. of an air launch (a gain, Eq 3.27)") = 0.0
    steering_loss: Quantity("m/s", ge=0, description="steering loss of Eq 3.24") = 100.0
    margin: Quantity("m/s", ge=0, description="ΔV margin added to the budget (Eq 3.24)") = 100.0


class ParallelSpec(StrictModel):
    """Conversion of the serial optimum to boosters + core (thesis Sec 3.1.2.2, Table 3.3).

    Serial stage 1 becomes the boosters, serial stage 2 the core; the designer chooses how the
    propellant is split. Upper stages are re-optimised for the ΔV left (same ΔV_mission).
    """

    booster_propellant_mass: Quantity("kg", gt=0, description="propellant of the boosters together")
    core_parallel_propellant_mass: Quantity("kg", ge=0, description="core propellant burnt while the boosters fire")
    core_remaining_propellant_mass: Quantity("kg", gt=0, description="core propellant burnt after booster separation")


class SweepSpec(StrictModel):
    """GLOM sweeps as thesis Figs 3.6–3.8."""

    max_stages: int = Field(6, ge=1, le=10, description="Fig 3.6 sweep; stages beyond those given repeat the last one")
    delta_v_range: OrderedPair("m/s", gt=0) | None = Field(None, description="ΔV_mission range of the Fig 3.7 sweep")
    payload_range: OrderedPair("kg", gt=0) | None = Field(None, description="payload range of the Fig 3.8 sweep")
    points: int = Field(25, ge=2, le=1000, description="points of each range sweep")


class StagingSpec(StrictModel):
    payload_mass: Quantity("kg", gt=0, description="payload mass")
    isp: QuantityList("s", gt=0, description="specific impulse of each stage, first stage first")
    structural_ratio: QuantityList(None, gt=0, lt=1, description="ε = m_s/(m_s + m_p) of each stage (Eq 3.12)")
    delta_v: Quantity("m/s", gt=0, description="ΔV_mission; absent: from the [staging.mission] budget") | None = None
    mission: MissionBudget | None = None
    parallel: ParallelSpec | None = None
    sweeps: SweepSpec | None = None


# --------------------------------------------------------------------------- trajectory (Ch. 4)
class StageSpec(StrictModel):
    """A stage or a set of identical units (boosters), thesis Table 4.2."""

    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_]+$", description="stage name, used by phases[].burn / jettison")
    count: int = Field(1, ge=1, le=32, description="identical units (e.g. 9 strap-on boosters)")
    motor: ComponentRef("motor") | None = Field(
        None, description="motor name (`lvmdo list`) or file (components/motors/*.toml, relative to the study "
        "file or the repository): fills propellant_mass, structural_mass, isp, burn_time, exit_area (and thrust "
        "of a liquid engine) unless given; a solid motor's thrust table T_vac(t) replaces the constant thrust")
    propellant_mass: Quantity("kg", ge=0, description="propellant of one unit (default: the motor's)") | None = None
    structural_mass: Quantity("kg", ge=0, description="dry mass of one unit, dropped at its jettison (default: the motor's)") | None = None
    # any two of isp, thrust, burn_time define the unit (Eqs 4.42–4.43); with all three, isp must agree
    isp: Quantity("s", gt=0, description="vacuum specific impulse") | None = None
    thrust: Quantity("N", gt=0, description="vacuum thrust of one unit") | None = None
    burn_time: Quantity("s", gt=0, description="burn time at full thrust: mdot = m_p / t_b (Eq 4.42)") | None = None
    exit_area: Quantity("m**2", ge=0, description="nozzle exit area of one unit: thrust T_vac - p A_e (default: the motor's, else 0)") | None = None
    thrust_scale: Quantity(None, gt=0.5, lt=2, description="thrust times this at the same Isp, so the mass flow "
                           "too (a thrust table's values; a dispersion's)") = 1.0
    burn_time_scale: Quantity(None, gt=0.5, lt=2, description="a thrust table's times times this, T(t) becoming "
                              "T(t / c) (a dispersed burn rate with thrust_scale 1 / c)") = 1.0
    descent_cd_table: ComponentRef("aero") | None = Field(None, description="C_D(Mach) table name or file of the "
                                                          "separated stage for its impact point; none: vacuum descent")

    @model_validator(mode="after")
    def _fill_from_motor(self):
        if self.motor is not None:
            fill_stage_from_motor(self)
        for name in ("propellant_mass", "structural_mass"):
            if getattr(self, name) is None:
                raise ValueError(f"{name} missing (give it, or a motor file)")
        if self.exit_area is None:
            object.__setattr__(self, "exit_area", 0.0)
        return self


class BudgetSpec(StrictModel):
    """Upper-stage propellant budget (thesis Sec 4.1.1.2, Eq 4.91) of the restartable last stage."""

    stage: str = Field(min_length=1, description="name of the upper stage whose load is budgeted")
    unusable_fraction: Quantity(None, ge=0, lt=1, description="unusable share of the stage's propellant load (Table 4.9: 5 %)") = 0.05
    corrections_fraction: Quantity(None, ge=0, lt=1, description="of the lower stages' ideal ΔV (Eq 4.11)") = 0.005
    entry_altitude: Quantity("m", gt=0, description="altitude of the deorbited stage's atmospheric entry") = 100.0e3
    entry_flight_path_angle: Quantity("rad", ge=-1.5707963267948966, le=0, description="flight-path angle at that entry") = -0.05235987755982989


class VehicleSpec(StrictModel):
    payload_mass: Quantity("kg", gt=0, description="payload, or its estimate with objective max_payload")
    stages: list[StageSpec] = Field(min_length=1, description="the stages, first stage first")
    fairing_mass: Quantity("kg", ge=0, description="payload fairing, dropped at phases[].jettison_fairing") = 0.0
    fairing_heat_flux_max: Quantity("W/m**2", gt=0, description="free-molecular heat flux at and after the "
                                    "fairing jettison (Eq 4.80)") | None = None
    heat_load_max: Quantity("J/m**2", gt=0, description="total aerodynamic heating Q = ∫ q̇ dt over the "
                            "phases with aero (Eq 4.40)") | None = None
    budget: BudgetSpec | None = None


class AeroSpec(StrictModel):
    cd: Quantity(None, ge=0, le=5, description="constant drag coefficient of the phases without a cd_table") = 0.5
    reference_area: Quantity("m**2", gt=0, description="drag reference area S_ref of the phases without a cd_table (neither this nor diameter: 1 m²)") | None = None
    diameter: Quantity("m", gt=0, description="vehicle diameter: S_ref = π d²/4 when reference_area is absent") | None = None
    cd_scale: Quantity(None, gt=0.2, lt=5, description="every phase's drag C_D S_ref times this (a dispersion's)") = 1.0


class EnvironmentSpec(StrictModel):
    atmosphere: Literal["exponential", "us76", "nrlmsis"] = Field("exponential", description="density model: exponential (Eq 4.41), US Standard Atmosphere 1976, NRLMSISE-00 (Sec 4.1.1.5)")
    gravity: Literal["spherical", "j2"] = Field("spherical", description="point-mass gravity, or with the J2 term")
    rho0: Quantity("kg/m**3", gt=0, description="sea-level density of the exponential atmosphere") = 1.225
    scale_height: Quantity("m", gt=0, description="scale height of the exponential atmosphere (Eq 4.41)") = 7200.0
    # NRLMSISE-00 (Sec 4.1.1.5): explicit launch date and space weather, never downloaded;
    # defaults of F10.7, F10.7a, Ap as Matlab's atmosnrlmsise00 (150, 150, 4)
    date: str | None = Field(None, description="UTC launch date-time, ISO 8601 (nrlmsis)")
    f107: Quantity(None, gt=0, description="daily F10.7 solar flux (nrlmsis)") = 150.0
    f107a: Quantity(None, gt=0, description="81-day average F10.7 (nrlmsis)") = 150.0
    ap: Quantity(None, ge=0, description="geomagnetic Ap index (nrlmsis)") = 4.0
    # dispersions (issue 24): a scaled density and a uniform horizontal wind, in the ascent and the descents
    density_scale: Quantity(None, gt=0, le=10, description="air density times this (every atmosphere; pressure, "
                            "temperature and speed of sound stay)") = 1.0
    wind_speed: Quantity("m/s", ge=0, le=200, description="a horizontal wind of this speed at every altitude, with "
                         "respect to the rotating Earth (drag, q, α and the stages' descents)") = 0.0
    wind_direction: Quantity("rad", ge=-6.283185307179586, le=6.283185307179586, description="where the wind blows "
                             "from, clockwise from north (meteorological: 270 deg is a westerly, blowing east)") = 4.71238898038469


class LaunchSpec(StrictModel):
    latitude: Quantity("rad", ge=-1.5707963267948966, le=1.5707963267948966, description="launch-site latitude")
    longitude: Quantity("rad", ge=-6.283185307179586, le=6.283185307179586, description="launch-site longitude") = 0.0
    altitude: Quantity("m", ge=-500, le=50000, description="launch-site altitude") = 0.0
    site_definition: Literal["geocentric_sphere", "geodetic_oblate"] = Field("geocentric_sphere", description="geocentric latitude on a spherical Earth, or geodetic on the WGS-84 ellipsoid (altitudes above it)")


class PathConstraintSpec(StrictModel):
    """Path constraints of one phase (thesis Eqs 4.81–4.83, Sec 4.1.4.3); absent = unconstrained."""

    alpha_max: Quantity("rad", gt=0, description="|alpha| (total angle of attack), Eqs 4.81/4.83") | None = None
    q_alpha_max: Quantity("Pa*rad", gt=0, description="|q alpha| bending-moment indicator, Eq 4.82") | None = None
    q_max: Quantity("Pa", gt=0, description="dynamic pressure") | None = None
    axial_accel_max: Quantity("m/s**2", gt=0, description="axial acceleration") | None = None
    heat_flux_max: Quantity("W/m**2", gt=0, description="free-molecular heat flux, Eq 4.39") | None = None


class PhaseOrbitSpec(StrictModel):
    """Orbit constraints at the end of an intermediate phase (transfer orbit, Eqs 4.99–4.100)."""

    apogee_altitude: Quantity("m", gt=0, description="apogee altitude of the orbit at the phase end") | None = None
    apogee_at_target: bool = Field(False, description="apogee radius = the target's apoapsis radius (Eq 4.99)")
    perigee_altitude: Quantity("m", gt=0, description="perigee altitude of the orbit at the phase end") | None = None
    perigee_altitude_min: Quantity("m", gt=0, description="lower bound of that perigee altitude") | None = None
    altitude_tolerance: Quantity("m", ge=0, description="± tolerance on the apogee and perigee altitudes") = 0.0


class PhaseSpec(StrictModel):
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_]+$", description="phase name (names in sensitivity parameters, e.g. q_max:<phase>)")
    burn: dict[str, int] = Field(default_factory=dict, description="stage name -> number of units burning (empty: coast)")
    duration: Quantity("s", gt=0, description="fixed phase duration") | None = None
    duration_bounds: OrderedPair("s", ge=0) | None = Field(None, description="free duration within [low, high]")
    jettison: dict[str, int] = Field(default_factory=dict, description="stage name -> units whose dry mass drops at phase end")
    jettison_fairing: bool = Field(False, description="the payload fairing drops at the end of this phase")
    aero: bool = Field(True, description="aerodynamic drag in this phase (false: vacuum)")
    cd_table: ComponentRef("aero") | None = Field(None, description="C_D(Mach) table name (`lvmdo list`) or file "
                                                  "(components/aero/*.toml); its diameter sets S_ref")
    reference_area: Quantity("m**2", gt=0, description="S_ref of this phase's cd_table when the vehicle is "
                             "not the table's (a generic C_D curve on this vehicle's cross-section); default "
                             "the table's") | None = None
    constraints: PathConstraintSpec = Field(default_factory=PathConstraintSpec, description="path constraints of this phase")
    orbit: PhaseOrbitSpec | None = Field(None, description="orbit constraints at the end of this (not last) phase")
    segments: int = Field(10, ge=2, le=200, description="Radau segments of the phase's mesh")
    order: int = Field(3, ge=2, le=12, description="Radau transcription order (collocation nodes per segment)")


class TargetSpec(StrictModel):
    """Terminal orbit: any subset of elements (Eqs 4.61–4.66); tolerances make them ranges."""

    a: Quantity("m", gt=0, description="semi-major axis") | None = None
    e: Quantity(None, ge=0, lt=1, description="eccentricity") | None = None
    inc: Quantity("rad", ge=0, le=3.141592653589793, description="inclination") | None = None
    raan: Quantity("rad", ge=-6.283185307179586, le=6.283185307179586, description="right ascension of the ascending node") | None = None
    argp: Quantity("rad", ge=-6.283185307179586, le=6.283185307179586, description="argument of perigee") | None = None
    perigee_altitude: Quantity("m", gt=0, description="perigee altitude") | None = None
    apogee_altitude: Quantity("m", gt=0, description="apogee altitude") | None = None
    altitude_tolerance: Quantity("m", ge=0, description="± tolerance on the perigee and apogee altitudes") = 0.0
    a_tolerance: Quantity("m", ge=0, description="|a - a_target| <= tolerance (Eq 4.101)") = 0.0
    e_max: Quantity(None, gt=0, lt=1, description="0 <= e <= e_max, a near-circular target (Eq 4.102)") | None = None
    inc_tolerance: Quantity("rad", ge=0, description="± tolerance on the inclination") = 0.0


class ObjectiveSpec(StrictModel):
    """``max_final_mass`` (Delta III) or ``max_payload``: the payload mass is a design variable
    ``m_pl = PLSF * vehicle.payload_mass`` with the scaling factor PLSF in ``plsf_bounds`` (Eq 4.89),
    so the lift-off mass changes with it."""

    kind: Literal["max_final_mass", "max_payload"] = Field("max_final_mass", description="what the trajectory maximizes")
    plsf_bounds: OrderedPair(None, gt=0) = Field(default_factory=lambda: [0.01, 3.0], description="bounds of the payload scaling factor PLSF (max_payload, Eq 4.89)")


class DriverSpec(StrictModel):
    name: DriverName() = Field("ipopt", description="optimizer (lvmdo.drivers.DRIVER_NAMES)")
    tol: Quantity(None, gt=0, lt=1, description="optimizer convergence tolerance (IPOPT tol)") = 1e-6
    max_iter: int = Field(500, ge=1, le=100000, description="optimizer iteration limit")
    print_level: int = Field(0, ge=0, le=12, description="IPOPT print_level (0: silent; lvmdo prints its own progress)")
    settings: dict[str, float | int | str | bool] = Field(default_factory=dict, description="extra optimizer options")


class GuessSpec(StrictModel):
    kind: Literal["guided_ascent", "linear", "thesis_constant"] = Field("guided_ascent", description="initial guess: a guided-ascent simulation, a straight line to the target state, or the thesis's constant guess (Sec 4.2.4)")
    perturbation: Quantity(None, ge=0, le=1, description="relative noise on the guess written into the problem "
                           "(a robustness test): every guessed state, control and time value times "
                           "(1 + perturbation N(0, 1)), u re-normalised; the fixed launch state stays "
                           "(lvmdo.trajectory.guess.apply_guess). 0: the guess as computed") = 0.0
    seed: int = Field(0, ge=0, description="seed of numpy's default_rng that draws the perturbation")


class SolveSpec(StrictModel):
    """How the NLP is solved: a strategy (lvmdo.trajectory.strategy) and optional mesh refinement."""

    strategy: Literal["direct", "relax_then_constrain", "transfer_first", "constant_first"] = Field(
        "direct", description="direct: one solve; relax_then_constrain: first without the per-phase "
        "path constraints, then with them from that solution; transfer_first: the thesis's two-step "
        "strategy (Sec 4.3.5), first up to the phase with an orbit (transfer orbit), then the whole "
        "mission from that solution (lvmdo.trajectory.strategy); constant_first (design studies): the thesis's "
        "initialization (Fig 5.12, Sec 5.2.2.2), constant thrust and fixed burn times without path "
        "constraints, re-staging with the ΔV each stage achieved, then the full design problem")
    refine_iterations: int = Field(0, ge=0, le=10, description="Dymos grid-refinement passes after the solve")
    refine_tolerance: Quantity(None, gt=0, description="Dymos grid-refinement error tolerance") = 1.0e-3
    transfer_injection: Literal["free", "by_perigee"] = Field(
        "free", description="transfer_first only: where step 1's burn may end on the transfer orbit; "
        "by_perigee: at or before its perigee (radial velocity <= 0), a shaping of the guess only, "
        "the whole mission is free (low targets, lvmdo.trajectory.strategy)")


class ReferenceSpec(StrictModel):
    """A published value to print beside lvmdo's result (thesis table, SOCS, user's manual)."""

    value: float = Field(description="the published value, in unit")
    source: str = Field(min_length=1, description="where it is published (e.g. thesis Table 5.5)")
    unit: str = Field("", description="unit of value, as printed beside it")


# --------------------------------------------------------------------------- doe (design of experiments)
class DoeSpec(StrictModel):
    """A design of experiments over a base study (lvmdo.doe): every case is a complete run of the
    base study with some fields overridden by the same dotted keys as ``--set``.

    ``factors`` (full_factorial): key -> levels, a list of values or ``[[v1, v2], "unit"]``; a
    table value is a *linked* factor whose keys vary together (one level = one row of every key).
    ``ranges`` (lhs): key -> ``[low, high]`` or ``[[low, high], "unit"]`` sampled by
    scipy.stats.qmc.LatinHypercube. ``cases`` (list): one table of key -> value per case. A key
    may end in ``.*`` (every item of a list); those apply after the others."""

    base: str = Field(min_length=1, description="study run per case: a path relative to this file, or a "
                      "shipped example name")
    method: Literal["full_factorial", "lhs", "list"] = Field("full_factorial", description="full_factorial over factors, lhs over ranges, or list of cases")
    factors: dict[str, list | dict[str, list]] = Field(default_factory=dict, description="dotted key -> levels; a table: a linked factor (full_factorial)")
    ranges: dict[str, list] = Field(default_factory=dict, description="dotted key -> [low, high] (lhs)")
    samples: int | None = Field(None, ge=1, le=100000, description="number of LHS samples")
    seed: int = Field(0, ge=0, description="seed of the Latin hypercube")
    cases: list[dict[str, object]] = Field(default_factory=list, description="one table of dotted key -> value per case (list)")
    set: dict[str, object] = Field(default_factory=dict, description="overrides applied to every case "
                                   "(dotted key -> value, as --set)")
    unset: list[str] = Field(default_factory=list, description="dotted keys of the base study removed before "
                             "the overrides (e.g. staging.sweeps: a trade study needs only the optimum)")
    warm_start: bool = Field(False, description="start each trajectory case from the nearest solved case's "
                             "solution (strategy direct, no refinement; falls back to the guess). Off by default: "
                             "with it a case's start depends on the cases solved before it, so serial and MPI "
                             "tables agree to the optimizer tolerance instead of exactly")
    case_reports: bool | None = Field(None, description="write a full report per case (default: "
                                      "trajectory studies yes, staging no)")
    plot: dict[str, str] = Field(default_factory=dict, description="trade plot: x, y, z (columns of the "
                                 "case table), panels (optional column: one panel per value), x_axis "
                                 "(optional: value (default), or altitude = a - R_E, perigee_altitude = "
                                 "a(1 - e) - R_E, apogee_altitude = a(1 + e) - R_E in km from each case's "
                                 "target orbit, R_E = 6378.137 km)")
    marks: list[tuple[float, float, str]] = Field(default_factory=list, description="published points drawn on "
                                                  "the z(x) curves: [x, z, label] in the case table's units "
                                                  "(a factor's unit as written, e.g. km; with plot.x_axis, "
                                                  "km on that axis)")
    #: the expanded, validated design (lvmdo.study.doe_design.Design), attached by the loader
    _design: object = PrivateAttr(None)


class Study(StrictModel):
    study: StudyMeta
    staging: StagingSpec | None = None
    vehicle: VehicleSpec | None = None
    aero: AeroSpec = Field(default_factory=AeroSpec)
    environment: EnvironmentSpec = Field(default_factory=EnvironmentSpec)
    launch: LaunchSpec | None = None
    phases: list[PhaseSpec] | None = None
    target: TargetSpec | None = None
    objective: ObjectiveSpec = Field(default_factory=ObjectiveSpec)
    driver: DriverSpec = Field(default_factory=DriverSpec)
    guess: GuessSpec = Field(default_factory=GuessSpec)
    solve: SolveSpec = Field(default_factory=SolveSpec)
    design: DesignSpec | None = None
    sensitivity: SensitivitySpec | None = None
    reference: dict[str, ReferenceSpec] = Field(default_factory=dict, description="summary key -> published value")
    doe: DoeSpec | None = None
    motor: MotorSpec | None = None
    requirement: RequirementSpec | None = None
    architecture: ArchitectureSpec | None = None
    dispersion: DispersionSpec | None = None
