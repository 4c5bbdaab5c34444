"""Every name and (lower, upper) pair a study gives is checked at load time (issue 10, items 1-3).

Names: motors and C_D tables (catalog names or paths), the driver, the Literal choices (strategy,
guess kind, atmosphere, ...), and ``driver.settings`` keys, which IPOPT itself judges. Pairs:
``objective.plsf_bounds``, ``phases[k].duration_bounds``, the staging sweep ranges. Each error is
one line ``field: problem (allowed: ...)``.
"""
import shutil
from pathlib import Path

import pytest

from lvmdo import catalog
from lvmdo.errors import StudyError
from lvmdo.study import load_study

ROOT = Path(__file__).resolve().parents[2]
LETO = ROOT / "studies" / "vega_leto.toml"
STAGING = ROOT / "studies" / "table3_2_2stage_150kg.toml"


def _err(path, *overrides) -> StudyError:
    with pytest.raises(StudyError) as info:
        load_study(path, list(overrides))
    line = info.value.one_line()
    where = ":".join(p for p in (str(path), info.value.field) if p)
    assert "\n" not in line and line.startswith(f"{where}: ")
    return info.value


# --------------------------------------------------------------------------- motors, C_D tables
def test_motor_by_name_by_path_and_relative_to_the_study(tmp_path):
    """P80FW (Vega stage 1) fills m_p = 87,710 kg and Isp = 280 s (thesis Tables 4.5-4.6) whichever
    way the study names it."""
    shutil.copy(ROOT / "components" / "motors" / "P80FW.toml", tmp_path / "my_first_stage.toml")
    study = tmp_path / "leto.toml"
    study.write_text(LETO.read_text())
    for ref in ("P80FW", "P80FW.toml", "components/motors/P80FW.toml", str(catalog.MOTOR_DIR / "P80FW.toml"),
                "my_first_stage.toml"):  # the last relative to the study file's directory
        s = load_study(study, [f'vehicle.stages.0.motor="{ref}"'])
        st = s.vehicle.stages[0]
        assert (st.propellant_mass, st.isp) == (87710.0, 280.0), ref
        assert Path(st.motor).is_absolute() and Path(st.motor).is_file()


def test_component_relative_to_a_base_study_in_another_directory(tmp_path):
    base_dir = tmp_path / "base"
    base_dir.mkdir()
    shutil.copy(ROOT / "components" / "motors" / "P80FW.toml", base_dir / "first.toml")
    text = LETO.read_text()
    assert 'motor = "components/motors/P80FW.toml"' in text
    (base_dir / "leto.toml").write_text(text.replace('motor = "components/motors/P80FW.toml"', 'motor = "first.toml"'))
    (tmp_path / "variant.toml").write_text('[study]\nbase = "base/leto.toml"\nname = "variant"\n')
    s = load_study(tmp_path / "variant.toml")
    assert Path(s.vehicle.stages[0].motor) == base_dir / "first.toml"
    assert s.vehicle.stages[0].propellant_mass == 87710.0  # P80FW, thesis Tables 4.5-4.6


def test_unknown_motor_lists_the_catalog():
    e = _err(LETO, 'vehicle.stages.0.motor="P80"')
    assert e.field == "vehicle.stages[0].motor" and e.problem == "no motor 'P80'"
    assert catalog.motor_names() == ["AVUM", "Castor120", "Orion38", "Orion50", "Orion50SG", "P80FW",
                                     "Zefiro23", "Zefiro9"]
    assert all(n in e.allowed for n in catalog.motor_names())


@pytest.mark.parametrize("override,field", [
    ('phases.0.cd_table="vega"', "phases[0].cd_table"),
    ('vehicle.stages.1.descent_cd_table="vega_stage9"', "vehicle.stages[1].descent_cd_table"),
])
def test_unknown_cd_table_lists_the_catalog(override, field):
    e = _err(LETO, override)
    assert e.field == field and e.problem.startswith("no C_D table")
    assert all(n in e.allowed for n in catalog.aero_names()) and "vega_full" in e.allowed


def test_cd_table_by_name():
    s = load_study(LETO, ['phases.0.cd_table="vega_full"'])
    assert Path(s.phases[0].cd_table) == catalog.AERO_DIR / "vega_full.toml"


def test_example_study_by_name():
    assert load_study("taurus_sso").study.name == "taurus_sso"
    e = _err(Path("no_such_study"))
    assert e.problem == "file not found" and "lvmdo list" in e.allowed


def test_study_typo_names_the_closest_examples():
    # the catalog grows (24 examples when this was written, over 700 characters of names): the
    # error names a few close ones and points to `lvmdo list` instead of listing them all
    e = _err(Path("vega_pe0"))
    assert e.problem.startswith("file not found; closest examples: vega_peo")
    close = e.problem.split("closest examples: ")[1].split(", ")
    assert 1 <= len(close) <= 3 and all(n in catalog.study_names() for n in close)
    assert "run `lvmdo list` for all examples" in e.allowed
    assert not any(n in e.one_line() for n in ("table3_2_2stage_150kg", "doe_staging_trade"))
    assert len(e.one_line()) < 200


@pytest.mark.parametrize("ref, first", [("gslv", "table3_3_gslv"),  # a substring of a name
                                        ("DELTA3_GTO", "delta3_gto"),  # case-insensitive
                                        ("studies/taurus_ss.toml", "taurus_sso")])  # a path's stem
def test_closest_study_names(ref, first):
    assert catalog.closest_study_names(ref)[0] == first
    assert len(catalog.closest_study_names(ref)) <= 3
    assert catalog.closest_study_names("qqqqqqqq") == []


