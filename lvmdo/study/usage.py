"""What each study kind reads: a field it would accept and not use is an error (issue 18).

A study file is validated table by table by the schema, then by the cross-field checks of
:mod:`lvmdo.study.checks`; these checks reject, with a one-line :class:`StudyError` naming the
field, what the kind's pipeline would otherwise accept and silently leave unused:

* whole tables another kind reads (``[vehicle]`` in a staging study, ``[staging]`` in a
  trajectory study, anything but ``[study]`` / ``[doe]`` in a DOE file) — :func:`check_tables`;
* fields that act only together with another one (``environment.rho0`` without the exponential
  atmosphere, ``solve.refine_tolerance`` without refinement, an α limit in a coast phase, ...) —
  :func:`check_trajectory_fields`, :func:`check_staging_fields`, :func:`check_doe_fields`;
* in a design study (thesis Ch. 5), what the approach does not use: the decoupled loop (Sec 5.1)
  flies constant thrust with a fixed burn time or a fixed mass flow, so shaped thrust, free burn
  times and thrust bounds are coupled-only (Sec 5.2) — :func:`check_decoupled_stages`,
  :func:`check_design_fields`.

A field that has a default counts as given only when the file (or ``--set``) sets it:
:func:`given` reads pydantic's ``model_fields_set``. Tables inherited through ``[study] base``
are given as well (the loader merges the files before validation).

``tests/unit/test_study_fields.py`` enumerates every leaf field of the schema and shows, per study
kind, that it changes the built model or the output, or is rejected here, or is inert for a
reason stated there.
"""
from __future__ import annotations

from lvmdo.errors import StudyError
from lvmdo.propulsion.motor_catalog import motor_from_path, stage_table

#: the tables each study kind reads ([study] always; [sensitivity] is checked by check_sensitivity)
KIND_TABLES = {
    "staging": {"study", "staging"},
    "trajectory": {"study", "vehicle", "aero", "environment", "launch", "phases", "target", "objective",
                   "driver", "guess", "solve", "reference", "sensitivity"},
    "doe": {"study", "doe"},
    "motor": {"study", "motor", "reference"},
    "architecture": {"study", "requirement", "architecture", "environment", "launch", "target", "driver", "guess"},
    "dispersion": {"study", "dispersion"},
}
KIND_TABLES["design"] = KIND_TABLES["trajectory"] | {"design"}
#: why a kind does not read a table (the 'allowed' part of the error)
_KIND_READS = {
    "staging": "[study] and [staging] (Ch. 3: payload, Isp, structural ratios and the ΔV)",
    "trajectory": "[study], [vehicle], [launch], [[phases]], [target] and [aero], [environment], [objective], "
                  "[driver], [guess], [solve], [reference], [sensitivity]",
    "design": "the tables of a trajectory study and [design]",
    "motor": "[study], [motor] and [reference] (a solid motor: propellant, grain, nozzle, case, fit)",
    "architecture": "[study], [requirement], [architecture] and [launch], [target], [environment], [driver], "
                    "[guess] (every architecture is a coupled design built from them)",
    "dispersion": "[study] and [dispersion] (every sample is a run of the [dispersion] base study)",
    "doe": "[study] and [doe] (every case is a run of the [doe] base study; settings go in [doe] set or "
           "the factors)",
}


def given(model, name: str) -> bool:
    """Whether the study file (or a ``--set`` override, or its ``[study] base``) sets ``name``."""
    return model is not None and name in model.model_fields_set


def check_tables(study) -> None:
    """No table the study's kind never reads."""
    kind = study.study.kind
    for name in sorted(study.model_fields_set - KIND_TABLES[kind]):
        if name == "sensitivity":
            continue  # check_sensitivity names the kinds that have sensitivities
        raise StudyError(name, f"a {kind} study does not read [{name}]", _KIND_READS[kind])


# --------------------------------------------------------------------------- staging
def check_staging_fields(spec) -> None:
    sw = spec.sweeps
    if sw is not None and given(sw, "points") and sw.delta_v_range is None and sw.payload_range is None:
        raise StudyError("staging.sweeps.points", "is the number of points of the delta_v_range / payload_range "
                         "sweeps (Figs 3.7-3.8), and neither is given",
                         "points with staging.sweeps.delta_v_range or payload_range")


