"""lvmdo.upstream: the three speed-ups of OpenMDAO / Dymos change no number, are in place only
inside speedups() on the checked versions, and leave OpenMDAO's and Dymos's originals behind."""
import gc
import json
import logging
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import dymos
import numpy as np
import openmdao
import openmdao.api as om
import pytest
import scipy.sparse as sp
from dymos.transcriptions.common import ControlInterpComp, control_comp
from openmdao.core import total_jac
from openmdao.core.component import Component
from openmdao.test_suite.components.sellar import SellarDis1withDerivatives
from openmdao.utils import coloring

from lvmdo import upstream
from lvmdo.drivers.study_driver import STUDY_COLORING, make_study_driver
from lvmdo.study import default_study_path, load_study
from lvmdo.trajectory.builder import build_trajectory_problem
from lvmdo.trajectory.guess import apply_guess

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "studies"


def _originals():
    """What OpenMDAO and Dymos hold at the three patched places (by identity)."""
    return (control_comp.sp, total_jac._TotalJacInfo.simul_coloring_jac_setter,
            coloring._get_total_jac_sparsity)


@pytest.fixture(autouse=True)
def _speedups_on(monkeypatch):
    monkeypatch.delenv(upstream.ENV_OFF, raising=False)
    assert not any(p.active for p in upstream.PATCHES)  # no test leaves one in place
    yield
    assert not any(p.active for p in upstream.PATCHES)


# -- scope: import, restore, nesting, switch, gates ---------------------------------------------

def test_importing_lvmdo_patches_nothing():
    """A fresh interpreter that imports every lvmdo module finds OpenMDAO's and Dymos's own
    objects at the three places the speed-ups patch (identity with what it held before)."""
    code = textwrap.dedent("""
        import importlib, json, pkgutil
        from dymos.transcriptions.common import control_comp
        from openmdao.core import total_jac
        from openmdao.utils import coloring
        def held():
            return [id(control_comp.sp), id(total_jac._TotalJacInfo.simul_coloring_jac_setter),
                    id(coloring._get_total_jac_sparsity)]
        before = held()
        import lvmdo
        names = [m.name for m in pkgutil.walk_packages(lvmdo.__path__, "lvmdo.")
                 if m.name != "lvmdo.__main__"]  # runs the CLI
        for name in names:
            importlib.import_module(name)
        print(json.dumps({"same": held() == before, "modules": len(names)}))
    """)
    env = dict(os.environ, OPENMDAO_USE_MPI="0")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env=env,
                       timeout=300)
    assert p.returncode == 0, p.stderr[-3000:]
    out = json.loads(p.stdout.strip().splitlines()[-1])
    assert out["modules"] > 100  # every module of the package, upstream and the builder among them
    assert out["same"]


def test_speedups_installs_and_restores_by_identity_nesting_safe():
    before = _originals()
    assert control_comp.sp is sp
    with upstream.speedups():
        assert control_comp.sp.kron is upstream.memo_kron
        assert total_jac._TotalJacInfo.simul_coloring_jac_setter is upstream.fast_simul_coloring_jac_setter
        assert coloring._get_total_jac_sparsity is upstream.structural_get_total_jac_sparsity
        assert [s.active for s in upstream.status()] == [True, True, True]
        with upstream.speedups():  # an inner block (e.g. run_driver -> final_setup) only counts
            assert coloring._get_total_jac_sparsity is upstream.structural_get_total_jac_sparsity
        assert coloring._get_total_jac_sparsity is upstream.structural_get_total_jac_sparsity
        assert control_comp.sp.kron is upstream.memo_kron
    after = _originals()
    assert all(a is b for a, b in zip(after, before))
    assert [s.reason for s in upstream.status()] == ["available (installed inside lvmdo.upstream.speedups())"] * 3
    # an exception inside the block restores as well
    with pytest.raises(RuntimeError):
        with upstream.speedups():
            raise RuntimeError("inside")
    assert all(a is b for a, b in zip(_originals(), before))


def test_environment_switches_them_off(monkeypatch):
    before = _originals()
    monkeypatch.setenv(upstream.ENV_OFF, "1")
    assert not upstream.enabled()
    with upstream.speedups():
        assert all(a is b for a, b in zip(_originals(), before))
        assert [s.reason for s in upstream.status()] == ["switched off (LVMDO_NO_SPEEDUPS=1)"] * 3
        assert upstream.applicable() == ()
    monkeypatch.setenv(upstream.ENV_OFF, "0")
    assert upstream.enabled()
    assert upstream.applicable() == ("dymos_kron", "colored_scatter", "structural_sparsity")


