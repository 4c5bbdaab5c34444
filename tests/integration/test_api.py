"""The public API (lvmdo.api): load / solve / build_model / make_driver, its documentation, the
lazy ``import lvmdo`` and the two embedding examples (run as a user would, in a subprocess)."""
from __future__ import annotations

import importlib.util
import inspect
import os
import re
import subprocess
import sys
from pathlib import Path

import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo import api
from lvmdo.catalog import read_study_dict
from lvmdo.errors import StudyError
from lvmdo.trajectory.outputs import HeadlineMassesComp

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "studies"
EXAMPLES = ROOT / "examples"
#: thesis Table 3.2, first column (150 kg, Isp [270, 305] s, eps [0.15, 0.14], dV 8007.14 m/s)
GLOM_TABLE_3_2 = 11508.4
#: tests/integration/test_delta3.py's reference: the thesis / GPOPS Delta III optimum (Betts SOCS 7529.712 kg)
DELTA3_FINAL_MASS = 7529.70


def _python(args, cwd, env_extra=None, timeout=900):
    env = dict(os.environ, OPENMDAO_USE_MPI="0", OMP_NUM_THREADS="1", **(env_extra or {}))
    return subprocess.run([sys.executable, *args], cwd=cwd, capture_output=True, text=True, env=env,
                          timeout=timeout)


# ------------------------------------------------------------------ documentation and import


def test_every_public_name_is_documented():
    from lvmdo.mass.sizing_comp import StageMassComp

    assert set(api.__all__) >= {"load_study", "solve", "run", "build_model", "make_driver", "AscentODE",
                                "StagingComp", "VehicleDesignGroup", "OrbitElementsComp", "ThrustShapeComp",
                                "StageSizingComp"}  # the agreed names
    for name in api.__all__:
        obj = getattr(api, name)  # every listed name exists
        assert inspect.getdoc(obj), f"lvmdo.api.{name} has no docstring"
        assert re.search(rf"\b{name}\b", api.__doc__), f"the module docstring does not name {name}"
    assert api.StageSizingComp is StageMassComp  # the agreed name of the sizing component


def test_import_lvmdo_is_light_and_reexports_the_api(tmp_path):
    code = ("import sys, lvmdo; assert 'openmdao' not in sys.modules, 'openmdao imported'; "
            "from lvmdo import api; import lvmdo.api as a; assert api is a; "
            "assert lvmdo.load_study is api.load_study and lvmdo.solve is api.solve; print('ok')")
    p = _python(["-c", code], cwd=tmp_path)
    assert p.returncode == 0 and p.stdout.strip() == "ok", p.stderr
    import lvmdo

    with pytest.raises(AttributeError):
        lvmdo.no_such_name  # noqa: B018


# ------------------------------------------------------------------ load_study


def test_load_study_from_name_path_and_dict():
    by_name = api.load_study("delta3_gto")
    by_path = api.load_study(STUDIES / "delta3_gto.toml")
    by_dict = api.load_study(read_study_dict(STUDIES / "delta3_gto.toml"))
    assert isinstance(by_name, api.Study)
    assert by_name.model_dump() == by_path.model_dump() == by_dict.model_dump()


def test_overrides_dict_and_list_forms_agree():
    base = api.load_study("table3_2_2stage_150kg")
    as_list = api.load_study("table3_2_2stage_150kg", ["staging.payload_mass=[2, \"t\"]"])
    as_dict = api.load_study("table3_2_2stage_150kg", {"staging.payload_mass": [2, "t"]})
    from_dict = api.load_study(read_study_dict(STUDIES / "table3_2_2stage_150kg.toml"),
                               {"staging.payload_mass": [2, "t"]})
    assert base.staging.payload_mass == 150.0
    # [2, "t"] is 2000 kg (the CLI's --set staging.payload_mass=[2,"t"])
    assert as_list.staging.payload_mass == as_dict.staging.payload_mass == from_dict.staging.payload_mass == 2000.0