# --------------------------------------------------------------------------- trajectory (and design)
def _uses_aero_table(phases) -> bool:
    """Whether a phase reads ``[aero]`` (aero on, no C_D(Mach) file of its own)."""
    return any(ph.aero and ph.cd_table is None for ph in phases)


def check_trajectory_fields(study, designed: dict | None = None) -> None:
    """Fields of a trajectory study, or of a design study (``designed``: name -> DesignStageSpec of
    the designed stages, as the file gives them), that would not act."""
    designed = designed or {}
    _check_environment(study)
    _check_aero(study)
    _check_phases(study, designed)
    _check_vehicle(study, designed)
    _check_target(study, final_orbit=study.phases[-1].orbit is not None)  # a design flown to its transfer orbit
    solve = study.solve
    if given(solve, "refine_tolerance") and solve.refine_iterations == 0:
        raise StudyError("solve.refine_tolerance", "acts in the grid refinement, and refine_iterations is 0",
                         "refine_iterations >= 1 with it, or leave refine_tolerance out")
    if study.study.kind == "trajectory":
        if solve.strategy == "constant_first":
            raise StudyError("solve.strategy", "constant_first is the initialization of a coupled design "
                             "(Fig 5.12, Sec 5.2.2.2); a trajectory study has no designed stages",
                             "direct, relax_then_constrain, transfer_first")
        if given(study.objective, "plsf_bounds") and study.objective.kind != "max_payload":
            raise StudyError("objective.plsf_bounds", f"bounds the payload of objective max_payload (Eq 4.89), "
                             f"and the objective is {study.objective.kind}",
                             "objective.kind = \"max_payload\" with it, or leave plsf_bounds out")


def _check_environment(study) -> None:
    env = study.environment
    atm = env.atmosphere
    for name in ("rho0", "scale_height"):
        if given(env, name) and atm != "exponential":
            raise StudyError(f"environment.{name}", f"is a parameter of the exponential atmosphere (Eq 4.41), "
                             f"and the atmosphere is {atm}", "atmosphere = \"exponential\" with it, or leave it out")
    for name in ("date", "f107", "f107a", "ap"):
        if given(env, name) and atm != "nrlmsis":
            raise StudyError(f"environment.{name}", f"is an NRLMSISE-00 input (Sec 4.1.1.5), and the atmosphere "
                             f"is {atm}", "atmosphere = \"nrlmsis\" with it, or leave it out")


def _check_aero(study) -> None:
    aero = study.aero
    table_fields = aero.model_fields_set - {"cd_scale"}  # cd_scale scales every phase's drag, tables too
    if "cd_scale" in aero.model_fields_set and not any(ph.aero for ph in study.phases):
        raise StudyError("aero.cd_scale", "no phase has drag (every one has aero = false)",
                         "a phase with aero = true, or leave it out")
    if not table_fields:
        return
    if not _uses_aero_table(study.phases):
        name = sorted(table_fields)[0]
        raise StudyError(f"aero.{name}", "no phase reads [aero]: each has aero = false or its own cd_table",
                         "a phase with aero = true and no cd_table, or leave [aero] out")
    if aero.reference_area is not None and aero.diameter is not None:
        raise StudyError("aero.diameter", "reference_area is given, which sets S_ref (the diameter would not)",
                         "one of reference_area, diameter")


