"""The rows of tests/unit/test_study_fields.py: small base studies and, per (study kind, field), what
the field does: ``A`` acts (the overrides change a probe's fingerprint), ``R`` rejected (a one-line
StudyError naming the field), ``I`` inert for the reason given (with ``set``: asserted unchanged).

A row is looked up by the longest dotted prefix of the field (a table's row covers every field
in it); the design kinds ``coupled`` / ``decoupled`` fall back to the ``trajectory`` rows. To cover
a new field add one row, e.g. ``"vehicle.new_field": a("vehicle.new_field=2")`` in TRAJECTORY.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

from lvmdo.catalog import read_study_dict

STUDIES = Path(__file__).resolve().parents[1] / "studies"

# =========================================================================== base studies
def _tiny():
    """Two constant-thrust stages, burn / coast / burn, 200 x 400 km at 30 deg: small problems
    (2 segments a phase) that build in a fraction of a second."""
    return {
        "study": {"name": "fields_tiny", "kind": "trajectory"},
        "vehicle": {"payload_mass": 500.0, "stages": [
            {"name": "s1", "propellant_mass": 20000.0, "structural_mass": 2000.0, "isp": 280.0, "thrust": 600.0e3},
            {"name": "s2", "propellant_mass": 6000.0, "structural_mass": 600.0, "isp": 300.0, "thrust": 80.0e3}]},
        "launch": {"latitude": [28.5, "deg"]},
        "phases": [
            {"name": "b1", "burn": {"s1": 1}, "duration": 90.0, "jettison": {"s1": 1}, "segments": 2},
            {"name": "c", "duration_bounds": [10.0, 100.0], "aero": False, "segments": 2},
            {"name": "b2", "burn": {"s2": 1}, "duration_bounds": [10.0, 220.0], "aero": False, "segments": 2}],
        "target": {"perigee_altitude": [200, "km"], "apogee_altitude": [400, "km"], "inc": [30, "deg"]},
    }


def _design(approach):
    """The tiny vehicle with both stages designed (their vehicle entries give the technology: Isp
    and masses; the thrust and the phases' durations are the design's)."""
    d = _tiny()
    d["study"] = {"name": f"fields_{approach}", "kind": "design"}
    for k in (0, 2):
        d["phases"][k].pop("duration", None)
        d["phases"][k].pop("duration_bounds", None)
    for st in d["vehicle"]["stages"]:
        del st["thrust"]
    stages = [{"name": "s1", "burn_time": 90.0}, {"name": "s2", "burn_time": 200.0}]
    if approach == "coupled":
        stages[0]["thrust_bounds"] = [300.0e3, 900.0e3]
        stages[1]["thrust_bounds"] = [40.0e3, 120.0e3]
    d["design"] = {"approach": approach, "payload_mass": 500.0, "stages": stages}
    return d


def _serial_decoupled():
    """The serial-equivalent design (Sec 5.1.2) of a vehicle whose phases burn all their
    propellant (no coast): the stages' thrust fixes the mass flows (Table 5.1)."""
    from lvmdo.constants import G0

    d = _tiny()
    d["study"] = {"name": "fields_serial", "kind": "design"}
    del d["phases"][1]
    t_b = [st["propellant_mass"] * st["isp"] * G0 / st["thrust"] for st in d["vehicle"]["stages"]]
    d["phases"][0]["duration"] = t_b[0]
    d["phases"][1]["duration_bounds"] = [10.0, t_b[1]]
    d["design"] = {"approach": "decoupled", "payload_mass": 500.0, "serial_equivalent": True,
                   "stages": [{"name": "serial1"}, {"name": "serial2"}]}
    return d


def _architecture():
    """Three solid stages (one architecture) for 300 kg to a 500 km circular orbit at 98 deg from
    Kourou: the expansion sizes it (staging + template) in about 0.1 s."""
    return {
        "study": {"name": "fields_arch", "kind": "architecture"},
        "requirement": {"payload_mass": [300.0, "kg"], "fairing_mass": [100.0, "kg"]},
        "architecture": {"stages": [3], "upper": ["solid"], "case_material": ["carbon_epoxy"]},
        "launch": {"latitude": [5.2, "deg"]},
        "target": {"a": [6878.137, "km"], "inc": [98, "deg"]},
    }


def _sens():
    d = _tiny()
    d["sensitivity"] = {"parameters": ["isp:s1"]}
    return d


BASES = {
    "staging": lambda: read_study_dict(STUDIES / "table3_3_gslv.toml"),
    "staging_mission": lambda: read_study_dict(STUDIES / "appc2_budget_200km.toml"),
    "trajectory": _tiny,
    "coupled": lambda: _design("coupled"),
    "decoupled": lambda: _design("decoupled"),
    "decoupled_serial": _serial_decoupled,
    "sens": _sens,
    "doe": lambda: {"study": {"name": "fields_doe", "kind": "doe"},
                    "doe": {"base": str(STUDIES / "table3_3_gslv.toml"),
                            "factors": {"staging.payload_mass": [2000, 2500]}}},
    "motor": lambda: read_study_dict(STUDIES / "motor_p80.toml"),
    "architecture": _architecture,
    "dispersion": lambda: {"study": {"name": "fields_mc", "kind": "dispersion"},
                           "dispersion": {"base": str(STUDIES / "taurus_sso.toml"), "samples": 3, "seed": 1,
                                          "quantities": [{"name": "cd_scale", "sigma": 0.05}]}},
    "doe_trajectory": None,  # a DOE over the tiny trajectory study: written by the tiny_file fixture
}
DEFAULT_KINDS = ("staging", "trajectory", "coupled", "decoupled", "doe", "sens", "motor", "architecture", "dispersion")


# =========================================================================== rows
@dataclass(frozen=True)
class A:
    """Acts: the overrides ``set`` (and keys ``unset``) change the probe's fingerprint."""

    set: tuple = ()
    unset: tuple = ()
    context: tuple = ()
    context_unset: tuple = ()
    base: str | None = None
    probe: str | None = None


@dataclass(frozen=True)
class R:
    """Rejected: loading the study with ``set`` raises a one-line StudyError naming ``field``."""

    set: tuple
    field: str
    unset: tuple = ()
    context: tuple = ()
    base: str | None = None


@dataclass(frozen=True)
class I:  # noqa: E742 - the row kinds are A, R, I
    """Inert for ``reason``; with ``set`` the fingerprint of probe ``probe`` must not change."""

    reason: str
    set: tuple = ()
    unset: tuple = ()
    context: tuple = ()
    probe: str | None = None


def a(*set, **kw):
    return A(set=set, **{k: tuple(v) if isinstance(v, list) else v for k, v in kw.items()})


def r(set, field, **kw):
    return R(set=(set,) if isinstance(set, str) else tuple(set), field=field,
             **{k: tuple(v) if isinstance(v, list) else v for k, v in kw.items()})