@pytest.mark.parametrize("override", ["staging.structural_ratio=[0.15, 1.5]", "staging.isp=[[270, -305], \"s\"]",
                                      "staging.no_such_field=1"])
def test_bad_field_is_the_same_study_error_as_lvmdo_check(override):
    path = STUDIES / "table3_2_2stage_150kg.toml"
    with pytest.raises(StudyError) as err:
        api.load_study(str(path), [override])
    p = _python(["-m", "lvmdo", "check", str(path), "--set", override], cwd=ROOT)
    assert p.returncode == 2
    assert p.stderr.strip() == f"error: {err.value}"
    assert err.value.file == str(path) and err.value.field


def test_bad_sources_and_overrides_raise_study_error():
    with pytest.raises(StudyError, match="file not found"):
        api.load_study("no_such_study_anywhere")
    with pytest.raises(StudyError, match="overrides"):
        api.load_study("delta3_gto", 42)
    with pytest.raises(StudyError, match="study source"):
        api.load_study(3.5)
    with pytest.raises(StudyError) as err:  # a dict: the field, no file
        api.load_study({"study": {"name": "x", "kind": "staging"}, "staging": {"payload_mass": [150, "kg"]}})
    assert err.value.file is None and err.value.field.startswith("staging")


# ------------------------------------------------------------------ solve writes nothing


def _tree(path: Path) -> list[str]:
    return sorted(str(p.relative_to(path)) for p in path.rglob("*"))


@pytest.fixture
def empty_places(tmp_path, monkeypatch):
    """An empty working directory, coloring cache and (unset) OpenMDAO work dir: a solve that wrote
    anything would leave it in one of them."""
    cwd, cache = tmp_path / "cwd", tmp_path / "cache"
    cwd.mkdir()
    cache.mkdir()
    monkeypatch.chdir(cwd)
    monkeypatch.setenv("LVMDO_CACHE", str(cache))
    monkeypatch.delenv("OPENMDAO_WORKDIR", raising=False)
    return cwd, cache


def test_solve_staging_writes_nothing(empty_places):
    res = api.solve(api.load_study("table3_2_2stage_150kg"))
    assert isinstance(res, api.Result) and res.kind == "staging" and res.converged
    assert res.summary["glom"] == pytest.approx(GLOM_TABLE_3_2, abs=0.05)  # thesis Table 3.2 (0.1 kg printed)
    for place in empty_places:
        assert _tree(place) == []


def test_solve_delta3_writes_nothing(empty_places):
    res = api.solve(api.load_study("delta3_gto"))
    assert res.kind == "trajectory" and res.status == "optimal" and res.converged
    assert res.summary["final_mass"] == pytest.approx(DELTA3_FINAL_MASS, abs=0.01)  # tests/integration/test_delta3.py reference
    assert "Jacobian shape" in res.data["log"]  # OpenMDAO's coloring report, kept as text
    for place in empty_places:
        assert _tree(place) == [], place


def test_solve_with_run_dir_writes_there_only(empty_places, tmp_path):
    res = api.solve(api.load_study("table3_2_2stage_150kg"), run_dir=tmp_path / "run")
    assert res.summary["glom"] == pytest.approx(GLOM_TABLE_3_2, abs=0.05)  # thesis Table 3.2
    assert (tmp_path / "run").is_dir()
    assert _tree(empty_places[0]) == []


def test_run_is_the_cli_pipeline(tmp_path):
    out = api.run(api.load_study("table3_2_2stage_150kg"), reports_root=tmp_path / "reports")
    assert out.exit_code == 0
    assert out.result.summary["glom"] == pytest.approx(GLOM_TABLE_3_2, abs=0.05)  # thesis Table 3.2
    for name in ("summary.json", "report.md", "study.toml"):
        assert (out.run_dir / name).is_file(), name


def test_solve_rejects_what_is_not_a_study():
    with pytest.raises(TypeError, match="Study"):
        api.solve({"study": {}})


# ------------------------------------------------------------------ build_model