@pytest.mark.parametrize("package, version, skipped", [
    ("openmdao", "3.46.0", {"colored_scatter", "structural_sparsity"}),
    ("openmdao", "3.44.2", {"colored_scatter", "structural_sparsity"}),
    ("dymos", "1.16.0.dev0", {"dymos_kron"}),
    ("dymos", "1.14.1", {"dymos_kron"}),
])
def test_outside_the_checked_versions_a_patch_is_skipped(monkeypatch, caplog, package, version, skipped):
    """A version outside the checked range (OpenMDAO 3.45.x, Dymos 1.15.x) keeps that package's
    own code, says so in status() and logs it once at INFO; the other package's patches still go in."""
    monkeypatch.setattr({"openmdao": openmdao, "dymos": dymos}[package], "__version__", version)
    upstream._LOGGED.clear()
    before = dict(zip(("dymos_kron", "colored_scatter", "structural_sparsity"), _originals()))
    caplog.set_level(logging.INFO, logger="lvmdo.upstream")
    for _ in range(2):
        with upstream.speedups():
            now = dict(zip(before, _originals()))
            for name in before:
                assert (now[name] is before[name]) is (name in skipped), name
            st = {s.name: s for s in upstream.status()}
            for name in skipped:
                assert not st[name].active
                assert f"{package} {version} is outside the checked range" in st[name].reason
    msgs = [r.getMessage() for r in caplog.records if r.name == "lvmdo.upstream"]
    assert len(msgs) == len(skipped) and all(r.levelno == logging.INFO for r in caplog.records
                                            if r.name == "lvmdo.upstream")
    assert all("outside the checked range" in m for m in msgs)


def test_a_changed_source_is_skipped(monkeypatch):
    """Same version, other source of the replaced function (a patch release that changed it):
    OpenMDAO's function stays."""
    monkeypatch.setattr(upstream.STRUCTURAL_SPARSITY, "sha256", frozenset({"0" * 64}))
    with upstream.speedups():
        assert coloring._get_total_jac_sparsity is not upstream.structural_get_total_jac_sparsity
        assert coloring._get_total_jac_sparsity.__module__ == "openmdao.utils.coloring"
        st = {s.name: s for s in upstream.status()}
        assert "differs from the checked one" in st["structural_sparsity"].reason
        assert st["colored_scatter"].active and st["dymos_kron"].active


def _small_problem(cls):
    p = cls(reports=None)
    p.model.add_subsystem("x", om.IndepVarComp("x", np.ones(5)))
    p.model.add_subsystem("sq", om.ExecComp("y = (x - 3)**2", x=np.ones(5), y=np.ones(5), has_diag_partials=True))
    p.model.add_subsystem("tot", om.ExecComp("s = sum(x)", x=np.ones(5)))
    p.model.connect("x.x", "sq.x")
    p.model.connect("sq.y", "tot.x")
    p.model.add_design_var("x.x", lower=-10, upper=10)
    p.model.add_objective("tot.s")
    p.model.add_constraint("sq.y", upper=100.0)  # diagonal rows: 2 reverse colors instead of 6 rows
    p.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", tol=1e-10, disp=False)
    p.driver.declare_coloring()
    p.setup(mode="rev")
    return p


@pytest.mark.parametrize("how", ["lvmdo problem", "embedded with speedups()", "plain om.Problem"])
def test_the_coloring_of_a_run_driver_uses_them_where_asked(tmp_path, monkeypatch, how):
    """lvmdo's SpeedupsProblem runs its solve inside speedups(); an om.Problem of the user's own
    gets them with ``with upstream.speedups(): prob.run_driver()``, and not otherwise. Shown by
    the method recorded in the total coloring, and the optimum x = 3 (min sum (x-3)^2)."""
    monkeypatch.chdir(tmp_path)
    p = _small_problem(upstream.SpeedupsProblem if how == "lvmdo problem" else om.Problem)
    if how == "embedded with speedups()":
        with upstream.speedups():
            p.run_driver()
    else:
        p.run_driver()
    method = p.driver._coloring_info.coloring._meta.get("method", "")
    assert method.startswith("lvmdo structural") is (how != "plain om.Problem")
    np.testing.assert_allclose(p.get_val("x.x"), 3.0, atol=1e-5)


# -- dymos_kron ---------------------------------------------------------------------------------