NRLMSIS = ('environment.atmosphere="nrlmsis"', 'environment.date="2013-05-07T02:06:31"')
#: the first stage a solid on the P80's thrust table (its burn 106.7 s, tail-off trimmed)
P80_STAGE = ('vehicle.stages.0={name = "s1", motor = "P80FW"}', "phases.0.duration=100.0",
             'vehicle.payload_mass=500.0')
A_FORM = ("target.a=6.7e6", "target.e=0.01")
ALTITUDES = ("target.perigee_altitude", "target.apogee_altitude")
BUDGET = ('vehicle.budget.stage="s2"',)
FAIRING = ("vehicle.fairing_mass=300.0", "phases.0.jettison_fairing=true")
REF = ('reference.payload_mass={value = 500.0, source = "a manual"}',)
SHAPED0 = ('design.stages.0.thrust_model="shaped"', "design.stages.0.thrust_max=900000.0", "design.stages.0.segments=2")
MOTOR_TABLE = ('{propellant = "HTPB1912", grain = "bates", grain_segments = 2, r_case_bounds = [0.6, 0.9], '
               'r_port_bounds = [0.1, 0.5], length_bounds = [0.5, 5.0], throat_diameter_bounds = [0.05, 0.4], '
               'expansion_ratio_bounds = [5.0, 20.0], meop_bounds = [3.0e6, 10.0e6]}')
#: stage s1 of the tiny coupled design as a designed motor (its burn time follows from the grain)
MOTOR0 = ('design.stages.0.thrust_model="motor"', "design.stages.0.thrust_max=900000.0", "design.stages.0.segments=2",
          f"design.stages.0.motor={MOTOR_TABLE}")
#: both stages of the tiny coupled design as motors stacked from geometry (issue 22): s1 1.2-1.8 m, s2
#: 0.8-1.0 m under a 0.6 m upper module, a 1.2 m fairing (the stack's diameters apart, as check_geometry asks)
MOTOR1_TABLE = MOTOR_TABLE.replace("r_case_bounds = [0.6, 0.9]", "r_case_bounds = [0.4, 0.5]").replace(
    "r_port_bounds = [0.1, 0.5]", "r_port_bounds = [0.1, 0.35]")
GEOMETRY_TABLE = ('{fairing_diameter = 1.2, fairing_cylinder_length = 2.0, fairing_nose_length = 1.5, '
                  'boattail_length = 0.3, top_diameter = 0.6}')
MOTORS_GEOMETRY = (*MOTOR0, 'design.stages.1.thrust_model="motor"', "design.stages.1.thrust_max=120000.0",
                   "design.stages.1.segments=2", f"design.stages.1.motor={MOTOR1_TABLE}",
                   f"design.geometry={GEOMETRY_TABLE}", "design.payload_mass=300.0")
FREE_TB = ("design.stages.0.burn_time_bounds=[60.0, 100.0]", "design.stages.1.burn_time_bounds=[150.0, 220.0]")
FIXED_TB = ("design.stages.0.burn_time", "design.stages.1.burn_time")
TRANSFER = ('solve.strategy="transfer_first"', "phases.0.orbit.apogee_at_target=true",
            "phases.0.orbit.perigee_altitude_min=100000.0")
LHS = ('doe.method="lhs"', 'doe.ranges={"staging.payload_mass" = [2000, 2500]}', "doe.samples=3")
LIST = ('doe.method="list"', 'doe.cases=[{"staging.payload_mass" = 2000}]')
ALL_STAGING = 'staging={payload_mass = 1.0, isp = [300.0], structural_ratio = [0.1], delta_v = 1000.0}'
ALL_VEHICLE = 'vehicle={payload_mass = 1.0, stages = [{name = "x", propellant_mass = 1.0, structural_mass = 1.0}]}'
ALL_DESIGN = 'design={payload_mass = 1.0, stages = [{name = "s1"}]}'
ALL_MOTOR = ('motor={propellant = {name = "HTPB1912"}, grain = {kind = "tube", r_port = 0.3, r_case = 1.0, '
             'length = 2.0}, nozzle = {throat_diameter = 0.3, expansion_ratio = 10.0}, case = {diameter = 2.2, '
             'length = 3.0, meop = 8.0e6}}')
SENS_RUN = ("[sensitivity] is read by `lvmdo sens` (the 'sens' rows); `lvmdo run` solves the same study "
            "without it, so that one file serves both commands")
OBJECTIVE = ("a design's objective is the approach's: min GLOM for the desired payload (coupled, Sec 5.2), "
             "max payload of each inner problem (decoupled, Sec 5.1); a design inherits the [objective] of "
             "the trajectory study it is based on ([study] base), so the table is not rejected")


def _other_tables(kind, keep):
    """R rows for every table of ``kind``'s study that it does not read."""
    sets = {"staging": ALL_STAGING, "vehicle": ALL_VEHICLE, "aero": "aero.cd=0.3",
            "environment": 'environment.gravity="j2"', "launch": "launch.latitude=0.1",
            "phases": 'phases=[{name = "p"}]', "target": "target.a=7.0e6", "objective": 'objective.kind="max_payload"',
            "driver": "driver.tol=1e-5", "guess": 'guess.kind="linear"', "solve": "solve.refine_iterations=1",
            "design": ALL_DESIGN, "doe": 'doe={base = "x.toml"}', "reference": REF[0], "motor": ALL_MOTOR,
            "sensitivity": 'sensitivity={parameters = ["isp:s1"]}',
            "requirement": "requirement.payload_mass=1.0", "architecture": "architecture.stages=[3]",
            "dispersion": 'dispersion={base = "x.toml", samples = 1, quantities = [{name = "cd_scale", sigma = 0.1}]}'}
    return {(kind, t): r(v, t) for t, v in sets.items() if t not in keep}