def test_build_model_is_not_set_up_and_embeds():
    study = api.load_study("delta3_gto")
    model = api.build_model(study)
    assert isinstance(model.group, om.Group)
    assert model.group._problem_meta is None  # not set up
    assert "final mass" in model.objective
    prob = om.Problem(reports=None)
    prob.model.add_subsystem("lv", model.group)
    with pytest.raises(RuntimeError, match="setup"):
        model.apply_guess(prob, path="lv")
    prob.setup(mode="fwd")
    with pytest.raises(ValueError, match="path"):
        model.apply_guess(prob)
    model.apply_guess(prob, path="lv")
    prob.run_model()
    # the guess starts at lift-off: GLOM 301454 kg (Eq 4.52 with Table 4.2 masses, tests/integration/test_delta3.py)
    assert prob.get_val("lv." + model.outputs["glom"], units="kg")[0] == pytest.approx(301454.0, abs=1e-6)
    assert prob.get_val("lv." + model.outputs["payload_mass"], units="kg")[0] == study.vehicle.payload_mass
    last = model.phase_names[-1]
    m = prob.get_val(f"lv.traj.{last}.timeseries.m", units="kg")
    assert prob.get_val("lv." + model.outputs["final_mass"], units="kg")[0] == m[-1, 0]
    # the group's objective is lvmdo's: max final mass (a negative ref: -1e4 kg, builder.objective_ref)
    prob.final_setup()
    (obj,) = prob.driver._objs.values()
    assert obj["ref"] == -1.0e4


def test_build_model_without_objective_declares_none():
    model = api.build_model(api.load_study("delta3_gto"), objective=False)
    assert model.objective is None
    prob = om.Problem(reports=None)
    prob.model.add_subsystem("lv", model.group)
    prob.setup(mode="fwd")
    prob.final_setup()
    assert not prob.driver._objs
    assert prob.driver._cons and prob.driver._designvars  # lvmdo's constraints and design variables stay


def test_build_model_of_a_coupled_design():
    study = api.load_study(STUDIES / "design_vega_peo_coupled_const.toml")
    model = api.build_model(study)
    assert {"propellant_mass:P80", "propellant_mass:Z23", "propellant_mass:Z9"} <= set(model.outputs)
    assert "GLOM" in model.objective
    prob = om.Problem(model.group, reports=None)
    prob.setup(mode="fwd")
    model.apply_guess(prob)
    prob.run_model()
    # the results component's GLOM is the design's
    assert prob.get_val(model.outputs["glom"]) == prob.get_val("design.glom.glom")


def test_embedded_coupled_design_solves_like_the_study():
    """A coupled design embedded in a user's problem, solved with the study's IPOPT options: thesis
    Table 5.5 (coupled, constant thrust, t_b = 90 s) GLOM 127,245 kg within the 2 % goal of
    tests/integration/test_design_study.py, on its coarse mesh (measured 127,006.66 kg, 54 iterations: the
    same digits and count as ``lvmdo run`` of that study, 2026-12-18)."""
    from lvmdo.drivers.study_driver import STUDY_IPOPT_SETTINGS

    coarse = {f"phases.{k}.segments": n for k, n in {0: 5, 1: 4, 2: 4, 3: 5}.items()}
    model = api.build_model(api.load_study(STUDIES / "design_vega_peo_coupled_const.toml", coarse))
    prob = om.Problem(reports=None)
    prob.model.add_subsystem("vega", model.group)
    prob.driver = api.make_driver("ipopt", tol=1e-6, max_iter=500, print_level=0, **STUDY_IPOPT_SETTINGS)
    prob.setup(mode="fwd")
    model.apply_guess(prob, path="vega")
    assert prob.run_driver().success
    glom = prob.get_val("vega." + model.outputs["glom"], units="kg")[0]
    assert glom == pytest.approx(127245.0, rel=0.02)
    # the trajectory lifts off with the designed GLOM (the lift-off constraint)
    assert prob.get_val(f"vega.traj.{model.phase_names[0]}.timeseries.m", units="kg")[0, 0] == pytest.approx(glom, abs=1e-6)


