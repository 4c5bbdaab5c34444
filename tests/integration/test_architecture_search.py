"""The genetic architecture search (issue 23 item 2: ``[architecture] search = "genetic"``) through the
DOE machinery. The default suite replaces each coupled design by its reference sizing's ideal GLOM
(the DOE's solve hook), so the search, its records and its resume are tested in seconds against an
exhaustive evaluation of the same space; the search with real designs runs behind ``validation``."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from cli_helpers import run_lvmdo

from lvmdo.result import Result
from lvmdo.staging.budget import delta_v_budget
from lvmdo.study import load_study
from lvmdo.study.architecture_design import architectures_of, requirement_si
from lvmdo.vehicle.template import LIFTOFF_TW, reference_sizing

ROOT = Path(__file__).resolve().parents[2]
SEARCH = "studies/arch_small_launcher_search.toml"


def _study(tmp_path, **genetic):
    text = (ROOT / SEARCH).read_text(encoding="utf-8").replace("case_reports = true", "case_reports = false")
    for k, v in genetic.items():
        text = text.replace(f"\n{k} = ", f"\n{k} = {v}\n# was: ", 1)
    path = tmp_path / "search.toml"
    path.write_text(text, encoding="utf-8")
    return load_study(path)


def _ideal_hook(study, calls=None, stop_at=None):
    """A design replaced by its ideal GLOM (the reference sizing, Ch. 3 Eq 3.39)."""
    design = architectures_of(study)

    def hook(case, case_study, run_dir):
        name = case.factors["architecture"]
        if calls is not None:
            calls.append(name)
            if stop_at is not None and len(calls) == stop_at:
                raise KeyboardInterrupt  # the run dies here, with the case in flight
        return Result("design", "optimal", {"glom": design.references[name]["glom_ideal"]})

    return hook


def _exhaustive_best(study):
    """The least ideal GLOM of every architecture of the space, sized one by one."""
    req = requirement_si(study)
    dv = delta_v_budget(req["perigee_altitude"], req["apogee_altitude"], req["inc"], req["latitude"],
                        thrust_to_weight=LIFTOFF_TW).total
    space = architectures_of(study).space
    best = (float("inf"), None)
    for name, stages, _ in space.enumerate():
        if not any(s.kind == "solid" for s in stages):
            continue
        try:
            glom = reference_sizing(req, stages, dv)["glom_ideal"]
        except ValueError:  # no staging solution: infeasible
            continue
        best = min(best, (glom, name))
    return best, len(space.enumerate())


def test_search_finds_the_best_ideal_architecture_of_the_space(tmp_path):
    from lvmdo.pipeline.architecture import run_architectures

    study = _study(tmp_path)
    (glom, name), n_space = _exhaustive_best(study)
    out = run_architectures(study, reports_root=tmp_path / "r", solve_hook=_ideal_hook(study))
    s = out.result.summary
    search = s["search"]
    assert search["space_size"] == n_space == 420  # 2-4 stages, solid or AVUM top, 4 materials per solid
    assert s["best"] == name and s["architectures"][0]["glom"] == pytest.approx(glom, rel=1e-12)
    # designed (or found infeasible) at most population + (generations - 1) x (population - elite)
    assert search["designed"] + search["infeasible"] <= 8 + 7 * 7 < n_space / 5
    bests = [h["best_glom"] for h in search["history"]]
    assert bests == sorted(bests, reverse=True)  # the elite: never worse than before
    assert s["status"] == "optimal" and s["n_cases"] == search["designed"]
    assert not out.run_dir.name.startswith(".")  # complete: its final name
    assert json.loads((out.run_dir / "doe.json").read_text())["search"] == "genetic"


def test_search_resumes_after_a_kill_without_designing_again(tmp_path):
    from lvmdo.doe.table import read_records
    from lvmdo.pipeline.architecture import run_architectures

    fresh_calls = []
    study = _study(tmp_path)
    fresh = run_architectures(study, reports_root=tmp_path / "fresh", solve_hook=_ideal_hook(study, fresh_calls))
    study = _study(tmp_path)
    calls = []
    with pytest.raises(KeyboardInterrupt):
        run_architectures(study, reports_root=tmp_path / "r", solve_hook=_ideal_hook(study, calls, stop_at=20))
    partial = next((tmp_path / "r" / "arch_small_launcher_search").glob(".*.partial"))
    assert len(read_records(partial)) == 19  # the finished designs survived, the one in flight did not
    study = _study(tmp_path)
    again_calls = []
    again = run_architectures(study, reports_root=tmp_path / "r", resume=True,
                              solve_hook=_ideal_hook(study, again_calls))
    # the search replays: the 19 recorded designs are read back, the one in flight and the rest are designed
    assert again_calls == fresh_calls[19:]
    a, f = again.result.summary, fresh.result.summary
    assert a["search"]["history"] == f["search"]["history"]
    assert [r["glom"] for r in a["architectures"]] == [r["glom"] for r in f["architectures"]]


def test_bad_search_input_exit_2(tmp_path):
    for override, field in (("architecture.genetic.elite=8", "architecture.genetic.elite"),
                            ("architecture.genetic.population=1", "architecture.genetic.population"),
                            ('architecture.search="enumerate"', "architecture.search"),
                            ("architecture.propellant=[]", "architecture.propellant")):
        out = tmp_path / "reports"
        p = run_lvmdo("run", SEARCH, "--set", override, "--out", str(out), "--quiet")
        assert p.returncode == 2, (override, p.stderr)
        lines = p.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"error: {SEARCH}:{field}"), p.stderr
        assert not out.exists()
    shutil.rmtree(tmp_path / "reports", ignore_errors=True)


@pytest.mark.validation
def test_search_with_coupled_designs(tmp_path):
    """The shipped search with its real designs (two generations of 6): every design converged or
    reported, each bounded below by its ideal staging, the best a converged design."""
    p = run_lvmdo("run", SEARCH, "--json", "--quiet", "--out", str(tmp_path), "--set", "architecture.genetic.generations=2",
                  "--set", "architecture.genetic.population=6")
    assert p.returncode in (0, 1), p.stderr
    s = json.loads(p.stdout)
    assert s["search"]["designed"] + s["search"]["infeasible"] <= 6 + 5
    for r in s["architectures"]:
        if r["status"] in ("optimal", "acceptable"):
            assert r["glom"] > r["glom_ideal"]
    assert s["best"] is not None