TRAJECTORY = {
    "study.name": a('study.name="fields_other"', probe="report"),
    "study.kind": I("selects the pipeline (lvmdo.kinds.KINDS): each kind's rows here are its effect"),
    "study.description": a('study.description="a tiny vehicle"', probe="report"),
    "vehicle.payload_mass": a("vehicle.payload_mass=400.0"),
    "vehicle.stages.name": a('vehicle.stages.1.name="u2"', "phases.2.burn={u2 = 1}"),
    "vehicle.stages.count": a("vehicle.stages.0.count=2", "phases.0.burn={s1 = 2}", "phases.0.jettison={s1 = 2}"),
    "vehicle.stages.motor": a('vehicle.stages.1.motor="AVUM"', unset=["vehicle.stages.1.isp"]),
    "vehicle.stages.propellant_mass": a("vehicle.stages.1.propellant_mass=5500.0"),
    "vehicle.stages.structural_mass": a("vehicle.stages.1.structural_mass=500.0"),
    "vehicle.stages.isp": a("vehicle.stages.1.isp=310.0"),
    "vehicle.stages.thrust": a("vehicle.stages.1.thrust=90000.0"),
    "vehicle.stages.burn_time": a("vehicle.stages.1.burn_time=200.0", unset=["vehicle.stages.1.thrust"]),
    "vehicle.stages.exit_area": a("vehicle.stages.0.exit_area=0.5"),
    "vehicle.stages.thrust_scale": [a("vehicle.stages.0.thrust_scale=1.01"),
                                    r("vehicle.stages.0.thrust_scale=3.0", "vehicle.stages[0].thrust_scale")],
    "vehicle.stages.burn_time_scale": [
        a("vehicle.stages.0.burn_time_scale=0.98", context=P80_STAGE),
        I("a thrust table's times: a constant-thrust stage has none", set=("vehicle.stages.0.burn_time_scale=0.98",)),
        r("vehicle.stages.0.burn_time_scale=0.1", "vehicle.stages[0].burn_time_scale")],
    "vehicle.stages.descent_cd_table": a('vehicle.stages.0.descent_cd_table="vega_stage1"', probe="impacts"),
    "vehicle.fairing_mass": a("vehicle.fairing_mass=300.0"),
    "vehicle.fairing_heat_flux_max": a("vehicle.fairing_heat_flux_max=1000.0", context=FAIRING),
    "vehicle.heat_load_max": a("vehicle.heat_load_max=1.0e8"),
    "vehicle.budget.stage": a(*BUDGET),
    "vehicle.budget.unusable_fraction": a("vehicle.budget.unusable_fraction=0.1", context=BUDGET),
    "vehicle.budget.corrections_fraction": a("vehicle.budget.corrections_fraction=0.01", context=BUDGET),
    "vehicle.budget.entry_altitude": a("vehicle.budget.entry_altitude=80000.0", context=BUDGET),
    "vehicle.budget.entry_flight_path_angle": a("vehicle.budget.entry_flight_path_angle=-0.1", context=BUDGET),
    "aero.cd": a("aero.cd=0.3"),
    "aero.reference_area": a("aero.reference_area=2.0"),
    "aero.diameter": a("aero.diameter=1.5"),
    "aero.cd_scale": [a("aero.cd_scale=1.1"), r("aero.cd_scale=0.0", "aero.cd_scale")],
    "environment.atmosphere": a('environment.atmosphere="us76"'),
    "environment.gravity": a('environment.gravity="j2"'),
    "environment.rho0": a("environment.rho0=1.0"),
    "environment.scale_height": a("environment.scale_height=7000.0"),
    "environment.date": a('environment.date="2014-01-01T00:00:00"', context=NRLMSIS),
    "environment.f107": a("environment.f107=100.0", context=NRLMSIS),
    "environment.f107a": a("environment.f107a=100.0", context=NRLMSIS),
    "environment.ap": a("environment.ap=10.0", context=NRLMSIS),
    "environment.density_scale": [a("environment.density_scale=1.05"),
                                  a("environment.density_scale=1.05", probe="impacts"),
                                  r("environment.density_scale=0.0", "environment.density_scale")],
    "environment.wind_speed": [a("environment.wind_speed=5.0"), a("environment.wind_speed=5.0", probe="impacts"),
                               r("environment.wind_speed=-1.0", "environment.wind_speed")],
    "environment.wind_direction": a('environment.wind_direction=[90, "deg"]', context=["environment.wind_speed=5.0"]),
    "launch.latitude": a('launch.latitude=[20, "deg"]'),
    # the launch meridian is at inertial longitude 0 (Sec 4.2.3): the longitude places the ground
    # track, the impact points and the NRLMSISE-00 corridor
    "launch.longitude": a('launch.longitude=[10, "deg"]', probe="impacts"),
    "launch.altitude": a("launch.altitude=100.0"),
    "launch.site_definition": a('launch.site_definition="geodetic_oblate"'),
    "phases.name": a('phases.1.name="coast"'),
    "phases.burn": a("phases.1.burn={s2 = 1}", "phases.1.duration_bounds=[10.0, 20.0]"),
    "phases.duration": a("phases.0.duration=80.0"),
    "phases.duration_bounds": a("phases.1.duration_bounds=[20.0, 90.0]"),
    "phases.jettison": a("phases.2.jettison={s2 = 1}"),
    "phases.jettison_fairing": a("phases.0.jettison_fairing=true", context=["vehicle.fairing_mass=300.0"]),
    "phases.aero": a("phases.1.aero=true"),
    "phases.cd_table": a('phases.0.cd_table="vega_full"'),
    "phases.reference_area": [a("phases.0.reference_area=2.0", context=['phases.0.cd_table="vega_full"']),
                              r("phases.0.reference_area=2.0", "phases[0].reference_area"),
                              r("phases.1.reference_area=2.0", "phases[1].reference_area")],  # aero = false
    "phases.constraints.alpha_max": a("phases.0.constraints.alpha_max=0.1"),
    "phases.constraints.q_alpha_max": a("phases.0.constraints.q_alpha_max=5000.0"),
    "phases.constraints.q_max": a("phases.0.constraints.q_max=50000.0"),
    "phases.constraints.axial_accel_max": a("phases.0.constraints.axial_accel_max=50.0"),
    "phases.constraints.heat_flux_max": a("phases.0.constraints.heat_flux_max=1.0e5"),
    "phases.orbit.apogee_altitude": a("phases.1.orbit.apogee_altitude=400000.0"),
    "phases.orbit.apogee_at_target": a("phases.1.orbit.apogee_at_target=true"),
    "phases.orbit.perigee_altitude": a("phases.1.orbit.perigee_altitude=150000.0"),
    "phases.orbit.perigee_altitude_min": a("phases.1.orbit.perigee_altitude_min=100000.0"),
    "phases.orbit.altitude_tolerance": a("phases.1.orbit.altitude_tolerance=1000.0",
                                         context=["phases.1.orbit.perigee_altitude=150000.0"]),
    "phases.segments": a("phases.0.segments=3"),
    "phases.order": a("phases.0.order=4"),
    "target.a": a("target.a=6.8e6", context=A_FORM, context_unset=ALTITUDES),
    "target.e": a("target.e=0.02", context=A_FORM, context_unset=ALTITUDES),
    "target.inc": a('target.inc=[35, "deg"]'),
    "target.raan": a("target.raan=1.0"),
    "target.argp": a("target.argp=1.0"),
    "target.perigee_altitude": a('target.perigee_altitude=[250, "km"]'),
    "target.apogee_altitude": a('target.apogee_altitude=[500, "km"]'),
    "target.altitude_tolerance": a("target.altitude_tolerance=1000.0"),
    "target.a_tolerance": a("target.a_tolerance=1000.0", context=A_FORM, context_unset=ALTITUDES),
    "target.e_max": a("target.e_max=0.01", context=["target.a=6.7e6"], context_unset=ALTITUDES),
    "target.inc_tolerance": a("target.inc_tolerance=0.01"),
    "objective.kind": a('objective.kind="max_payload"'),
    "objective.plsf_bounds": a("objective.plsf_bounds=[0.5, 2.0]", context=['objective.kind="max_payload"']),
    "driver.name": a('driver.name="slsqp"'),
    "driver.tol": a("driver.tol=1e-5"),
    "driver.max_iter": a("driver.max_iter=100"),
    "driver.print_level": a("driver.print_level=3"),
    "driver.settings": a("driver.settings={max_cpu_time = 100.0}"),
    "guess.kind": a('guess.kind="linear"', probe="guess"),
    "guess.perturbation": [a("guess.perturbation=1e-3", probe="guess"),
                           r("guess.perturbation=-1e-3", "guess.perturbation"),
                           r("guess.perturbation=2.0", "guess.perturbation")],
    "guess.seed": [a("guess.seed=1", context=["guess.perturbation=1e-3"], probe="guess"),
                   r("guess.seed=-1", "guess.seed")],
    "solve.strategy": a('solve.strategy="relax_then_constrain"', probe="strategy"),
    "solve.refine_iterations": a("solve.refine_iterations=1", probe="strategy"),
    "solve.refine_tolerance": a("solve.refine_tolerance=0.01", context=["solve.refine_iterations=1"],
                                probe="strategy"),
    "solve.transfer_injection": a('solve.transfer_injection="by_perigee"', context=TRANSFER, probe="strategy"),
    "reference.value": a("reference.payload_mass.value=450.0", context=REF, probe="report"),
    "reference.source": a('reference.payload_mass.source="the thesis"', context=REF, probe="report"),
    "reference.unit": a('reference.payload_mass.unit="kg"', context=REF, probe="report"),
    "sensitivity": I(SENS_RUN),
}