def test_build_model_rejects_what_is_not_one_model():
    with pytest.raises(StudyError, match="study.kind"):
        api.build_model(api.load_study("table3_2_2stage_150kg"))
    with pytest.raises(StudyError, match="decoupled"):
        api.build_model(api.load_study(STUDIES / "design_vega_peo_decoupled.toml"))


def test_headline_masses_partials():
    prob = om.Problem(reports=None)
    prob.model.add_subsystem("c", HeadlineMassesComp())
    prob.setup(force_alloc_complex=True)
    prob.set_val("c.m_final", 7529.7)
    assert_partials(prob, method="cs", atol=1e-12, rtol=1e-12)
    prob.run_model()
    assert prob.get_val("c.final_mass")[0] == 7529.7


def test_make_driver_by_name():
    drv = api.make_driver("slsqp", tol=1e-9, coloring=False)
    assert isinstance(drv, om.ScipyOptimizeDriver) and drv.options["tol"] == 1e-9
    from lvmdo.drivers.names import UnknownDriver

    with pytest.raises(UnknownDriver):
        api.make_driver("no-such-driver")


# ------------------------------------------------------------------ the examples


def _example_module(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("name, comp", [("embed_delta3", "RevenueComp"), ("embed_staging_design", "IdealDeltaVComp")])
def test_example_components_partials(name, comp):
    mod = _example_module(name)
    prob = om.Problem(reports=None)
    if comp == "RevenueComp":
        prob.model.add_subsystem("c", mod.RevenueComp(price=mod.PRICE_PER_KG))
    else:
        prob.model.add_subsystem("c", mod.IdealDeltaVComp(isp=list(mod.ISP)))
    prob.setup(force_alloc_complex=True)
    if comp == "IdealDeltaVComp":
        prob.set_val("c.stage_mass", [9993.5, 1364.9])
        prob.set_val("c.propellant_mass", [8494.5, 1173.8])
        prob.set_val("c.payload_mass", 150.0)
    assert_partials(prob, method="cs", atol=1e-8, rtol=1e-8, packages=("lvmdo", "embed_"))


def test_embed_staging_design_example(tmp_path):
    p = _python([str(EXAMPLES / "embed_staging_design.py")], cwd=tmp_path, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr[-3000:]
    glom = float(re.search(r"GLOM \(SLSQP on VehicleDesignGroup\): ([\d.]+) kg", p.stdout).group(1))
    lagrange = float(re.search(r"GLOM \(Lagrange, StagingComp\): ([\d.]+) kg", p.stdout).group(1))
    stages = re.search(r"stage masses ([\d.]+) / ([\d.]+) kg", p.stdout).groups()
    assert glom == pytest.approx(GLOM_TABLE_3_2, abs=0.05)  # thesis Table 3.2 (printed to 0.1 kg)
    assert glom == pytest.approx(lagrange, abs=0.01)  # the driver's optimum is the Lagrange method's
    # Table 3.2 stage masses 9993 (truncated) and 1365 kg
    assert float(stages[0]) == pytest.approx(9993.5, abs=0.5) and float(stages[1]) == pytest.approx(1365.0, abs=0.5)


def test_embed_delta3_example(tmp_path):
    p = _python([str(EXAMPLES / "embed_delta3.py")], cwd=tmp_path, timeout=900)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    final = float(re.search(r"final mass: ([\d.]+) kg", p.stdout).group(1))
    assert final == pytest.approx(DELTA3_FINAL_MASS, abs=0.01)  # tests/integration/test_delta3.py: thesis / GPOPS optimum
    revenue = float(re.search(r"payload revenue: ([\d.]+) M\$", p.stdout).group(1))
    assert revenue == pytest.approx(final * 20_000.0 / 1e6, abs=0.01)  # the user's component: 20,000 $/kg


def test_example_paths_are_only_package_data():
    """The examples name no repository file: they work from a wheel install (shipped studies by name)."""
    for path in EXAMPLES.glob("*.py"):
        text = path.read_text()
        assert "studies/" not in text and "components/" not in text and "__file__" not in text, path