def _check_phases(study, designed: dict) -> None:
    serial = study.design is not None and study.design.serial_equivalent
    for k, ph in enumerate(study.phases):
        where = f"phases[{k}]"
        if ph.cd_table is not None and not ph.aero:
            raise StudyError(f"{where}.cd_table", "the phase has aero = false (no drag, no S_ref)",
                             "aero = true with a cd_table, or leave cd_table out")
        if ph.reference_area is not None and (ph.cd_table is None or not ph.aero):
            raise StudyError(f"{where}.reference_area", "is the S_ref of the phase's cd_table, and the phase has "
                             + ("aero = false" if not ph.aero else "none ([aero] sets S_ref then)"),
                             "a phase with aero = true and a cd_table, or leave reference_area out")
        if not ph.burn:  # Sec 4.1.4.3: in a coast the thrust direction is not a control
            for name in ("alpha_max", "q_alpha_max"):
                if getattr(ph.constraints, name) is not None:
                    raise StudyError(f"{where}.constraints.{name}", "limits the angle of attack of the thrust "
                                     "direction, which a coast phase does not steer (Eqs 4.81-4.83)",
                                     "q_max, axial_accel_max, heat_flux_max in a coast phase")
        orbit = ph.orbit
        if (orbit is not None and given(orbit, "altitude_tolerance") and orbit.apogee_altitude is None
                and not orbit.apogee_at_target and orbit.perigee_altitude is None):
            raise StudyError(f"{where}.orbit.altitude_tolerance", "widens an apogee or perigee altitude "
                             "(Eqs 4.99-4.100), and neither is given", "apogee_altitude, apogee_at_target or "
                             "perigee_altitude with it, or leave it out")
        if not serial and any(n in designed for n in ph.burn):
            for name in ("duration", "duration_bounds"):
                if getattr(ph, name) is not None:
                    stage = next(n for n in ph.burn if n in designed)
                    raise StudyError(f"{where}.{name}", f"the phase burning designed stage '{stage}' lasts its "
                                     "designed burn time (design.stages: burn_time or burn_time_bounds)",
                                     "no duration on the phase of a designed stage")


def _check_vehicle(study, designed: dict) -> None:
    vehicle, phases = study.vehicle, study.phases
    serial = study.design is not None and study.design.serial_equivalent
    if given(vehicle, "fairing_heat_flux_max") and not any(ph.jettison_fairing for ph in phases):
        raise StudyError("vehicle.fairing_heat_flux_max", "limits the heat flux at and after the fairing "
                         "jettison (Eq 4.80), and no phase jettisons the fairing",
                         "a phase with jettison_fairing = true, or leave it out")
    fairing_at = next((k for k, ph in enumerate(phases) if ph.jettison_fairing), None)
    if (vehicle.fairing_heat_flux_max is not None and fairing_at is not None and fairing_at + 1 < len(phases)
            and phases[fairing_at + 1].constraints.heat_flux_max is not None):
        raise StudyError(f"phases[{fairing_at + 1}].constraints.heat_flux_max", "the phase after the fairing "
                         "jettison is limited by vehicle.fairing_heat_flux_max (Eq 4.80), on the same heat flux "
                         "(one path constraint: the builder keeps this one)", "one of the two limits")
    if vehicle.heat_load_max is not None and not any(ph.aero for ph in phases):
        raise StudyError("vehicle.heat_load_max", "sums the heat flux over the phases with aero (Eq 4.40), "
                         "and every phase has aero = false", "a phase with aero = true, or leave it out")
    dropped = {n for ph in phases for n in ph.jettison}
    approach = study.design.approach if study.design is not None else None
    for k, st in enumerate(vehicle.stages):
        where = f"vehicle.stages[{k}]"
        if st.descent_cd_table is not None and st.name not in dropped:
            raise StudyError(f"{where}.descent_cd_table", f"is the C_D of the separated stage's descent to its "
                             f"impact point, and no phase jettisons stage '{st.name}'",
                             "a stage that a phase jettisons, or leave it out")
        if serial:
            continue  # the serial equivalent (Sec 5.1.2) reads every value of the original stages
        fields = st.model_fields_set
        if st.name in designed:
            _check_designed_vehicle_stage(where, st, designed[st.name], approach)
        elif stage_table(st) is not None:
            for name in ("thrust", "burn_time"):
                if name in fields:
                    raise StudyError(f"{where}.{name}", f"the thrust table T_vac(t) of motor "
                                     f"'{motor_from_path(st.motor).name}' sets the thrust and the burn (the phase "
                                     "duration trims it)", "leave it out with a solid-motor thrust table")
        motor = motor_from_path(st.motor) if st.motor is not None else None
        fills = {"propellant_mass", "structural_mass", "isp", "exit_area"} | (
            {"thrust"} if motor is not None and motor.thrust_vac_constant is not None else set())
        if motor is not None and motor.t is None and fills <= fields:
            raise StudyError(f"{where}.motor", "every value the motor gives (propellant_mass, structural_mass, isp, "
                             "thrust, exit_area) is given in the study", "leave motor out, or some of those values")