#: rows of a design that differ from the trajectory rows (both approaches)
DESIGN_COMMON = {
    "objective.kind": I(OBJECTIVE, set=('objective.kind="max_payload"',), probe="problem"),
    "vehicle.payload_mass": I("the payload of a design is design.payload_mass (trajectory_study sets it; a design "
                              "inherits [vehicle] from the study it is based on)",
                              set=("vehicle.payload_mass=400.0",), probe="problem"),
    "vehicle.stages.name": a('vehicle.stages.1.name="u2"', "phases.2.burn={u2 = 1}", 'design.stages.1.name="u2"'),
    "vehicle.stages.count": r("vehicle.stages.1.count=2", "design.stages[1].name"),
    "vehicle.stages.thrust": r("vehicle.stages.1.thrust=90000.0", "vehicle.stages[1].thrust"),
    "vehicle.stages.burn_time": r("vehicle.stages.1.burn_time=200.0", "vehicle.stages[1].burn_time"),
    "phases.duration": r("phases.0.duration=80.0", "phases[0].duration"),
    "solve.refine_iterations": r("solve.refine_iterations=1", "solve.refine_iterations"),
    "solve.refine_tolerance": r("solve.refine_tolerance=0.01", "solve.refine_tolerance"),
    "solve.transfer_injection": r('solve.transfer_injection="by_perigee"', "solve.transfer_injection"),
    "design.payload_mass": a("design.payload_mass=450.0"),
    "phases.burn": a("phases.1.burn={s2 = 1}", "phases.2.burn={}", "phases.2.duration_bounds=[10.0, 100.0]",
                     unset=["phases.1.duration_bounds"]),
    "design.stages.isp": a("design.stages.0.isp=290.0"),
    "design.stages.structural_ratio": a("design.stages.0.structural_ratio=0.12"),
    "design.stages.structural_mer.a": a("design.stages.0.structural_mer={a = 0.1}"),
    "design.stages.structural_mer.b": a("design.stages.0.structural_mer.b=0.9",
                                        context=["design.stages.0.structural_mer={a = 0.1}"]),
    "design.stages.structural_mer.c": a("design.stages.0.structural_mer.c=100.0",
                                        context=["design.stages.0.structural_mer={a = 0.1}"]),
    "design.stages.burn_time": a("design.stages.0.burn_time=85.0"),
    "design.reference_delta_v": a("design.reference_delta_v=8000.0"),
    # the fairing leaves with s1 (phase 0 jettisons both): counted in s1's structural ratio instead
    "design.fairing": a('design.fairing="in_stage"', context=FAIRING),
}

UNDESIGN_S2 = ("phases.2.duration_bounds=[10.0, 220.0]", "vehicle.stages.1.thrust=80000.0")
COUPLED = {
    "vehicle.stages.thrust_scale": r("vehicle.stages.0.thrust_scale=1.01", "vehicle.stages[0].thrust_scale"),
    "vehicle.stages.burn_time_scale": r("vehicle.stages.0.burn_time_scale=0.99", "vehicle.stages[0].burn_time_scale"),
    **DESIGN_COMMON,
    "design.stages.name": a('design.stages=[{name = "s1", burn_time = 90.0, thrust_bounds = [300000.0, 900000.0]}]',
                            *UNDESIGN_S2),
    "objective.plsf_bounds": I(OBJECTIVE, set=("objective.plsf_bounds=[0.5, 2.0]",), probe="problem"),
    "solve.strategy": [a('solve.strategy="constant_first"', probe="strategy"),
                       r('solve.strategy="relax_then_constrain"', "solve.strategy")],
    "design.approach": a('design.approach="decoupled"', unset=["design.stages.0.thrust_bounds",
                                                               "design.stages.1.thrust_bounds"]),
    "design.stages.thrust_model": a('design.stages.0.thrust_model="shaped"', "design.stages.0.thrust_max=900000.0"),
    "design.stages.segments": [a("design.stages.0.segments=3", context=SHAPED0),
                               r("design.stages.0.segments=3", "design.stages[0].segments")],
    "design.stages.thrust": r("design.stages.0.thrust=600000.0", "design.stages[0].thrust"),
    "design.stages.burn_time_bounds": a("design.stages.0.burn_time_bounds=[60.0, 100.0]",
                                        unset=["design.stages.0.burn_time"]),
    "design.stages.thrust_bounds": a("design.stages.0.thrust_bounds=[300000.0, 800000.0]"),
    "design.stages.propellant_mass_bounds": a("design.stages.0.propellant_mass_bounds=[15000.0, 19000.0]"),
    "design.stages.thrust_max": [a("design.stages.0.thrust_max=950000.0", context=SHAPED0),
                                 r("design.stages.0.thrust_max=950000.0", "design.stages[0].thrust_max")],
    "design.stages.thrust_ratio_max": [a("design.stages.0.thrust_ratio_max=1.5", context=SHAPED0),
                                       r("design.stages.0.thrust_ratio_max=1.5", "design.stages[0].thrust_ratio_max")],
    "design.stages.slope_bounds": [a("design.stages.0.slope_bounds=[-0.01, 0.01]", context=SHAPED0),
                                   r("design.stages.0.slope_bounds=[-0.01, 0.01]", "design.stages[0].slope_bounds")],
    "design.equal_burn_times": a('design.equal_burn_times=[["s1", "s2"]]', context=FREE_TB, context_unset=FIXED_TB),
    "design.serial_equivalent": r("design.serial_equivalent=true", "design.serial_equivalent"),
    "design.decoupled": r("design.decoupled.max_iter=5", "design.decoupled"),
    "design.aero": [a('design.aero="geometry"', context=(*MOTORS_GEOMETRY, 'design.mass="geometry"'),
                      context_unset=FIXED_TB), r('design.aero="geometry"', "design.geometry")],
    "design.mass": [a('design.mass="geometry"', context=(*MOTORS_GEOMETRY, 'design.aero="geometry"'),
                      context_unset=FIXED_TB), r('design.mass="geometry"', "design.geometry")],
    "design.geometry": [a("design.geometry.boattail_length=0.5", context=(*MOTORS_GEOMETRY, 'design.aero="geometry"'),
                          context_unset=FIXED_TB),
                        a("design.geometry.interstage_material=\"composite\"",
                          context=(*MOTORS_GEOMETRY, 'design.mass="geometry"'), context_unset=FIXED_TB),
                        r(f"design.geometry={GEOMETRY_TABLE}", "design.geometry")],
    **{f"design.stages.motor.{k}": [a(f"design.stages.0.motor.{k}={v}", context=MOTOR0,
                                      context_unset=["design.stages.0.burn_time"]),
                                    r(f"design.stages.0.motor={MOTOR_TABLE}", "design.stages[0].motor")]
       for k, v in (("propellant", '"HTPB1814"'), ("grain", '"tube"'), ("grain_segments", "3"),
                    ("r_case_bounds", "[0.6, 1.0]"), ("r_port_bounds", "[0.1, 0.45]"), ("length_bounds", "[0.5, 4.0]"),
                    ("throat_diameter_bounds", "[0.05, 0.35]"), ("expansion_ratio_bounds", "[5.0, 25.0]"),
                    ("meop_bounds", "[3.0e6, 9.0e6]"), ("nozzle_efficiency", "0.95"),
                    ("case_material", '"steel_d6ac"'), ("safety_factor", "1.4"),
                    ("other_structural_mass", "200.0"), ("port_to_throat_min", "2.5"), ("mass_flux_max", "1000.0"))},
}

