"""Mesh refinement (lvmdo.trajectory.refine) on a real case: Delta III to GTO (thesis Sec 4.2)
on a deliberately coarse grid, 3 segments of order 3 per phase.

Measured (2 cores shared, nice 10; cold coloring cache), tolerance 1e-7, 2 passes, ~31 s:

====  ==============================  =========  =================================
pass  segments (boost6/boost3/core/upper) NLP      max error estimate (per phase)
====  ==============================  =========  =================================
0     3/3/3/3, order 3                23 it.     6.4e-4 / 3.0e-4 / 4.1e-4 / 2.1e-3
1     3/3/3/3, order 6                18 it.     6.6e-7 / 1.2e-7 / 1.9e-7 / 3.7e-6
2     6/4/5/5, order 6                22 it.     2.8e-8 / 7.0e-8 / 2.4e-8 / 6.5e-8
====  ==============================  =========  =================================

final mass 7529.6 kg (coarse grid) → 7529.7045 kg (refined), published 7529.712 kg; re-simulated
final position vs collocation 54 m → 0.049 m, velocity 0.19 → 0.00035 m/s; fixture wall ~40 s.
"""
import time
from pathlib import Path

import numpy as np
import pytest

from lvmdo.catalog import read_study_dict
from lvmdo.study.loader import apply_overrides, validate_study

ROOT = Path(__file__).resolve().parents[2]
#: Betts (SOCS), Practical Methods for Optimal Control, 2nd ed. 2010, Delta III example; the
#: study file's reference (studies/delta3_gto.toml)
DELTA3_FINAL_MASS = 7529.712  # kg
TOL = 1.0e-7


@pytest.fixture(scope="module")
def refined(tmp_path_factory):
    from lvmdo.approaches.trajectory_study import openmdao_workdir
    from lvmdo.drivers import coloring_cache, make_study_driver
    from lvmdo.post.resimulate import resimulate
    from lvmdo.post.solution import extract_solution
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import apply_guess
    from lvmdo.trajectory.refine import refine

    overrides = [f"phases.{k}.segments=3" for k in range(4)] + [
        "solve.refine_iterations=2", f"solve.refine_tolerance={TOL}"]
    study = validate_study(apply_overrides(read_study_dict(ROOT / "studies" / "delta3_gto.toml"), overrides))
    with openmdao_workdir(tmp_path_factory.mktemp("refine")):
        t0 = time.perf_counter()
        tp = build_trajectory_problem(study, driver=make_study_driver(study.driver))
        coloring_cache.use_cached(tp.prob)
        apply_guess(study, tp)
        out0 = tp.prob.run_driver()
        coarse = extract_solution(tp)
        resim0 = resimulate(study, tp, coarse)
        out = refine(study, tp, initial=out0)
        wall = time.perf_counter() - t0
        tp.prob.cleanup()
    fine = extract_solution(tp)  # the timeseries of the refined grid
    resim1 = resimulate(study, tp, fine)
    return dict(study=study, tp=tp, out=out, coarse=coarse, fine=fine, resim0=resim0, resim1=resim1, wall=wall)


def test_refinement_meets_tolerance_and_grows_the_grid(refined):
    passes = refined["tp"].settings["refinement"]
    assert refined["out"].success
    assert [p["nlp"]["status"] for p in passes] == ["optimal"] * len(passes)
    first, last = passes[0], passes[-1]
    assert not first["tolerance_met"] and last["tolerance_met"]
    for a, b in zip(first["phases"], last["phases"]):
        assert b["max_error"] <= TOL
        assert b["max_error"] < a["max_error"] / 1e3  # measured: factors 2e4-3e4 per phase
        assert b["nodes"] > a["nodes"]
    assert any(b["segments"] > a["segments"] for a, b in zip(first["phases"], last["phases"]))
    import json
    json.dumps(passes)  # the record goes into summary.json as is


def test_refined_final_mass_matches_betts(refined):
    """Final mass within 0.05 kg (7e-6) of Betts' 7529.712 kg; the coarse grid is 0.11 kg off
    (measured 7529.600 kg), the refined one 0.008 kg (7529.7045 kg)."""
    m_coarse = float(refined["coarse"].phases[-1]["m"][-1])
    m_fine = float(refined["fine"].phases[-1]["m"][-1])
    assert m_fine == pytest.approx(DELTA3_FINAL_MASS, abs=0.05)
    assert abs(m_fine - DELTA3_FINAL_MASS) < abs(m_coarse - DELTA3_FINAL_MASS)


def test_refined_grid_post_processing(refined):
    """extract_solution and the chained DOP853 re-simulation (independent numpy equations of
    motion) work on the refined grid, and the re-simulated final position agrees better with
    the collocation than on the coarse grid (an error check independent of Dymos's estimate)."""
    tp, fine = refined["tp"], refined["fine"]
    last = refined["tp"].settings["refinement"][-1]["phases"]
    assert [len(p["time"]) for p in fine.phases] == [r["nodes"] for r in last]
    for p in fine.phases:
        assert np.all(np.diff(p["time"]) >= 0)
    e0, e1 = refined["resim0"]["position_error"], refined["resim1"]["position_error"]
    assert e1 < e0 / 10, (e0, e1)  # measured 54 m -> 0.049 m
    assert tp.prob.get_val("orbit.a")[0] == pytest.approx(24361140.0, rel=1e-6)  # target a (Eq 4.61)


def test_refinement_with_coasts_and_polygon_path_constraints(tmp_path):
    """Taurus SSO (thesis Sec 4.4): one hp pass on a mission with a coast phase (its thrust
    direction is a fixed control; as a (3,) parameter Dymos's error estimate could not set it)
    and α / qα octagons (4 values per unique node, re-indexed for the new grid). Measured: pass 0
    optimal in 52 iterations, 804.07 kg; after the pass optimal, 804.92 kg (+0.1 %), ~35 s."""
    from lvmdo.approaches.trajectory_study import solve
    from lvmdo.trajectory.phases import unique_path_nodes

    study = validate_study(apply_overrides(read_study_dict(ROOT / "studies" / "taurus_sso.toml"),
                                           ["solve.refine_iterations=1"]))
    res = solve(study, tmp_path)
    s = res.summary
    assert s["status"] == "optimal", s["nlp"]["message"]
    passes = s["refinement"]
    assert passes[0]["nlp"]["status"] == "optimal"
    errs = {p["phase"]: p["max_error"] for p in passes[0]["phases"]}
    assert set(errs) == {"castor120", "orion50sg", "orion50", "coast", "orion38"}
    assert all(np.isfinite(e) and e > 0 for e in errs.values())
    # refining changes the optimum little (the coarse grid's 804.07 kg, measured)
    assert s["payload_mass"] == pytest.approx(passes[0]["nlp"]["objective"], rel=5e-3)
    tp = res.data["problem"]
    phase = tp.traj.phases._get_subsystem("castor120")
    cons = tp.prob.model.get_constraints()
    key = next(k for k in cons if "castor120" in k and ".alpha_proj" in k)
    assert cons[key]["size"] == 4 * len(unique_path_nodes(phase.options["transcription"]))