def _check_designed_vehicle_stage(where: str, st, ds, approach: str) -> None:
    """The thrust / burn time of a designed stage's vehicle entry act only where the design reads
    them: the Isp when neither entry gives it (Eqs 4.42-4.43), and the decoupled loop's fixed mass
    flow without a designed burn time or thrust (Sec 5.1.1)."""
    for name in ("thrust_scale", "burn_time_scale"):
        if name in st.model_fields_set:
            raise StudyError(f"{where}.{name}", f"stage '{st.name}' is designed: its thrust and burn time are the "
                             "design's (design.stages)", "leave it out of a designed stage")
    isp_known = st.isp is not None or ds.isp is not None
    for name in ("thrust", "burn_time"):
        if name not in st.model_fields_set or not isp_known:
            continue
        if (name == "thrust" and approach == "decoupled" and ds.burn_time is None and ds.thrust is None):
            continue  # the stage's own ṁ: t_b = Isp g0 m_p / T
        raise StudyError(f"{where}.{name}", f"stage '{st.name}' is designed: its thrust and burn time are the "
                         "design's (design.stages)", "leave it out of a designed stage, or design another stage")


def _check_target(study, final_orbit: bool) -> None:
    t = study.target
    if t.perigee_altitude is not None:  # Eqs 4.92-4.94: r_p, r_a set the orbit (terminal_constraints)
        for name in ("a", "e"):
            if getattr(t, name) is not None:
                raise StudyError(f"target.{name}", "the orbit's size and shape are given by perigee_altitude and "
                                 "apogee_altitude", "either a (with e or e_max) or the perigee and apogee altitudes")
    if given(t, "altitude_tolerance") and t.perigee_altitude is None:
        raise StudyError("target.altitude_tolerance", "widens perigee_altitude and apogee_altitude, which are not "
                         "given", "perigee_altitude and apogee_altitude with it, or a_tolerance with a")
    if given(t, "inc_tolerance") and t.inc is None:
        raise StudyError("target.inc_tolerance", "widens the inclination, which is not given", "inc with it")
    if final_orbit:  # the flight ends on the transfer orbit: the target gives its plane and apoapsis
        for name in ("argp", "a_tolerance", "e_max", "altitude_tolerance"):
            if given(t, name) and getattr(t, name) is not None:
                raise StudyError(f"target.{name}", "the flight ends on the last phase's orbit (the transfer "
                                 "orbit, Sec 5.1.3 item 7), which takes from the target only its plane (inc, raan) "
                                 "and its apoapsis radius", "a, e or perigee/apogee altitudes, inc, raan")


# --------------------------------------------------------------------------- design
#: designed-stage fields the decoupled loop does not use (it flies T = Isp g0 m_p / t_b, Sec 5.1.1)
DECOUPLED_UNUSED = ("segments", "burn_time_bounds", "thrust_bounds", "thrust_max", "thrust_ratio_max",
                    "slope_bounds", "propellant_mass_bounds", "motor")
_COUPLED_ONLY = "shaped thrust and free burn times need approach = 'coupled' (Sec 5.2)"


def check_decoupled_stages(study) -> None:
    """A designed stage of a decoupled study (Sec 5.1) flies constant thrust with the burn time fixed
    (``burn_time``: T = Isp g0 m_p / t_b, the 'adjusted burn time at the same total impulse' of
    Sec 5.1.1) or the mass flow fixed (``thrust``, or the stage's own ṁ: t_b = Isp g0 m_p / T);
    anything else of a stage, and ``equal_burn_times``, is coupled-only."""
    spec = study.design
    allowed = f"constant with approach = 'decoupled'; {_COUPLED_ONLY}"
    for j, ds in enumerate(spec.stages):
        where = f"design.stages[{j}]"
        if ds.thrust_model != "constant":
            raise StudyError(f"{where}.thrust_model", f"'{ds.thrust_model}' is not flown by the decoupled loop, "
                             "which flies constant thrust (Sec 5.1.1)", allowed)
        for name in DECOUPLED_UNUSED:
            if given(ds, name):
                raise StudyError(f"{where}.{name}", "is not used by the decoupled loop, which flies constant "
                                 "thrust with burn_time or the mass flow (thrust) fixed (Sec 5.1.1)",
                                 f"isp, structural_ratio, structural_mer, burn_time, thrust; {_COUPLED_ONLY}")
    if given(spec, "equal_burn_times"):
        raise StudyError("design.equal_burn_times", "ties free burn times (Sec 5.2.3 item 5), which the decoupled "
                         "loop does not have", f"leave it out with approach = 'decoupled'; {_COUPLED_ONLY}")