DECOUPLED = {
    "vehicle.stages.thrust_scale": r("vehicle.stages.0.thrust_scale=1.01", "vehicle.stages[0].thrust_scale"),
    "vehicle.stages.burn_time_scale": r("vehicle.stages.0.burn_time_scale=0.99", "vehicle.stages[0].burn_time_scale"),
    **DESIGN_COMMON,
    "design.stages.name": a('design.stages=[{name = "s1", burn_time = 90.0}]', *UNDESIGN_S2),
    "objective.plsf_bounds": a("objective.plsf_bounds=[0.5, 2.0]", probe="problem"),
    "solve.strategy": r('solve.strategy="constant_first"', "solve.strategy"),
    "design.approach": a('design.approach="coupled"', "design.stages.0.thrust_bounds=[300000.0, 900000.0]",
                         "design.stages.1.thrust_bounds=[40000.0, 120000.0]"),
    "design.stages.thrust_model": r('design.stages.0.thrust_model="shaped"', "design.stages[0].thrust_model"),
    "design.stages.segments": r("design.stages.0.segments=3", "design.stages[0].segments"),
    "design.stages.thrust": a("design.stages.0.thrust=600000.0", unset=["design.stages.0.burn_time"]),
    "design.stages.burn_time_bounds": r("design.stages.0.burn_time_bounds=[60.0, 100.0]",
                                        "design.stages[0].burn_time_bounds", unset=["design.stages.0.burn_time"]),
    "design.stages.thrust_bounds": r("design.stages.0.thrust_bounds=[300000.0, 800000.0]",
                                     "design.stages[0].thrust_bounds"),
    "design.stages.thrust_max": r("design.stages.0.thrust_max=950000.0", "design.stages[0].thrust_max"),
    "design.stages.propellant_mass_bounds": r("design.stages.0.propellant_mass_bounds=[15000.0, 19000.0]",
                                              "design.stages[0].propellant_mass_bounds"),
    "design.stages.thrust_ratio_max": r("design.stages.0.thrust_ratio_max=1.5", "design.stages[0].thrust_ratio_max"),
    "design.stages.slope_bounds": r("design.stages.0.slope_bounds=[-0.01, 0.01]", "design.stages[0].slope_bounds"),
    "design.equal_burn_times": r('design.equal_burn_times=[["s1", "s2"]]', "design.equal_burn_times"),
    # the base designs the serial equivalent; without it the same stages are designed as they are
    # (their phases then last the designed burn times)
    "design.serial_equivalent": a("design.serial_equivalent=false", 'design.stages.0.name="s1"',
                                  'design.stages.1.name="s2"', unset=["phases.0.duration", "phases.1.duration_bounds"],
                                  base="decoupled_serial"),
    "design.stages.motor": r(f"design.stages.0.motor={MOTOR_TABLE}", "design.stages[0].motor"),
    "design.aero": r('design.aero="geometry"', "design.aero"),
    "design.mass": r('design.mass="geometry"', "design.mass"),
    "design.geometry": r(f"design.geometry={GEOMETRY_TABLE}", "design.geometry"),
    "design.decoupled.delta_v_bracket": a("design.decoupled.delta_v_bracket=[6000.0, 9000.0]"),
    "design.decoupled.payload_tolerance": a("design.decoupled.payload_tolerance=5.0"),
    "design.decoupled.max_iter": a("design.decoupled.max_iter=5"),
}

STAGING = {
    "study.name": a('study.name="fields_other"', probe="report"),
    "study.kind": TRAJECTORY["study.kind"],
    "study.description": a('study.description="other words"', probe="report"),
    "staging.payload_mass": a("staging.payload_mass=2000.0"),
    "staging.isp": a("staging.isp=[281.0, 266.0, 295.0, 450.0]"),
    "staging.structural_ratio": a("staging.structural_ratio=[0.123, 0.18, 0.126, 0.16]"),
    "staging.delta_v": a("staging.delta_v=12000.0"),
    "staging.mission.injection_altitude": a('staging.mission.injection_altitude=[300, "km"]',
                                            'staging.mission.apogee_altitude=[300, "km"]', base="staging_mission"),
    "staging.mission.perigee_altitude": a('staging.mission.perigee_altitude=[180, "km"]', base="staging_mission"),
    "staging.mission.apogee_altitude": a('staging.mission.apogee_altitude=[300, "km"]', base="staging_mission"),
    "staging.mission.inclination": a('staging.mission.inclination=[40, "deg"]', base="staging_mission"),
    "staging.mission.launch_latitude": a('staging.mission.launch_latitude=[20, "deg"]', base="staging_mission"),
    "staging.mission.thrust_to_weight": a("staging.mission.thrust_to_weight=1.5", base="staging_mission"),
    "staging.mission.initial_altitude": a("staging.mission.initial_altitude=0.0", base="staging_mission"),
    "staging.mission.initial_speed": a("staging.mission.initial_speed=0.0", base="staging_mission"),
    "staging.mission.steering_loss": a("staging.mission.steering_loss=150.0", base="staging_mission"),
    "staging.mission.margin": a("staging.mission.margin=50.0", base="staging_mission"),
    "staging.parallel.booster_propellant_mass": a("staging.parallel.booster_propellant_mass=170000.0"),
    "staging.parallel.core_parallel_propellant_mass": a("staging.parallel.core_parallel_propellant_mass=45000.0"),
    "staging.parallel.core_remaining_propellant_mass": a("staging.parallel.core_remaining_propellant_mass=50000.0"),
    "staging.sweeps.max_stages": a("staging.sweeps.max_stages=5", context=["staging.sweeps.max_stages=6"]),
    "staging.sweeps.delta_v_range": a("staging.sweeps.delta_v_range=[10000.0, 13000.0]"),
    "staging.sweeps.payload_range": a("staging.sweeps.payload_range=[1000.0, 3000.0]"),
    "staging.sweeps.points": a("staging.sweeps.points=5", context=["staging.sweeps.delta_v_range=[10000.0, 13000.0]"]),
    **{k: v for (_, k), v in _other_tables("staging", {"staging"}).items()},
}