def test_memo_kron_equals_scipy_and_is_computed_once():
    # independent calculation: scipy.sparse.kron itself, for a random sparse matrix
    rng = np.random.default_rng(7)
    a = sp.random(12, 9, density=0.3, random_state=rng, format="csr")
    for k in (1, 3):
        got = upstream.memo_kron(a, sp.eye(k), format="csr")
        ref = sp.kron(a, sp.eye(k), format="csr")
        assert got.format == "csr"
        np.testing.assert_array_equal(got.toarray(), ref.toarray())
        assert upstream.memo_kron(a, sp.eye(k), format="csr") is got  # the second call is the cached one
    # not an identity: no caching, scipy's product
    b = sp.diags([2.0, 2.0, 2.0])
    one, two = upstream.memo_kron(a, b, format="csr"), upstream.memo_kron(a, b, format="csr")
    assert one is not two
    np.testing.assert_array_equal(one.toarray(), sp.kron(a, b).toarray())
    # the entry goes with its matrix
    key = (id(a), 3, "csr")
    assert key in upstream._KRON_CACHE
    del a, got, ref, one, two
    gc.collect()
    assert key not in upstream._KRON_CACHE


def test_control_interp_partials_unchanged_on_a_mission():
    """Every ControlInterpComp partial of Delta III (four phases) with the memoised kron equals
    Dymos's own (plain scipy kron), at the guess."""
    study = load_study(default_study_path())
    tp = build_trajectory_problem(study, driver=make_study_driver(study.driver))
    prob = tp.prob
    prob.final_setup()
    apply_guess(study, tp)
    prob.run_model()
    comps = [c for c in prob.model.system_iter(recurse=True, typ=Component) if isinstance(c, ControlInterpComp)]
    assert len(comps) == 4

    def partials():
        out = {}
        for c in comps:
            c._linearize()
            for key, meta in c._subjacs_info.items():
                val = meta.get("val")
                out[key] = None if val is None else np.array(val.toarray() if sp.issparse(val) else val, copy=True)
        return out

    with upstream.speedups():
        assert control_comp.sp.kron is upstream.memo_kron
        fast = partials()
    assert control_comp.sp is sp  # Dymos as shipped
    plain = partials()
    assert fast.keys() == plain.keys() and len(fast) > 0
    for key in fast:
        if fast[key] is None:
            continue
        np.testing.assert_array_equal(fast[key], plain[key], err_msg=str(key))


# -- colored_scatter ----------------------------------------------------------------------------

@pytest.mark.parametrize("study_name", ["delta3_gto", "taurus_sso"])
def test_colored_jacobian_equals_openmdaos_setter(study_name):
    """The colored total Jacobian of a mission at its guess with the fast setter equals, entry for
    entry, the one of OpenMDAO's own column-by-column setter (independent calculation: the same
    solves scattered by OpenMDAO's code)."""
    from openmdao.utils.coloring import compute_total_coloring

    study = load_study(STUDIES / f"{study_name}.toml")
    driver = make_study_driver(study.driver)
    tp = build_trajectory_problem(study, driver=driver)
    prob = tp.prob
    prob.final_setup()
    apply_guess(study, tp)
    prob.run_model()
    coloring_ = compute_total_coloring(prob, num_full_jacs=1)
    of, wrt = driver._get_ordered_nl_responses(), list(driver._designvars)

    def jacobian():
        driver._coloring_info.coloring = coloring_
        driver._total_jac = None
        return driver._compute_totals(of=of, wrt=wrt, return_format="array", driver_scaling=False).copy()

    with upstream.speedups():
        assert upstream.COLORED_SCATTER.active, upstream.status()
        assert total_jac._TotalJacInfo.simul_coloring_jac_setter is upstream.fast_simul_coloring_jac_setter
        fast = jacobian()
    assert total_jac._TotalJacInfo.simul_coloring_jac_setter is upstream.COLORED_SCATTER.original
    plain = jacobian()
    assert np.count_nonzero(plain) > 1000
    np.testing.assert_array_equal(fast, plain)


# -- structural_sparsity ------------------------------------------------------------------------

@pytest.mark.parametrize("study_name", ["delta3_gto", "vega_leto", "design_vega_peo_coupled_const",
                                        "design_vega_peo_coupled_shaped"])