def check_design_fields(study) -> None:
    """What the design's approach does not read; before the designed stages are resolved."""
    spec = study.design
    solve = study.solve
    if spec.approach == "decoupled":
        check_decoupled_stages(study)
        if solve.strategy != "direct":
            raise StudyError("solve.strategy", f"{solve.strategy} is not used by the decoupled loop, whose inner "
                             "maximum-payload problems are solved directly", "direct")
    else:
        if given(spec, "decoupled"):
            raise StudyError("design.decoupled", "is the decoupled loop's table (Sec 5.1), and the approach is "
                             "coupled", "approach = \"decoupled\" with it, or leave it out")
        if spec.serial_equivalent:
            raise StudyError("design.serial_equivalent", "the conversion of the serial optimum back to boosters "
                             "and core (Table 5.2) keeps the phases' mass flows, which the coupled NLP changes; it "
                             "is done by the decoupled loop (Sec 5.1.2)", "approach = \"decoupled\" with it")
        if solve.strategy not in ("direct", "constant_first"):
            raise StudyError("solve.strategy", f"{solve.strategy} is a trajectory strategy; a coupled design is "
                             "solved directly or from its constant-thrust step (Fig 5.12)",
                             "direct, constant_first")
        for j, ds in enumerate(spec.stages):
            if ds.motor is not None and ds.thrust_model != "motor":
                raise StudyError(f"design.stages[{j}].motor", "designs a solid motor, and the stage's thrust_model "
                                 f"is '{ds.thrust_model}'", "thrust_model = \"motor\" with it, or leave it out")
            if ds.thrust_model == "shaped":
                continue
            if ds.thrust_model == "motor":  # knots from the burn-back: no slope limits of a free shape
                for name in ("slope_bounds", "burn_time"):
                    if given(ds, name):
                        raise StudyError(f"design.stages[{j}].{name}", "limits a free thrust shape or burn time, and "
                                         "the motor's follow from its grain and throat",
                                         "burn_time_bounds and thrust_max on a motor stage")
                continue
            for name in ("segments", "thrust_max", "thrust_ratio_max", "slope_bounds"):
                if given(ds, name):
                    raise StudyError(f"design.stages[{j}].{name}", "shapes the thrust (Eqs 5.3-5.8), and the stage "
                                     "has constant thrust (bounded by thrust_bounds)",
                                     "thrust_model = \"shaped\" with it, or leave it out")
    if solve.refine_iterations > 0:
        raise StudyError("solve.refine_iterations", "a design study's problems are solved on the study's grid "
                         "(no grid refinement)", "0")


# --------------------------------------------------------------------------- doe
_METHOD_FIELDS = {"factors": "full_factorial", "ranges": "lhs", "samples": "lhs", "seed": "lhs", "cases": "list"}


def check_doe_fields(spec) -> None:
    """Fields of ``[doe]`` that another method reads."""
    for name, method in _METHOD_FIELDS.items():
        if given(spec, name) and spec.method != method:
            raise StudyError(f"doe.{name}", f"is read by method {method}, and the method is {spec.method}",
                             f"method = \"{method}\" with it, or leave it out")
    plot = spec.plot
    for name in ("y", "panels"):
        if name in plot and "x" not in plot:
            raise StudyError(f"doe.plot.{name}", "is used with plot.x (without it the axes come from the factors)",
                             "x with it, or leave it out")