DOE = {
    "study.name": a('study.name="fields_other"'),
    "study.kind": TRAJECTORY["study.kind"],
    "study.description": a('study.description="other words"', probe="doe_report"),
    "doe.base": a(f'doe.base="{STUDIES / "table3_2_2stage_150kg.toml"}"'),
    "doe.method": a(*LIST, unset=["doe.factors"]),
    "doe.factors": a('doe.factors={"staging.payload_mass" = [2000, 3000]}'),
    "doe.ranges": a('doe.ranges={"staging.payload_mass" = [2000, 3000]}', context=LHS, context_unset=["doe.factors"]),
    "doe.samples": a("doe.samples=4", context=LHS, context_unset=["doe.factors"]),
    "doe.seed": a("doe.seed=1", context=LHS, context_unset=["doe.factors"]),
    "doe.cases": a('doe.cases=[{"staging.payload_mass" = 3000}]', context=LIST, context_unset=["doe.factors"]),
    "doe.set": a('doe.set={"staging.delta_v" = 12000.0}'),
    "doe.unset": a('doe.unset=["staging.parallel"]'),
    "doe.warm_start": [a("doe.warm_start=true", base="doe_trajectory"), r("doe.warm_start=true", "doe.warm_start")],
    "doe.case_reports": a("doe.case_reports=true"),
    "doe.plot": a('doe.plot={x = "staging.payload_mass", z = "payload_mass"}'),
    "doe.marks": a('doe.marks=[[2200.0, 400000.0, "a published point"]]', probe="doe_report"),
    **{k: v for (_, k), v in _other_tables("doe", {"doe"}).items()},
}

SENS = {
    "sensitivity.parameters": a('sensitivity.parameters=["isp:s1", "isp:s2"]'),
    "sensitivity.check": a('sensitivity.check=["isp:s2"]', context=['sensitivity.parameters=["isp:s1", "isp:s2"]']),
    "sensitivity.steps": a('sensitivity.steps={"isp:s1" = 0.5}'),
    "sensitivity.swing": a("sensitivity.swing=0.05"),
    "sensitivity.active_tol": a("sensitivity.active_tol=0.01", probe="kkt"),
}

FINOCYL = ('motor.grain.kind="finocyl"', "motor.grain.fins=8", 'motor.grain.fin_radius=[1.0, "m"]',
           'motor.grain.fin_half_width=[0.08, "m"]', 'motor.grain.fin_length=[3.0, "m"]', 'motor.grain.length=[9.0, "m"]')
FINOCYL_FIT = ('motor.fit.vary.grain.length=[[6.0, 9.5], "m"]',)


def _fin(field, value, fit=False):
    """A finocyl field: acts on a finocyl grain (fit: on the fit problem), rejected on the BATES base."""
    ctx = FINOCYL + FINOCYL_FIT  # the base fit varies the BATES segment length within [2, 3.5] m
    return [A(set=(f"{field}={value}",), context=ctx, unset=(), context_unset=("motor.grain.segments",),
              probe="motor_fit" if fit else None),
            R(set=(f"{field}={value}",), field=field)]


MOTOR = {
    "study.name": a('study.name="fields_other"', probe="motor_report"),
    "study.kind": TRAJECTORY["study.kind"],
    "study.description": a('study.description="other words"', probe="motor_report"),
    "motor.propellant.name": a('motor.propellant.name="HTPB1814"'),
    "motor.propellant.a": a("motor.propellant.a=3.0e-5"),
    "motor.propellant.n": a("motor.propellant.n=0.3"),
    "motor.grain.kind": a('motor.grain.kind="tube"', unset=["motor.grain.segments"]),
    "motor.grain.r_port": a('motor.grain.r_port=[0.35, "m"]'),
    "motor.grain.r_case": a('motor.grain.r_case=[1.35, "m"]'),
    "motor.grain.length": a('motor.grain.length=[2.9, "m"]'),
    "motor.grain.segments": a("motor.grain.segments=2"),
    "motor.grain.fins": _fin("motor.grain.fins", "10"),
    "motor.grain.fin_radius": _fin("motor.grain.fin_radius", '[1.1, "m"]'),
    "motor.grain.fin_half_width": _fin("motor.grain.fin_half_width", '[0.1, "m"]'),
    "motor.grain.fin_length": _fin("motor.grain.fin_length", '[3.5, "m"]'),
    "motor.nozzle.throat_diameter": a('motor.nozzle.throat_diameter=[0.5, "m"]'),
    "motor.nozzle.expansion_ratio": a("motor.nozzle.expansion_ratio=12.0"),
    "motor.nozzle.efficiency": a("motor.nozzle.efficiency=0.95"),
    "motor.case.diameter": a('motor.case.diameter=[3.1, "m"]'),
    "motor.case.length": a('motor.case.length=[9.8, "m"]'),
    "motor.case.material": a('motor.case.material="steel_d6ac"'),
    "motor.case.meop": a('motor.case.meop=[10.0, "MPa"]'),
    "motor.case.safety_factor": a("motor.case.safety_factor=1.4"),
    "motor.altitudes": a('motor.altitudes=[[0, 20], "km"]'),
    "motor.atmosphere": a('motor.atmosphere="exponential"'),
    "motor.web_intervals": a("motor.web_intervals=50"),
    "motor.fit.vary.grain.r_port": a('motor.fit.vary.grain.r_port=[[0.25, 0.9], "m"]', probe="motor_fit"),
    "motor.fit.vary.grain.r_case": a('motor.fit.vary.grain.r_case=[[1.25, 1.45], "m"]', probe="motor_fit"),
    "motor.fit.vary.grain.length": a('motor.fit.vary.grain.length=[[2.5, 3.2], "m"]', probe="motor_fit"),
    "motor.fit.vary.grain.fin_radius": _fin("motor.fit.vary.grain.fin_radius", '[[0.9, 1.2], "m"]', fit=True),
    "motor.fit.vary.grain.fin_half_width": _fin("motor.fit.vary.grain.fin_half_width", '[[0.05, 0.15], "m"]',
                                                fit=True),
    "motor.fit.vary.grain.fin_length": _fin("motor.fit.vary.grain.fin_length", '[[2.0, 5.0], "m"]', fit=True),
    "motor.fit.vary.nozzle.throat_diameter": a('motor.fit.vary.nozzle.throat_diameter=[[0.35, 0.7], "m"]',
                                               probe="motor_fit"),
    "motor.fit.targets": a("motor.fit.targets.propellant_mass=88000.0", probe="motor_fit"),
    "motor.fit.weights": a("motor.fit.weights={burn_time = 3.0}", probe="motor_fit"),
    "motor.fit.port_to_throat_min": a("motor.fit.port_to_throat_min=1.5", probe="motor_fit"),
    "motor.fit.tol": a("motor.fit.tol=1e-6", probe="motor_fit"),
    "motor.fit.max_iter": a("motor.fit.max_iter=50", probe="motor_fit"),
    "reference.value": a("reference.burn_time.value=110.0", probe="motor_report"),
    "reference.source": a('reference.burn_time.source="the thesis"', probe="motor_report"),
    "reference.unit": a('reference.burn_time.unit="sec"', probe="motor_report"),
    **{k: v for (_, k), v in _other_tables("motor", {"motor", "reference"}).items()},
}

