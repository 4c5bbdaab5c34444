"""lvmdo.study.usage: each field a study kind would accept and not use is a one-line StudyError
naming it (issue 18 item 3). One row per rule; the shipped studies all pass (they are loaded by
tests/integration/test_report_html.py and tests/unit/test_study_fields.py's bases)."""
from __future__ import annotations

import copy

import pytest
from study_field_rows import STUDIES, _design, _tiny

from lvmdo.catalog import read_study_dict
from lvmdo.errors import StudyError
from lvmdo.study import load_study
from lvmdo.study.loader import apply_overrides, validate_study

LETO = STUDIES / "vega_leto.toml"  # NRLMSISE-00, C_D tables, solid motors, fairing, budget
DELTA3 = STUDIES / "delta3_gto.toml"  # exponential atmosphere, [aero], a-e-i-raan-argp target
GSLV = STUDIES / "table3_3_gslv.toml"
DECOUPLED = STUDIES / "design_vega_peo_decoupled.toml"
CONST = STUDIES / "design_vega_peo_coupled_const.toml"


def _tiny_with(*sets, unset=()):
    d = _tiny()
    for key in unset:
        node, parts = d, key.split(".")
        for p in parts[:-1]:
            node = node[int(p)] if isinstance(node, list) else node[p]
        del node[parts[-1]]
    return apply_overrides(d, list(sets))


CASES = [
    # (base: a study file or a dict maker, overrides, field of the error, words of the problem)
    (GSLV, ['vehicle={payload_mass = 1.0, stages = [{name = "x", propellant_mass = 1.0, structural_mass = 1.0}]}'],
     "vehicle", "a staging study does not read [vehicle]"),
    (GSLV, ["driver.tol=1e-5"], "driver", "does not read [driver]"),
    (DELTA3, ['staging={payload_mass = 1.0, isp = [300.0], structural_ratio = [0.1], delta_v = 1000.0}'],
     "staging", "a trajectory study does not read [staging]"),
    (GSLV, ["staging.sweeps.points=10"], "staging.sweeps.points", "neither is given"),
    (DELTA3, ['environment.atmosphere="us76"'], "environment.rho0", "exponential atmosphere"),
    (DELTA3, ["environment.f107=100"], "environment.f107", "NRLMSISE-00 input"),
    (LETO, ["aero.cd=0.3"], "aero.cd", "no phase reads [aero]"),
    (DELTA3, ["aero.reference_area=12.0"], "aero.diameter", "reference_area is given"),
    (LETO, ["phases.2.cd_table=\"vega_upper\""], "phases[2].cd_table", "aero = false"),
    (LETO, ["phases.2.constraints.alpha_max=0.1"], "phases[2].constraints.alpha_max", "coast phase"),
    (LETO, ["phases.2.orbit.perigee_altitude_min=150000.0", "phases.2.orbit.altitude_tolerance=1000.0"],
     "phases[2].orbit.altitude_tolerance", "neither is given"),
    (LETO, ["phases.2.jettison_fairing=false", "phases.1.jettison_fairing=false"], "vehicle.fairing_heat_flux_max",
     "no phase jettisons the fairing"),
    (LETO, ["phases.3.constraints.heat_flux_max=2000.0"], "phases[3].constraints.heat_flux_max",
     "limited by vehicle.fairing_heat_flux_max"),
    (_tiny_with("phases.0.aero=false", "vehicle.heat_load_max=1e8"), [], "vehicle.heat_load_max",
     "every phase has aero = false"),
    (LETO, ['vehicle.stages.3.descent_cd_table="vega_stage3"'], "vehicle.stages[3].descent_cd_table",
     "no phase jettisons stage 'AVUM'"),
    (LETO, ["vehicle.stages.0.thrust=3000000.0"], "vehicle.stages[0].thrust", "thrust table"),
    (LETO, ["vehicle.stages.1.burn_time=70.0"], "vehicle.stages[1].burn_time", "thrust table"),
    (_tiny_with('vehicle.stages.1.motor="AVUM"', "vehicle.stages.1.exit_area=0.1"), [], "vehicle.stages[1].motor",
     "every value the motor gives"),
    (_tiny_with("target.a=6.7e6"), [], "target.a", "perigee_altitude and apogee_altitude"),
    (DELTA3, ["target.altitude_tolerance=1000.0"], "target.altitude_tolerance", "are not given"),
    (_tiny_with("target.inc_tolerance=0.01", unset=["target.inc"]), [], "target.inc_tolerance", "not given"),
    (CONST, ["target.e_max=0.001"], "target.e_max", "transfer orbit"),
    (DELTA3, ["solve.refine_tolerance=0.01"], "solve.refine_tolerance", "refine_iterations is 0"),
    (DELTA3, ['solve.strategy="constant_first"'], "solve.strategy", "no designed stages"),
    (DELTA3, ["objective.plsf_bounds=[0.5, 2.0]"], "objective.plsf_bounds", "max_payload"),
    # the review case: a shaped stage in the decoupled loop (which flies constant thrust, Sec 5.1.1)
    (DECOUPLED, ['design.stages.0.thrust_model="shaped"', "design.stages.0.segments=3",
                 'design.stages.0.thrust_max=[4000, "kN"]', "design.stages.0.thrust_ratio_max=1.5"],
     "design.stages[0].thrust_model", "approach = 'coupled' (Sec 5.2)"),
    (DECOUPLED, ["design.stages.1.burn_time_bounds=[60.0, 120.0]"], "design.stages[1].burn_time_bounds",
     "not used by the decoupled loop"),
    (DECOUPLED, ['design.equal_burn_times=[["P80", "Z23"]]'], "design.equal_burn_times", "decoupled loop"),
    (DECOUPLED, ['solve.strategy="constant_first"'], "solve.strategy", "decoupled loop"),
    (CONST, ["design.decoupled.max_iter=3"], "design.decoupled", "the approach is coupled"),
    (CONST, ["design.serial_equivalent=true"], "design.serial_equivalent", "decoupled loop"),
    (CONST, ['solve.strategy="relax_then_constrain"'], "solve.strategy", "constant_first"),
    (CONST, ["solve.refine_iterations=1"], "solve.refine_iterations", "no grid refinement"),
    (CONST, ["design.stages.0.slope_bounds=[-0.01, 0.01]"], "design.stages[0].slope_bounds", "constant thrust"),
    (CONST, ["phases.0.duration=90.0"], "phases[0].duration", "designed burn time"),
    (_design("coupled"), ["vehicle.stages.0.thrust=600000.0"], "vehicle.stages[0].thrust", "is designed"),
]