def test_study_coloring_sparsity_is_the_full_sparsity(study_name):
    """The total sparsity behind a study's coloring, three ways, entry for entry identical on
    lvmdo's explicit (feed-forward) trajectory and coupled-design models:

    - OpenMDAO's from ONE Jacobian of random positive partials (STUDY_COLORING), against the union
      of OpenMDAO's default three with fresh random partials (the independent calculation);
    - lvmdo.upstream's structural sparsity from the declared partials and connections, no solves,
      against both. The shaped design (thrust-knot design variables, 33 forward colors) and a
      mission with a budget fed through negative src_indices are among the cases.
    """
    study = load_study(STUDIES / f"{study_name}.toml")
    extension = None
    if study.study.kind == "design":
        from lvmdo.design.coupling import DesignCoupling
        from lvmdo.vehicle.design import designed_stages, reference_design, trajectory_study

        stages = designed_stages(study)
        values = reference_design(study, stages)
        extension = DesignCoupling(study, stages, values)
        study = trajectory_study(study, stages, values)
    tp = build_trajectory_problem(study, make_study_driver(study.driver), extension=extension)
    prob = tp.prob
    prob.final_setup()
    assert prob.driver._coloring_info.num_full_jacs == STUDY_COLORING["num_full_jacs"] == 1
    prob.run_model()
    openmdao_sparsity = coloring._get_total_jac_sparsity  # OpenMDAO's own: outside speedups()
    assert openmdao_sparsity.__module__ == "openmdao.utils.coloring"
    one = openmdao_sparsity(prob, num_full_jacs=1)[0].toarray()
    three = openmdao_sparsity(prob, num_full_jacs=3)[0].toarray()
    assert one.sum() > 0
    assert np.array_equal(one, three)
    ofs, wrts, _ = prob.model._get_totals_metadata(prob.driver, None, None)
    with upstream.speedups():
        assert coloring._get_total_jac_sparsity is upstream.structural_get_total_jac_sparsity
        structural, meta = coloring._get_total_jac_sparsity(prob, of=ofs, wrt=wrts)
    assert meta["method"].startswith("lvmdo structural")
    assert np.array_equal(structural.toarray(), one)


def test_structural_sparsity_small_models():
    """The structural sparsity on small models, against OpenMDAO's own sparsity (random partials,
    full Jacobians) as the independent calculation: an explicit chain with a dense subjac, a
    diagonal one, negative src_indices and an indexed constraint gives the same pattern from the
    declared partials; a model with an implicit component, and the same explicit chain under a
    DirectSolver (whose LU round-off OpenMDAO's pattern keeps), fall back to OpenMDAO's
    computation (same pattern, no 'lvmdo structural' method)."""

    def explicit(negative=True):
        p = om.Problem()
        p.model.add_subsystem("x", om.IndepVarComp("x", np.ones(5)))
        p.model.add_subsystem("sq", om.ExecComp("y = x**2", x=np.ones(5), y=np.ones(5), has_diag_partials=True))
        p.model.add_subsystem("tot", om.ExecComp("s = sum(x)", x=np.ones(3)))
        p.model.add_subsystem("last", om.ExecComp("z = 2*w", w=1.0))
        p.model.connect("x.x", "sq.x")
        p.model.connect("sq.y", "tot.x", src_indices=[0, 2, 4])
        p.model.connect("sq.y", "last.w", src_indices=[-2 if negative else 3])
        p.model.add_design_var("x.x")
        p.model.add_constraint("sq.y", indices=[-1 if negative else 4, 1], upper=3.0)
        p.model.add_constraint("last.z", upper=1.0)
        p.model.add_objective("tot.s")
        return p

    def implicit():
        p = om.Problem()
        p.model.add_subsystem("d1", SellarDis1withDerivatives(), promotes=["*"])
        p.model.add_subsystem("bal", om.BalanceComp("y2", val=1.0, lhs_name="y1", rhs_val=3.16), promotes=["*"])
        p.model.nonlinear_solver = om.NewtonSolver(solve_subsystems=False, iprint=-1)
        p.model.linear_solver = om.DirectSolver()
        p.model.add_design_var("x", lower=0, upper=10)
        p.model.add_design_var("z", lower=0, upper=10)
        p.model.add_objective("y2")
        return p

    def explicit_direct():  # OpenMDAO 3.45's assembled Jacobian rejects negative src_indices
        p = explicit(negative=False)
        p.model.linear_solver = om.DirectSolver()
        return p

    for build, structural in ((explicit, True), (implicit, False), (explicit_direct, False)):
        p = build()
        p.driver = om.ScipyOptimizeDriver()
        p.setup(mode="fwd")
        p.run_model()
        ofs, wrts, _ = p.model._get_totals_metadata(p.driver, None, None)
        ref = coloring._get_total_jac_sparsity(p, num_full_jacs=3, of=ofs, wrt=wrts)[0].toarray()
        with upstream.speedups():
            J, meta = coloring._get_total_jac_sparsity(p, of=ofs, wrt=wrts)
        assert ("lvmdo structural" in meta.get("method", "")) is structural
        assert np.array_equal(J.toarray(), ref)
        if structural:  # rows s = y0 + y2 + y4, y[-1], y[1], z = 2 y[-2]; columns x[0..4]
            assert list(ofs) == ["tot.s", "sq.y", "last.z"]
            assert np.array_equal(ref.astype(int), [[1, 0, 1, 0, 1], [0, 0, 0, 0, 1], [0, 1, 0, 0, 0],
                                                    [0, 0, 0, 1, 0]])


