"""Full vehicle-design studies against the thesis's Ch. 5 tables (``pytest -m validation``).

Each study runs through the pipeline as ``lvmdo run`` does; the GLOM goal of the design issue is
±2 % of the thesis. Measured values (2 shared cores) are in the README's validation table.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lvmdo.constants import G0

pytestmark = pytest.mark.validation
STUDIES = Path(__file__).resolve().parents[2] / "studies"


def _run(name, tmp_path, *overrides):
    from lvmdo.pipeline import run_study
    from lvmdo.study import load_study

    return run_study(load_study(STUDIES / f"{name}.toml", overrides=list(overrides)), tmp_path).result


def _check_shape(stage, tr, t_max, slopes=(-0.02, 0.005)):
    """Eqs 5.3-5.5 / 5.7 on the optimal knots: knots <= T_max, max/min <= TR, slopes in bounds."""
    k = np.asarray(stage["knots"])
    assert k.max() <= t_max * (1 + 1e-6)
    assert k.max() / k.min() <= tr * (1 + 1e-6)
    n = len(k) - 1
    s = np.diff(k) / (stage["t_b"] / n)
    assert np.all(s >= slopes[0] * t_max * (1 + 1e-6)) and np.all(s <= slopes[1] * t_max * (1 + 1e-6))


def test_vega_shaped_constrained(tmp_path):
    """Table 5.6: GLOM 126,285 kg; t_b 96.85 / 67.28 / 120 s; a <= 4.5 g, q <= 55 kPa (Sec 5.2.2.2)."""
    res = _run("design_vega_peo_coupled_shaped", tmp_path)
    assert res.status == "optimal"
    d = res.summary["design"]
    assert d["glom"] == pytest.approx(126285.0, rel=0.02)
    ext = res.summary["path_extremes"]
    assert ext["max_q"] <= 55e3 * 1.001 and ext["max_axial_accel"] <= 4.5 * G0 * 1.001
    for s, tr, t_max in zip(d["stages"], (1.5, 2.2, 2.2), (3500e3, 1200e3, 250e3)):  # Eqs 5.5-5.6
        _check_shape(s, tr, t_max)
        assert 60.0 - 1e-6 <= s["t_b"] <= 120.0 + 1e-6


def test_vega_shaped_unconstrained(tmp_path):
    """Table 5.7: GLOM 119,860 kg."""
    res = _run("design_vega_peo_coupled_shaped_unconstrained", tmp_path)
    assert res.status == "optimal"
    assert res.summary["design"]["glom"] == pytest.approx(119860.0, rel=0.02)


def test_taurus_coupled(tmp_path):
    """Tables 5.13-5.14: GLOM 71,728 kg; t_b2 = t_b3 (Sec 5.2.3 item 5); a <= 50 m/s^2, q <= 120 kPa.

    The design comes out 2.9 % lighter (69,617 kg), outside the 2 % of the other designs: this
    model flies the real Taurus to 804.07 kg instead of the thesis's 787 kg (+2.2 %, Sec 4.4.3,
    tests/integration/test_missions.py), i.e. it carries a payload more cheaply; designing for 804.07 kg gives
    70,611 kg (-1.6 %), which test_taurus_designed_for_what_the_model_flies checks. Hence 3.5 %
    here, the 2.9 % measured plus margin."""
    res = _run("design_taurus_sso_coupled", tmp_path)
    assert res.status == "optimal"
    d = res.summary["design"]
    assert d["glom"] == pytest.approx(71728.0, rel=0.035)
    tb = {s["name"]: s["t_b"] for s in d["stages"]}
    assert tb["orion50sg"] == pytest.approx(tb["orion50"], abs=1e-6)
    ext = res.summary["path_extremes"]
    assert ext["max_q"] <= 120e3 * 1.001 and ext["max_axial_accel"] <= 50.0 * 1.001
    # the constant 4th stage sits on its lower thrust bound 22.727 kN = T_max,4 / TR_4 (Eqs 5.8-5.9
    # read as a bound, study header); measured gap 4.5e-9 of the 50 kN scale (tolerance 1e-6)
    o38 = next(s for s in d["stages"] if s["name"] == "orion38")
    assert [a["bound"] for a in o38["active_bounds"]] == ["thrust_lower"]
    assert o38["T_avg"] == pytest.approx(22727.0, rel=1e-6)
    assert "orion38 | T at its lower bound 22.727 kN" in (Path(res.summary["run_dir"]) / "report.md").read_text()


def test_taurus_designed_for_what_the_model_flies(tmp_path):
    """The reason test_taurus_coupled allows 3.5 %, tested: this model flies the real Taurus to
    more than the thesis's 787 kg (Sec 4.4.3; tests/integration/test_missions.py: 804.07 kg, +2.2 %), so a
    design for the thesis's payload is cheaper than the thesis's. Designed for the payload this
    model's Taurus itself carries (solved here first), the GLOM is within 2 % of Table 5.13's
    71,728 kg: measured 804.07 kg -> 70,611.0 kg (-1.56 %), against 69,616.8 kg (-2.94 %) for 787 kg.

    The split is not the thesis's (measured, Table 5.13: m_p -4.2 / +8.2 / +5.7 / -18.5 %): the
    constant-thrust 4th stage sits on its lower thrust bound (T_max,4 / TR_4 = 22.727 kN read as a
    bound, see the study header), 721.7 kg = 22.727 kN x 90 s / (288.99 s g0) against 885 kg; with
    a fixed 356.5 kg structure (Table 4.19; Table 5.14 implies 1238 - 885 = 353 kg) it goes to the upper bound instead
    (50 kN), so in this model the 4th stage is decided by its bounds either way."""
    mission = _run("taurus_sso", tmp_path / "mission")
    assert mission.status == "optimal"
    m_pl = mission.summary["payload_mass"]
    assert m_pl == pytest.approx(787.0 * 1.022, rel=0.005)  # +2.2 % (tests/integration/test_missions.py)
    res = _run("design_taurus_sso_coupled", tmp_path / "design", f"design.payload_mass={m_pl!r}",
               f"vehicle.payload_mass={m_pl!r}")
    assert res.status == "optimal"
    d = res.summary["design"]
    assert d["glom"] == pytest.approx(71728.0, rel=0.02)
    orion38 = next(s for s in d["stages"] if s["name"] == "orion38")
    assert orion38["T_avg"] == pytest.approx(50e3 / 2.2, rel=1e-4)  # on its lower bound (Eq 5.9 read as one)
    assert orion38["m_p"] == pytest.approx(22727.0 * 90.0 / (288.99 * G0), rel=1e-3)


def test_vega_decoupled(tmp_path):
    """Tables 5.3-5.4: GLOM 128,013 kg; the loop ends with max payload = 1488 kg (tolerance 1 kg)."""
    res = _run("design_vega_peo_decoupled", tmp_path)
    assert res.status == "optimal"
    d = res.summary["design"]
    assert d["glom"] == pytest.approx(128013.0, rel=0.02)
    assert abs(d["payload_max"] - 1488.0) <= 1.0
    assert all(e["status"] == "optimal" for e in d["loop"])
    # evaluations after the first start from the previous one's trajectory (measured 2026-12-18:
    # 51 / 42 / 31 / 31 IPOPT iterations, against 51 / 50 / 61 / 59 each from its own guess, the same
    # GLOM 127,891.7 kg to 0.1 kg)
    assert [e["started_from"] for e in d["loop"]] == ["guess"] + ["previous optimum"] * (len(d["loop"]) - 1)


def test_delta3_2slv_decoupled(tmp_path):
    """Table 5.2: 2SLV GLOM 209,328 kg + 4,164 kg payload, 9 boosters (all fuel burned), and the 2SLV
    flown. Measured: GLOM 213,634 kg (+0.07 %), 9 × 13,182 kg boosters of 58.28 s (the serial
    optimum's booster phases: 59.60 / 55.64 s), core 49,461 kg; the 2SLV's maximum payload 4142.17 kg,
    21.83 kg (0.52 %) under the desired 4164 kg that the serial optimum carries (4164.04 kg)."""
    from lvmdo.approaches.decoupled_design import fly_parallel
    from lvmdo.study import load_study
    from lvmdo.vehicle.design import resolve_design_study
    from lvmdo.vehicle.serial_equivalent import parallel_from_serial

    res = _run("design_delta3_2slv_decoupled", tmp_path)
    assert res.status == "optimal"
    d = res.summary["design"]
    assert d["glom"] == pytest.approx(209328.0 + 4164.0, rel=0.02)
    par = d["parallel"]
    # the parallel vehicle has the serial one's mass (conversion with fixed unit mass flows)
    assert par["glom"] == pytest.approx(d["glom"], rel=1e-9)
    booster = next(s for s in par["stages"] if s["name"] == "booster")
    assert booster["count"] == 9 and booster["t_b"] == pytest.approx(booster["m_p"] / booster["mass_flow"], rel=1e-14)
    # the 2SLV flown: identical boosters burn one t_B, which moves ~2.3 t of propellant from the 6-booster
    # phase into the 3-booster one and costs ideal dV (9.15 m/s). Independent estimate of the payload lost:
    # that dV times the loop's last secant d(payload)/d(dV) = 14.08 kg / 7.77 m/s, i.e. 16.6 kg; measured
    # 21.83 kg below 4164 kg (the distribution of the dV over the phases matters too). Bounds: below the
    # desired payload by 10 to 30 kg; and within 3 kg of 4142.17 kg (regression value; the loop's
    # payload tolerance is 2 kg).
    f = par["flight"]
    assert f["status"] == "optimal" and f["payload_desired"] == 4164.0
    # started from the serial optimum's trajectory (32 IPOPT iterations measured; 177 from the guess,
    # to the same 4142.1698 kg)
    assert f["started_from"] == "serial optimum"
    assert -30.0 < f["payload_max"] - 4164.0 < -10.0
    assert f["difference"] == pytest.approx(f["payload_max"] - 4164.0, abs=1e-9)
    assert f["payload_max"] == pytest.approx(4142.17, abs=3.0)
    assert par["serial_delta_v_ideal"] - par["delta_v_ideal"] == pytest.approx(9.15, abs=0.1)
    # the exact variant (one booster type per group) has the serial flight plan: flown, it carries the
    # loop's payload (measured 4164.0450 vs 4164.0446 kg; IPOPT tol 1e-6 on the PLSF is ~0.004 kg)
    study, eq = resolve_design_study(load_study(STUDIES / "design_delta3_2slv_decoupled.toml"))
    exact = parallel_from_serial(eq, [s["m_p"] for s in d["stages"]], [s["m_s"] for s in d["stages"]],
                                 variant="per_group", payload_mass=4164.0)
    fe = fly_parallel(study, eq, exact, tmp_path / "exact", name_suffix="_exact")
    assert fe["status"] == "optimal"
    assert fe["payload_max"] == pytest.approx(d["payload_max"], abs=0.05)


def test_coupled_vs_decoupled_sweep(tmp_path):
    """studies/doe_coupled_vs_decoupled.toml: at every desired payload the coupled design is lighter
    than the decoupled one (thesis Sec 5.1.4: the decoupled loop ignores how the losses split among
    the stages), by under 1 % (thesis at 1488 kg: 0.60 %), and at 1488 kg both GLOMs are within
    2 % of Tables 5.3 / 5.5."""
    import csv
    import json
    import subprocess
    import sys

    p = subprocess.run([sys.executable, "-m", "lvmdo", "doe", str(STUDIES / "doe_coupled_vs_decoupled.toml"),
                        "--quiet", "--json", "--out", str(tmp_path)], capture_output=True, text=True, timeout=3000)
    assert p.returncode == 0, p.stderr
    table = json.loads(p.stdout)["case_table"]
    with open(table, newline="") as f:
        rows = list(csv.DictReader(f))
    glom = {(r["design.approach"], round(float(r["design.payload_mass [kg]"]))): float(r["glom"]) for r in rows}
    for m in (1200, 1488, 1800):
        assert 0.0 < glom[("decoupled", m)] / glom[("coupled", m)] - 1.0 < 0.01
    assert glom[("coupled", 1488)] == pytest.approx(127245.0, rel=0.02)
    assert glom[("decoupled", 1488)] == pytest.approx(128013.0, rel=0.02)


def test_vega_designs_against_table_5_12(tmp_path):
    """``lvmdo compare`` of the four shipped Vega designs (study files, run by compare) against
    Table 5.12's columns, which the studies' [reference] tables carry: each GLOM within 2 % of its
    published column (measured -0.25 / -0.19 / -0.18 / +0.14 %, README validation table), the
    order of Sec 5.2.2.3 (decoupled > coupled constant > shaped constrained > shaped
    unconstrained; the variable-thrust vehicles lighter), and the constrained design's a_max and
    q_max on its limits (Table 5.12: 44.13 m/s^2, 55 kPa)."""
    import json
    import subprocess
    import sys

    names = ["design_vega_peo_decoupled", "design_vega_peo_coupled_const", "design_vega_peo_coupled_shaped",
             "design_vega_peo_coupled_shaped_unconstrained"]
    p = subprocess.run([sys.executable, "-m", "lvmdo", "compare", *(str(STUDIES / f"{n}.toml") for n in names),
                        "--json", "--out", str(tmp_path)], capture_output=True, text=True, timeout=3000)
    assert p.returncode == 0, p.stderr[-3000:]
    data = json.loads(p.stdout)
    assert data["labels"] == names
    rows = {n: v for n, _, v in data["table"]}
    cols = {c["runs"][0]: dict(zip(rows, c["values"])) for c in data["reference_columns"]}
    assert sorted(cols) == sorted(names)
    glom = dict(zip(names, rows["GLOM"]))
    for n in names:
        assert glom[n] == pytest.approx(cols[n]["GLOM"], rel=0.02)
    assert glom[names[0]] > glom[names[1]] > glom[names[2]] > glom[names[3]]
    shaped = names.index("design_vega_peo_coupled_shaped")
    assert rows["a_max"][shaped] <= cols[names[shaped]]["a_max"] * 1.001
    assert rows["q_max"][shaped] <= cols[names[shaped]]["q_max"] * 1.001


# ------------------------------------------------------------------ the split (issue 18)
#: the thesis's bookkeeping (Table 5.12: the 540 kg fairing inside stage 2's structural ratio,
#: ε2 = (2486 + 540) / 26300) on a mesh twice the studies': the split moves with the mesh while the
#: GLOM does not (Table 5.6 with the three --set lines of the study header, measured 2026-12-18:
#: m_p2 -4.28 % at 15/6/6/8 segments, -2.73 % at 30/12/12/16 and at 45/18/18/24; GLOM 126,578 /
#: 126,573 / 126,572 kg)
THESIS_BOOKKEEPING = ('design.fairing="in_stage"',)
FINE = {"const": (16, 12, 12, 16), "shaped": (30, 12, 12, 16)}
#: Tables 5.5-5.7: per stage (m_p kg, T or T_avg kN, t_b s)
SPLIT = {
    "design_vega_peo_coupled_const": ((90409, 2758, 90), (16974, 531.7, 90), (5375.7, 173.3, 90)),
    "design_vega_peo_coupled_shaped": ((82428, 2337, 96.85), (22759, 953.7, 67.28), (6488, 156.9, 120)),
    "design_vega_peo_coupled_shaped_unconstrained": ((79705, 2925, 74.83), (20275, 952.7, 60), (5928, 143.3, 120)),
}
_SPLIT_RUNS = {}


def _split_run(name, tmp_path, *extra):
    """The study with the thesis's bookkeeping on the fine mesh (+ ``extra`` overrides); the runs
    without extras are shared by the tests of this module."""
    if not extra and name in _SPLIT_RUNS:
        return _SPLIT_RUNS[name]
    mesh = FINE["const" if name.endswith("const") else "shaped"]
    res = _run(name, tmp_path, *THESIS_BOOKKEEPING, *(f"phases.{k}.segments={n}" for k, n in enumerate(mesh)), *extra)
    if not extra:
        _SPLIT_RUNS[name] = res
    return res


def _deviation(res, name):
    """Per stage (m_p, T_avg, t_b) relative deviations from the thesis table."""
    return np.array([(s["m_p"] / m_p - 1.0, s["T_avg"] / (t * 1e3) - 1.0, s["t_b"] / t_b - 1.0)
                     for s, (m_p, t, t_b) in zip(res.summary["design"]["stages"], SPLIT[name])])


@pytest.mark.parametrize("name, allowed", [
    # measured (2026-12-18): m_p -0.63 / -2.26 / -1.98 %, T -0.61 / -2.26 / -1.97 % (t_b fixed at 90 s)
    ("design_vega_peo_coupled_const", np.full((3, 3), 0.03)),
    # measured: m_p +1.21 / -2.73 / -1.39 %, T_avg -2.04 / -1.94 / -1.40 %, t_b +3.32 / -0.80 / 0 %:
    # t_b,1 held to 4 % (test_split_flatness: the thesis's 96.85 s costs 0.16 % GLOM in this model)
    ("design_vega_peo_coupled_shaped", np.array([[0.03, 0.03, 0.04], [0.03] * 3, [0.03] * 3])),
    # measured: m_p +1.47 / -3.77 / -0.13 %, T_avg +1.12 / -3.77 / -0.10 %, t_b +0.33 / 0 / 0 % (Z23
    # on its 60 s bound): stage 2 held to 4.5 % (its thesis value costs 0.03 % GLOM, test_split_flatness)
    ("design_vega_peo_coupled_shaped_unconstrained", np.array([[0.03] * 3, [0.045, 0.045, 0.03], [0.03] * 3])),
])
def test_split_against_the_thesis(name, allowed, tmp_path):
    """Tables 5.5-5.7 stage by stage, not only the GLOM (flat near the optimum: issue 18): each
    designed stage's propellant, (average) thrust and burn time within 3 % of the thesis's, with the
    thesis's bookkeeping on a mesh where the split has converged; the two exceptions are named."""
    res = _split_run(name, tmp_path)
    assert res.status == "optimal"
    dev = _deviation(res, name)
    assert np.all(np.abs(dev) <= allowed), np.round(100 * dev, 2).tolist()


@pytest.mark.parametrize("name, force, forced, limit", [
    # Table 5.6's t_b,1 = 96.85 s: measured 126,572.8 -> 126,775.9 kg (+203 kg, +0.16 %), and with it
    # every other stage value within 3 % of the table (m_p -0.45 / +2.94 / +1.87 %)
    ("design_vega_peo_coupled_shaped", 'design.stages.0.burn_time_bounds=[[96.85, 96.851], "s"]', (0, "t_b", 96.85),
     0.003),
    # Table 5.7's m_p,2 = 20,275 kg: measured 120,264.2 -> 120,296.1 kg (+32 kg, +0.03 %)
    ("design_vega_peo_coupled_shaped_unconstrained", 'design.stages.1.propellant_mass_bounds=[[20275, 20275], "kg"]',
     (1, "m_p", 20275.0), 0.001),
])
def test_split_flatness(name, force, forced, limit, tmp_path):
    """Where the split misses 3 %, the thesis's value is nearly optimal in this model: the design
    forced to it (everything else free) is heavier than the free optimum by less than ``limit``,
    and not lighter by more than the 2e-4 by which the optimum moves with IPOPT's starting point
    (the const design from two reference vehicles: 126,093.9 / 126,117.4 kg)."""
    free = _split_run(name, tmp_path / "free")
    res = _split_run(name, tmp_path / "forced", force)
    assert free.status == "optimal" and res.status == "optimal"
    k, key, value = forced
    assert res.summary["design"]["stages"][k][key] == pytest.approx(value, rel=2e-5)
    ratio = res.summary["design"]["glom"] / free.summary["design"]["glom"] - 1.0
    assert -2e-4 < ratio < limit, ratio