def _unprobed(row):
    """A trajectory row on the architecture kind: its own probe (the expanded designs)."""
    return replace(row, probe=None) if hasattr(row, "probe") else row


#: an explicit architecture beside the enumerated one (three solids)
CANDIDATE = ('architecture.candidates=[{name = "c3", stages = [{kind = "solid"}, {kind = "solid"}, '
             '{kind = "solid"}]}]',)
#: a space of 18 architectures (2-3 stages, solid or AVUM top, two materials per solid stage) and its
#: genetic search (generations of 4)
GA_SPACE = ("architecture.stages=[2, 3]", 'architecture.upper=["solid", "AVUM"]',
            'architecture.case_material=["carbon_epoxy", "steel_d6ac"]', "architecture.per_stage=true")
GA = GA_SPACE + ('architecture.search="genetic"', "architecture.genetic.population=4",
                 "architecture.genetic.generations=3")
#: the target by its altitudes instead of a
ARCH_ALTITUDES = ('target.perigee_altitude=[500, "km"]', 'target.apogee_altitude=[500, "km"]')
ARCH_READS = {"study", "requirement", "architecture", "environment", "launch", "target", "driver", "guess"}
#: every field the template copies into the generated designs ([launch], [environment], [target],
#: [driver], [guess]) acts as the trajectory row's on those designs (the "architectures" probe)
ARCHITECTURE = {
    "study.name": a('study.name="fields_other"', probe="arch_report"),
    "study.kind": TRAJECTORY["study.kind"],
    "study.description": a('study.description="other words"', probe="arch_report"),
    "requirement.payload_mass": a('requirement.payload_mass=[350.0, "kg"]'),
    "requirement.fairing_mass": a('requirement.fairing_mass=[150.0, "kg"]'),
    "requirement.fairing_diameter": a('requirement.fairing_diameter=[2.0, "m"]'),
    "requirement.q_max": a('requirement.q_max=[60, "kPa"]'),
    "requirement.alpha_max": a('requirement.alpha_max=[5, "deg"]'),
    "requirement.axial_accel_max": a('requirement.axial_accel_max=[60, "m/s**2"]'),
    "architecture.stages": [a("architecture.stages=[2, 3]"), r("architecture.stages=[7]", "architecture.stages"),
                            r("architecture.stages=[]", "architecture")],
    "architecture.upper": [a('architecture.upper=["solid", "AVUM"]'),
                           r('architecture.upper=["P80FW"]', "architecture.upper")],
    "architecture.case_material": [a('architecture.case_material=["steel_d6ac"]'),
                                   r('architecture.case_material=["wood"]', "architecture.case_material")],
    "architecture.propellant": [a('architecture.propellant="HTPB1814"'),
                                a('architecture.propellant=["HTPB1912", "HTPB1814"]'),
                                r('architecture.propellant="nope"', "architecture.propellant"),
                                r('architecture.propellant=["HTPB1912", "nope"]', "architecture.propellant"),
                                r("architecture.propellant=[]", "architecture.propellant")],
    "architecture.thrust_model": [a('architecture.thrust_model=["constant", "shaped"]'),
                                  a('architecture.thrust_model=["shaped"]'),
                                  r('architecture.thrust_model=["motor"]', "architecture.thrust_model[0]"),
                                  r("architecture.thrust_model=[]", "architecture.thrust_model")],
    "architecture.per_stage": a("architecture.per_stage=true", context=['architecture.case_material=["carbon_epoxy", '
                                                                         '"steel_d6ac"]']),
    "architecture.search": [a('architecture.search="genetic"', context=GA_SPACE),
                            r('architecture.search="enumerate"', "architecture.search",
                              context=GA_SPACE + ("architecture.stages=[2, 3, 4]", 'architecture.case_material=["carbon_epoxy", '
                                                  '"steel_d6ac", "maraging_250", "ti6al4v"]')),
                            r('architecture.search="genetic"', "architecture.stages",
                              context=("architecture.stages=[]",) + CANDIDATE)],
    "architecture.genetic.population": [a("architecture.genetic.population=5", context=GA, probe="arch_search"),
                                        r("architecture.genetic.population=1", "architecture.genetic.population",
                                          context=GA)],
    "architecture.genetic.generations": [a("architecture.genetic.generations=2", context=GA, probe="arch_search"),
                                         r("architecture.genetic.generations=0", "architecture.genetic.generations",
                                           context=GA)],
    "architecture.genetic.seed": [a("architecture.genetic.seed=7", context=GA, probe="arch_search"),
                                  r("architecture.genetic.seed=-1", "architecture.genetic.seed", context=GA)],
    "architecture.genetic.crossover": [a("architecture.genetic.crossover=0.2", context=GA, probe="arch_search"),
                                       r("architecture.genetic.crossover=1.5", "architecture.genetic.crossover",
                                         context=GA)],
    "architecture.genetic.mutation": [a("architecture.genetic.mutation=0.6", context=GA, probe="arch_search"),
                                      r("architecture.genetic.mutation=0.0", "architecture.genetic.mutation",
                                        context=GA)],
    "architecture.genetic.elite": [a("architecture.genetic.elite=2", context=GA, probe="arch_search"),
                                   r("architecture.genetic.elite=4", "architecture.genetic.elite", context=GA)],
    "architecture.candidates.name": [a('architecture.candidates.0.name="c3b"', context=CANDIDATE),
                                     a(*CANDIDATE),
                                     r('architecture.candidates.0.name="3st_solid_carbon_epoxy"',
                                       "architecture.candidates", context=CANDIDATE)],
    "architecture.candidates.stages.kind": [
        a('architecture.candidates.0.stages.2.kind="liquid"', 'architecture.candidates.0.stages.2.motor="AVUM"',
          context=CANDIDATE),
        r('architecture.candidates.0.stages.0.kind="liquid"', "architecture.candidates[0].stages[0].kind",
          context=CANDIDATE)],
    "architecture.candidates.stages.propellant": [
        a('architecture.candidates.0.stages.0.propellant="HTPB1814"', context=CANDIDATE),
        r('architecture.candidates.0.stages.0.propellant="nope"', "architecture.candidates[0].stages[0].propellant",
          context=CANDIDATE)],
    "architecture.candidates.stages.case_material": [
        a('architecture.candidates.0.stages.0.case_material="steel_d6ac"', context=CANDIDATE),
        r('architecture.candidates.0.stages.0.case_material="wood"',
          "architecture.candidates[0].stages[0].case_material", context=CANDIDATE)],
    "architecture.candidates.stages.motor": [
        a('architecture.candidates.0.stages.0.motor="P80FW"', context=CANDIDATE),
        r('architecture.candidates.0.stages.2.kind="liquid"', "architecture.candidates[0].stages[2].motor",
          context=CANDIDATE),
        r('architecture.candidates.0.stages.0.motor="AVUM"', "architecture.candidates[0].stages[0].motor",
          context=CANDIDATE)],
    "architecture.case_reports": a("architecture.case_reports=false", probe="arch_runner"),
    **{k: [_unprobed(x) for x in v] if isinstance(v, list) else _unprobed(v)
       for k, v in TRAJECTORY.items() if k.split(".")[0] in ("environment", "launch", "driver")},
    "guess.kind": a('guess.kind="linear"'),
    "guess.perturbation": [a("guess.perturbation=1e-3"), r("guess.perturbation=2.0", "guess.perturbation")],
    "guess.seed": a("guess.seed=1", context=["guess.perturbation=1e-3"]),
    "target.a": a('target.a=[6978.137, "km"]'),
    "target.e": a("target.e=0.001"),
    "target.inc": a('target.inc=[97, "deg"]'),
    "target.raan": a("target.raan=1.0"),
    "target.argp": a("target.argp=1.0"),
    "target.perigee_altitude": a('target.perigee_altitude=[450, "km"]', context=ARCH_ALTITUDES,
                                 context_unset=["target.a"]),
    "target.apogee_altitude": a('target.apogee_altitude=[600, "km"]', context=ARCH_ALTITUDES,
                                context_unset=["target.a"]),
    "target.altitude_tolerance": a("target.altitude_tolerance=1000.0", context=ARCH_ALTITUDES,
                                   context_unset=["target.a"]),
    "target.a_tolerance": a("target.a_tolerance=1000.0"),
    "target.e_max": a("target.e_max=0.001"),
    "target.inc_tolerance": a("target.inc_tolerance=0.01"),
    **{k: v for (_, k), v in _other_tables("architecture", ARCH_READS).items()},
}