# -- the same solves with and without them ------------------------------------------------------

#: coarse mesh of the coupled design in the default test run (as tests/integration/test_design_study.py)
COARSE = {0: 5, 1: 4, 2: 4, 3: 5}


def _solve_delta3(tmp):
    from lvmdo.approaches.trajectory_study import solve_nlp
    from lvmdo.trajectory.strategy import run_strategy

    study = load_study(STUDIES / "delta3_gto.toml")
    hist = []
    run = solve_nlp(study, tmp, lambda d: build_trajectory_problem(study, driver=d), run_strategy,
                    progress=hist.append, record=False)
    tp = run["tp"]
    return run, hist, float(tp.prob.get_val(f"traj.{tp.last}.timeseries.m", units="kg")[-1, 0])


def _solve_coupled(tmp):
    from lvmdo.approaches.design_study import solve_design_nlp
    from lvmdo.catalog import read_study_dict
    from lvmdo.study.loader import apply_overrides, validate_study
    from lvmdo.vehicle.design import designed_stages, reference_design

    overrides = [f"phases.{k}.segments={n}" for k, n in COARSE.items()]
    study = validate_study(apply_overrides(read_study_dict(STUDIES / "design_vega_peo_coupled_const.toml"),
                                           overrides))
    stages = designed_stages(study)
    hist = []
    run, _ = solve_design_nlp(study, stages, reference_design(study, stages), tmp, progress=hist.append)
    return run, hist, float(run["tp"].prob.get_val("design.glom.glom", units="kg")[0])


@pytest.mark.slow
@pytest.mark.parametrize("case, reference, tolerance", [
    # Delta III GTO final mass: Betts (SOCS) 7529.712 kg, PSOPT 7529.661 kg (tests/integration/test_delta3.py)
    ("delta3", 7529.712, 0.5),
    # coupled constant-thrust Vega design, coarse mesh: thesis Table 5.5 GLOM 127,245 kg, 2 % goal
    # (tests/integration/test_design_study.py)
    ("coupled", 127245.0, 0.02 * 127245.0),
])
def test_same_iterates_with_and_without_speedups(tmp_path, monkeypatch, case, reference, tolerance):
    """Delta III and the coupled constant-thrust design, solved once with the speed-ups and once
    with LVMDO_NO_SPEEDUPS=1 (OpenMDAO's and Dymos's own code; the independent calculation): the
    same IPOPT path. Measured on this tree (OpenMDAO 3.45.1, Dymos 1.15.1): bit-for-bit the same
    iterates — 28 / 54 iterations, every iteration's objective, inf_pr and inf_du equal, the final
    objectives and design variables equal to 0.0 — as the three patches change no number; asserted
    with the bounds the issue sets (objective 1e-9, design variables 1e-8 relative) and the
    iteration history exactly. The coloring cache is off so that each run computes its coloring
    (with the speed-ups from the declared partials, without them from OpenMDAO's Jacobian)."""
    monkeypatch.setenv("LVMDO_NO_COLORING_CACHE", "1")
    solve = {"delta3": _solve_delta3, "coupled": _solve_coupled}[case]
    out = {}
    for label, off in (("on", "0"), ("off", "1")):
        monkeypatch.setenv(upstream.ENV_OFF, off)
        (tmp_path / label).mkdir()
        run, hist, mass = solve(tmp_path / label)
        driver = run["driver"]
        assert run["status"] == "optimal", (label, run["info"])
        assert mass == pytest.approx(reference, abs=tolerance), label
        out[label] = {
            "iterations": run["info"]["iterations"],
            "objective": float(np.ravel(list(driver.get_objective_values().values())[0])[0]),
            "x": np.concatenate([np.ravel(v) for v in driver.get_design_var_values().values()]),
            "history": [(h["objective"], h["inf_pr"], h["inf_du"]) for h in hist],
            "method": driver._coloring_info.coloring._meta.get("method", "OpenMDAO"),
        }
    on, off = out["on"], out["off"]
    assert on["method"].startswith("lvmdo structural") and off["method"] == "OpenMDAO"  # both code paths ran
    assert on["iterations"] == off["iterations"] > 0
    assert abs(on["objective"] - off["objective"]) <= 1e-9 * abs(off["objective"])
    np.testing.assert_allclose(on["x"], off["x"], rtol=1e-8, atol=0.0)
    assert on["history"] == off["history"]