def _load(base, overrides):
    if isinstance(base, dict):
        return validate_study(apply_overrides(copy.deepcopy(base), overrides), [STUDIES])
    return load_study(base, overrides)


@pytest.mark.parametrize("base, overrides, field, words", CASES, ids=[c[2] + ":" + str(k) for k, c in
                                                                      enumerate(CASES)])
def test_rejected_with_the_field_named(base, overrides, field, words):
    with pytest.raises(StudyError) as err:
        _load(base, overrides)
    e = err.value
    line = e.one_line()
    assert e.field == field and words in line, line
    assert "\n" not in line and "(allowed: " in line, line


def _doe(tmp_path, body):
    path = tmp_path / "doe.toml"
    path.write_text(f'[study]\nname = "usage_doe"\nkind = "doe"\n\n[doe]\nbase = "{GSLV}"\n{body}', encoding="utf-8")
    return path


@pytest.mark.parametrize("body, field", [
    ('method = "lhs"\nsamples = 3\nfactors = {"staging.payload_mass" = [1, 2]}\n'
     'ranges = {"staging.payload_mass" = [1, 2]}\n', "doe.factors"),
    ('factors = {"staging.payload_mass" = [1, 2]}\nseed = 3\n', "doe.seed"),
    ('factors = {"staging.payload_mass" = [1, 2]}\ncases = [{"staging.payload_mass" = 1}]\n', "doe.cases"),
    ('factors = {"staging.payload_mass" = [1, 2]}\nplot = {y = "staging.payload_mass"}\n', "doe.plot.y"),
    ('factors = {"staging.payload_mass" = [1, 2]}\nwarm_start = true\n', "doe.warm_start"),
    # two numeric factors: a contour plot, on which no marks are drawn
    ('factors = {"staging.payload_mass" = [2000, 2500], "staging.delta_v" = [12000, 12400]}\n'
     'marks = [[2000, 1e5, "x"]]\n', "doe.marks"),
])
def test_doe_fields_of_another_method_or_plot(tmp_path, body, field):
    with pytest.raises(StudyError) as err:
        load_study(_doe(tmp_path, body))
    assert err.value.field == field and "\n" not in err.value.one_line(), err.value.one_line()


def test_shipped_design_studies_keep_their_numbers():
    """The shipped files edited for these rules lost only inert entries: the decoupled Vega study's
    stages keep the 90 s burns (Sec 5.1.3 item 9) and fly T = Isp g0 m_p / t_b (Eqs 5.1-5.2), and
    the DOE over both approaches still has 6 cases whose decoupled ones have no thrust bounds."""
    from lvmdo.vehicle.design import designed_stages

    study = load_study(DECOUPLED)
    assert [(d.name, d.t_b, d.fixed_thrust, d.thrust_bounds) for d in designed_stages(study)] == [
        (n, 90.0, None, (0.0, float("inf"))) for n in ("P80", "Z23", "Z9")]
    doe = load_study(STUDIES / "doe_coupled_vs_decoupled.toml").doe._design
    kinds = [(c.study.design.approach, c.study.design.stages[0].thrust_bounds) for c in doe.cases]
    assert sorted(kinds, key=str) == sorted([("coupled", [1.5e6, 4.0e6])] * 3 + [("decoupled", None)] * 3, key=str)
    assert read_study_dict(STUDIES / "doe_coupled_vs_decoupled.toml")["doe"]["factors"]["design.approach"]["value"] \
        == ["coupled", "decoupled"]