UNIFORM = ('dispersion.quantities.0.distribution="uniform"', "dispersion.quantities.0.bounds=[-0.05, 0.05]")
NO_SIGMA = ("dispersion.quantities.0.sigma",)
DISPERSION = {
    "study.name": a('study.name="fields_other"'),
    "study.kind": TRAJECTORY["study.kind"],
    "study.description": a('study.description="other words"', probe="disp_run"),
    "dispersion.base": [a(f'dispersion.base="{STUDIES / "vega_peo.toml"}"'),
                        r('dispersion.base="motor_p80"', "dispersion.base")],
    "dispersion.quantities.name": [a('dispersion.quantities.0.name="isp:castor120"'),
                                   a('dispersion.quantities.0.name="thrust:orion38"'),
                                   a('dispersion.quantities.0.name="propellant_mass:orion38"'),
                                   a('dispersion.quantities.0.name="structural_mass:orion38"'),
                                   a('dispersion.quantities.0.name="density_scale"'),
                                   a('dispersion.quantities.0.name="wind_east"', "dispersion.quantities.0.sigma=2.0"),
                                   a('dispersion.quantities.0.name="wind_north"', "dispersion.quantities.0.sigma=2.0"),
                                   r('dispersion.quantities.0.name="wobble"', "dispersion.quantities[0].name"),
                                   r('dispersion.quantities.0.name="isp:nope"', "dispersion.quantities[0].name"),
                                   r('dispersion.quantities.0.name="cd_scale:x"', "dispersion.quantities[0].name")],
    "dispersion.quantities.distribution": [a(*UNIFORM, unset=NO_SIGMA),
                                           a('dispersion.quantities.0.distribution="truncnormal"',
                                             "dispersion.quantities.0.bounds=[-0.05, 0.05]"),
                                           r('dispersion.quantities.0.distribution="uniform"',
                                             "dispersion.quantities[0].bounds", unset=NO_SIGMA),
                                           r(UNIFORM, "dispersion.quantities[0].sigma")],
    "dispersion.quantities.sigma": [a("dispersion.quantities.0.sigma=0.02"),
                                    r("dispersion.quantities.0.sigma=-0.02", "dispersion.quantities[0].sigma"),
                                    r("dispersion.quantities.0.sigma=0.5", "dispersion.quantities[0].sigma")],
    "dispersion.quantities.bounds": [a("dispersion.quantities.0.bounds=[-0.02, 0.03]", context=UNIFORM,
                                       context_unset=NO_SIGMA),
                                     r("dispersion.quantities.0.bounds=[0.05, -0.05]", "dispersion.quantities[0].bounds",
                                       context=UNIFORM, unset=NO_SIGMA),
                                     r("dispersion.quantities.0.bounds=[-0.1, 0.1]", "dispersion.quantities[0].bounds")],
    "dispersion.samples": [a("dispersion.samples=4"), r("dispersion.samples=0", "dispersion.samples")],
    "dispersion.seed": a("dispersion.seed=2"),
    "dispersion.sampling": [a('dispersion.sampling="lhs"'), a('dispersion.sampling="random"')],
    "dispersion.probability": a("dispersion.probability=0.99", probe="disp_run"),
    "dispersion.open_loop": a("dispersion.open_loop=false", probe="disp_run"),
    "dispersion.linear_check": a("dispersion.linear_check=false", context=['dispersion.quantities.0.name="cd_scale"'],
                                 probe="disp_run"),
    "dispersion.case_reports": a("dispersion.case_reports=true", probe="disp_run"),
    "dispersion.worst": a("dispersion.worst=1", probe="disp_run"),
    **{k: v for (_, k), v in _other_tables("dispersion", {"study", "dispersion"}).items()},
}

KIND_READS = {"vehicle", "aero", "environment", "launch", "phases", "target", "objective", "driver", "guess",
              "solve", "reference", "sensitivity"}
ROWS = {**{("trajectory", k): v for k, v in TRAJECTORY.items()},
        **_other_tables("trajectory", KIND_READS),
        **{("coupled", k): v for k, v in COUPLED.items()},
        **{("decoupled", k): v for k, v in DECOUPLED.items()},
        **_other_tables("coupled", KIND_READS | {"design"}),
        **_other_tables("decoupled", KIND_READS | {"design"}),
        **{("staging", k): v for k, v in STAGING.items()},
        **{("doe", k): v for k, v in DOE.items()},
        **{("motor", k): v for k, v in MOTOR.items()},
        **{("sens", k): v for k, v in SENS.items()},
        **{("architecture", k): v for k, v in ARCHITECTURE.items()},
        **{("dispersion", k): v for k, v in DISPERSION.items()}}