# --------------------------------------------------------------------------- driver and choices
def test_unknown_driver_is_one_line_with_the_allowed_names():
    e = _err(LETO, 'driver.name="snopt_fake"')
    assert e.field == "driver.name" and e.problem == "unknown driver 'snopt_fake'"
    assert e.allowed == "ipopt, pyoptsparse:IPOPT, pyoptsparse:SNOPT, slsqp"


def test_driver_aliases_still_accepted():
    for name in ("IPOPT", "cyipopt", "SLSQP", "scipy:slsqp"):
        assert load_study(LETO, [f'driver.name="{name}"']).driver.name == name


def test_pyoptsparse_driver_without_pyoptsparse(monkeypatch):
    import lvmdo.study.driver_checks as driver_checks

    monkeypatch.setattr(driver_checks, "pyoptsparse_available", lambda: False)
    e = _err(LETO, 'driver.name="pyoptsparse:SNOPT"')
    assert e.field == "driver.name" and "needs pyOptSparse" in e.problem and e.allowed == "ipopt, slsqp"


@pytest.mark.parametrize("override,field,allowed", [
    ('solve.strategy="two_step"', "solve.strategy", "direct, relax_then_constrain, transfer_first, constant_first"),
    ('guess.kind="spline"', "guess.kind", "guided_ascent, linear, thesis_constant"),
    ('environment.atmosphere="msis"', "environment.atmosphere", "exponential, us76, nrlmsis"),
    ('environment.gravity="j4"', "environment.gravity", "spherical, j2"),
    ('launch.site_definition="wgs84"', "launch.site_definition", "geocentric_sphere, geodetic_oblate"),
    ('objective.kind="min_glom"', "objective.kind", "max_final_mass, max_payload"),
])
def test_choice_errors_name_the_value_and_the_choices_once(override, field, allowed):
    e = _err(LETO, override)
    assert e.field == field and e.allowed == allowed
    assert e.problem == f"unknown value {override.split('=')[1].strip(chr(34))!r}"


@pytest.mark.parametrize("key,value,problem,allowed", [
    ("foo_bar", "1", "has no option 'foo_bar'", "IPOPT option name"),
    ("mu_stratgy", '"adaptive"', "has no option 'mu_stratgy'", "mu_strategy"),  # a close name is offered
    ("mu_oracle", '"fastest"', "rejects 'fastest'", "probing, loqo, quality-function"),
    ("acceptable_iter", "1.5", "Integer option", "0 <= acceptable_iter <= +inf"),
    ("mu_init", "-1.0", "rejects -1.0", "0 < mu_init <= +inf"),
    ("constr_viol_tol", "-1.0", "rejects -1.0", "0 < constr_viol_tol"),  # a driver option IPOPT also checks
])
def test_ipopt_settings_are_judged_by_ipopt(key, value, problem, allowed):
    """The allowed ranges and choices are IPOPT 3.14's own (its options documentation)."""
    e = _err(LETO, f"driver.settings.{key}={value}")
    assert e.field == f"driver.settings.{key}"
    assert problem in e.problem and allowed in e.allowed


def test_valid_settings_pass():
    s = load_study(LETO, ['driver.settings.mu_oracle="probing"', "driver.settings.print_results=false",
                          "driver.settings.acceptable_iter=5"])
    assert s.driver.settings == {"mu_oracle": "probing", "print_results": False, "acceptable_iter": 5}


def test_slsqp_settings_checked_against_scipy():
    assert load_study(LETO, ['driver.name="slsqp"', "driver.settings.ftol=1e-4"]).driver.settings == {"ftol": 1e-4}
    e = _err(LETO, 'driver.name="slsqp"', "driver.settings.ftoll=1e-4")
    assert e.field == "driver.settings.ftoll" and "ftol" in e.allowed and "maxiter" in e.allowed


# --------------------------------------------------------------------------- (lower, upper) pairs
@pytest.mark.parametrize("path,override,field,problem", [
    (LETO, "objective.plsf_bounds=[3.0, 0.01]", "objective.plsf_bounds",
     "lower bound 3 is above the upper bound 0.01"),
    (LETO, 'phases.2.duration_bounds=[[50, 15], "s"]', "phases[2].duration_bounds",
     "lower bound 50 s is above the upper bound 15 s"),
    (LETO, 'phases.2.duration_bounds=[[1, 1], "min"]', "phases[2].duration_bounds",
     "lower bound 60 s is equal to the upper bound 60 s"),
    (STAGING, 'staging.sweeps.delta_v_range=[[9, 7], "km/s"]', "staging.sweeps.delta_v_range",
     "lower bound 9000 m/s is above the upper bound 7000 m/s"),
    (STAGING, "staging.sweeps.payload_range=[2000, 100]", "staging.sweeps.payload_range",
     "lower bound 2000 kg is above the upper bound 100 kg"),
    (LETO, "objective.plsf_bounds=[0.5, 1.0, 2.0]", "objective.plsf_bounds", "needs two values, got 3"),
])
def test_reversed_pairs_are_one_field_errors(path, override, field, problem):
    e = _err(path, override)
    assert (e.field, e.problem) == (field, problem)
    assert e.allowed.startswith("[lower, upper] with lower < upper")


def test_pair_items_keep_their_range_and_units():
    e = _err(LETO, "objective.plsf_bounds=[0.0, 2.0]")
    assert e.field == "objective.plsf_bounds[0]" and e.allowed == "> 0.0"
    s = load_study(LETO, ['phases.2.duration_bounds=[[0.5, 1.0], "min"]'])
    assert s.phases[2].duration_bounds == [30.0, 60.0]
