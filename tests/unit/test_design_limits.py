"""Limits of the designed stages, their sources and the active ones (thesis Sec 5.2.1, Eqs 5.3-5.10;
lvmdo.vehicle.limits). The limits are read from the shipped design studies (no solve) and checked
against the rules by hand; the active-bound detection runs on hand-made optimal designs whose
active set is known by construction."""
from __future__ import annotations

import copy
from dataclasses import replace
from pathlib import Path

import pytest

from lvmdo.catalog import read_study_dict
from lvmdo.study.loader import validate_study
from lvmdo.vehicle.design import designed_stages, resolve_design_study
from lvmdo.vehicle.limits import RELATIVE_TOL, active_bounds, default_thrust_bounds, describe_active, stage_limits

STUDIES = Path(__file__).resolve().parents[2] / "studies"


def _stages(name, edit=None):
    data = read_study_dict(STUDIES / f"{name}.toml")
    if edit is not None:
        edit(data)
    study, _ = resolve_design_study(validate_study(copy.deepcopy(data)))
    specs = {s.name: s for s in study.design.stages}
    return study, [(specs[d.name], d) for d in designed_stages(study)]


def test_default_knot_bounds_and_sources_taurus():
    """Taurus (Eqs 5.8-5.9): shaped stages without thrust_bounds get [T_max/(2 TR), T_max]:
    2000/3, 500/2.6, 150/2.6 kN; the constant 4th stage its given [22.727, 50] kN, fixed 90 s."""
    _, st = _stages("design_taurus_sso_coupled")
    lims = {d.name: stage_limits(spec, d) for spec, d in st}
    for name, t_max, tr in (("castor120", 2000e3, 1.5), ("orion50sg", 500e3, 1.3), ("orion50", 150e3, 1.3)):
        th = lims[name]["thrust"]
        assert (th["lower"], th["upper"]) == pytest.approx((t_max / (2 * tr), t_max), rel=1e-15)
        assert th["source"] == f"default [T_max/(2 TR), T_max], TR = {tr:g} (thrust_ratio_max)"
        assert lims[name]["thrust_ratio"] == {"value": tr, "source": "given"}
        # Eq 5.10: -2 %/s ... +0.5 %/s of the given T_max (default slope_bounds)
        assert (lims[name]["slopes"]["lower"], lims[name]["slopes"]["upper"]) == pytest.approx((-0.02 * t_max,
                                                                                               0.005 * t_max))
        assert lims[name]["slopes"]["source"].startswith("default slope_bounds")
        assert lims[name]["burn_time"] == {"lower": 60.0, "upper": 120.0, "unit": "s",
                                           "source": "burn_time_bounds (given)"}
    o38 = lims["orion38"]
    assert o38["thrust"] == {"lower": pytest.approx(22727.0), "upper": pytest.approx(50e3), "unit": "N",
                             "source": "thrust_bounds (given)"}
    assert "slopes" not in o38 and "thrust_ratio" not in o38
    assert o38["burn_time"] == {"value": 90.0, "unit": "s", "source": "burn_time (given), fixed"}


def test_default_tr_2_and_given_slopes():
    """A shaped stage without thrust_ratio_max: floor T_max/4 (TR = 2), no TR constraint; given
    slope_bounds are scaled by T_max (Eq 5.7 read with the given T_max)."""
    def edit(d):
        s = d["design"]["stages"][1]  # Z23, T_max 1200 kN
        del s["thrust_ratio_max"]
        s["slope_bounds"] = [-0.01, 0.002]

    _, st = _stages("design_vega_peo_coupled_shaped", edit)
    spec, z23 = st[1]
    lim = stage_limits(spec, z23)
    assert (lim["thrust"]["lower"], lim["thrust"]["upper"]) == pytest.approx((300e3, 1200e3), rel=1e-15)
    assert lim["thrust"]["source"] == "default [T_max/(2 TR), T_max], TR = 2 (thrust_ratio_max not given)"
    assert lim["thrust_ratio"]["value"] is None
    assert (lim["slopes"]["lower"], lim["slopes"]["upper"]) == pytest.approx((-12e3, 2.4e3), rel=1e-15)
    assert lim["slopes"]["source"].startswith("slope_bounds (given)")


def test_constant_first_step_uses_the_same_floor():
    """constant_first's step 1 flies every shaped stage at a constant thrust within the default
    knot bounds of the full problem: P80 [3500/3, 3500] kN (TR 1.5), Z23 / Z9 T_max/4.4 (TR 2.2)."""
    from lvmdo.approaches.design_study import constant_step_study

    study, _ = _stages("design_vega_peo_coupled_shaped")
    s1 = designed_stages(constant_step_study(study))
    got = {d.name: d.thrust_bounds for d in s1}
    assert got["P80"] == pytest.approx((3500e3 / 3, 3500e3), rel=1e-15)
    assert got["Z23"] == pytest.approx((1200e3 / 4.4, 1200e3), rel=1e-15)
    assert got["Z9"] == pytest.approx((250e3 / 4.4, 250e3), rel=1e-15)
    assert all(d.segments == 0 and d.t_b == 90.0 for d in s1)
    assert default_thrust_bounds(1.0, None) == (0.25, 1.0)


def test_decoupled_limits():
    """Decoupled Vega (Sec 5.1.3): no thrust bounds (the staging sizes the stage; a decoupled study
    that gives thrust_bounds is rejected, tests/unit/test_study_usage.py), fixed 90 s burns (given);
    Delta III's serial equivalent (Sec 5.1.1): thrust fixed at the stage's own, t_b follows."""
    _, st = _stages("design_vega_peo_decoupled")
    for spec, d in st:
        lim = stage_limits(spec, d, "decoupled")
        assert lim["thrust"]["lower"] is None and lim["thrust"]["source"].startswith("none (the staging sizes")
        assert "given" not in lim["thrust"] and spec.thrust_bounds is None
        assert lim["burn_time"] == {"value": 90.0, "unit": "s", "source": "burn_time (given), fixed"}
        assert active_bounds(d, lim, [d.thrust_bounds[1]] * 2, 90.0) == []  # no bound to sit on
        # neither burn_time nor burn_time_bounds: the default 90 s, fixed
        assert stage_limits(spec.model_copy(update={"burn_time": None}), d, "decoupled")["burn_time"] == \
            {"value": 90.0, "unit": "s", "source": "default, fixed (Sec 5.1.3 item 9)"}
    _, st = _stages("design_delta3_2slv_decoupled")
    for spec, d in st:
        lim = stage_limits(spec, d, "decoupled")
        assert lim["thrust"]["value"] == d.fixed_thrust and "own thrust" in lim["thrust"]["source"]
        assert "t_b = Isp g0 m_p / T" in lim["burn_time"]["source"]


@pytest.fixture
def shaped():
    """A 3-segment stage: T_max 1000 kN, TR 1.5 (floor 1000/3 kN), slopes -20 ... +5 kN/s
    (Eq 5.7), t_b within [60, 120] s; limits as stage_limits gives them."""
    _, st = _stages("design_vega_peo_coupled_shaped")
    spec, d = st[1]
    d = replace(d, name="S", segments=3, thrust_bounds=(1000e3 / 3, 1000e3), thrust_max=1000e3, thrust_ratio_max=1.5)
    spec = spec.model_copy(update={"thrust_max": 1000e3, "thrust_ratio_max": 1.5, "segments": 3})
    return d, stage_limits(spec, d)


def test_active_knots_tr_and_burn_time(shaped):
    """Knots [1000, 1000, 800, 666.67] kN over t_b = 60 s (h = 20 s): knots 0, 1 on T_max;
    1000/666.67 = TR 1.5, rows (0, 3) and (1, 3); slopes 0, -10, -6.67 kN/s inside [-20, 5];
    t_b on its lower bound."""
    d, lim = shaped
    act = active_bounds(d, lim, [1000e3, 1000e3, 800e3, 1000e3 / 1.5], 60.0)
    assert [a["bound"] for a in act] == ["knot_upper", "thrust_ratio", "burn_time_lower"]
    assert act[0]["knots"] == [0, 1] and act[0]["value"] == 1000e3
    assert act[1]["pairs"] == [[0, 3], [1, 3]] and act[1]["ratio"] == pytest.approx(1.5, rel=1e-15)
    assert describe_active(act[0]) == "knots 0, 1 at the upper bound 1000 kN"
    assert describe_active(act[1]) == "T_max/T_min = TR 1.5 (max at knots 0, 1, min at 3)"
    assert describe_active(act[2]) == "t_b at its lower bound 60 s"


def test_active_slopes_floor_and_tolerance(shaped):
    """Without TR (floor T_max/4 = 250 kN): knots [650, 250, 350, 450] kN over t_b = 60 s
    (h = 20 s): slope -20 kN/s (= -2 %/s of T_max) on segment 0, +5 kN/s (+0.5 %/s) on 1 and 2,
    knot 1 on the floor, t_b on its lower bound. With TR 1.5: a knot 2e-6 x T_max below T_max is
    not active, 0.5e-6 below is (RELATIVE_TOL = 1e-6 of the bound's scale)."""
    d, lim = shaped
    spec = next(sp for sp, x in _stages("design_vega_peo_coupled_shaped")[1] if x.name == "Z23")
    d0 = replace(d, thrust_ratio_max=None, thrust_bounds=(250e3, 1000e3))
    lim0 = stage_limits(spec.model_copy(update={"thrust_max": 1000e3, "thrust_ratio_max": None}), d0)
    act = {a["bound"]: a for a in active_bounds(d0, lim0, [650e3, 250e3, 350e3, 450e3], 60.0)}
    assert set(act) == {"knot_lower", "slope_lower", "slope_upper", "burn_time_lower"}
    assert act["knot_lower"]["knots"] == [1]
    assert act["slope_lower"]["segments"] == [0] and act["slope_upper"]["segments"] == [1, 2]
    assert describe_active(act["slope_upper"]) == "slopes of segments 1, 2 at the upper limit 5 kN/s"
    assert describe_active(act["knot_lower"]) == "knot 1 at the floor 250 kN"
    assert RELATIVE_TOL == 1e-6
    near = [1000e3 * (1 - 0.5e-6), 900e3, 900e3, 900e3]
    far = [1000e3 * (1 - 2e-6), 900e3, 900e3, 900e3]
    assert [a["bound"] for a in active_bounds(d, lim, near, 90.0)] == ["knot_upper"]
    assert active_bounds(d, lim, far, 90.0) == []


def test_active_constant_and_equal_group():
    """Taurus's constant 4th stage at 22.727 kN is on its lower bound; a stage of an equal-burn-time
    group (Sec 5.2.3 item 5) lists the group."""
    _, st = _stages("design_taurus_sso_coupled")
    (spec4, d4), (spec2, d2) = st[3], st[1]
    act = active_bounds(d4, stage_limits(spec4, d4), [22727.0, 22727.0], 90.0)
    assert act == [{"bound": "thrust_lower", "value": pytest.approx(22727.0), "unit": "N", "gap": 0.0}]
    assert describe_active(act[0]) == "T at its lower bound 22.727 kN"
    act = active_bounds(d2, stage_limits(spec2, d2), [450e3] * 6, 75.0, [["orion50sg", "orion50"]])
    assert act == [{"bound": "equal_burn_times", "stages": ["orion50sg", "orion50"], "value": 75.0, "unit": "s"}]


def test_report_sections_of_old_and_new_summaries():
    """The split and limits sections read summary.json only: a summary from before these keys gets
    neither; design.fairing (the fairing bookkeeping) is printed beside the split; deviation =
    (lvmdo - published)/published: (91000 - 90409)/90409 = +0.65 %."""
    from lvmdo.reports.design_sections import limits_section, split_section

    stage = {"name": "P80", "m_p": 91000.0, "T_avg": 2.7e6, "t_b": 90.0}
    old = {"design": {"glom": 1.3e5, "stages": [stage]}}
    assert limits_section(old) == [] and split_section(old) == []
    new = {"design": {"glom": 1.3e5, "stages": [stage], "fairing": "in_stage"},
           "reference": {"design.stages.0.m_p": {"value": 90409.0, "source": "thesis Table 5.5", "unit": "kg"}}}
    text = "\n".join(split_section(new))
    assert "| P80 | 91000.0 | 90409.0 | +0.65 | 2700.00 | – | – | 90.00 | – | – |" in text
    assert "Fairing bookkeeping (`design.fairing`): in_stage." in text and "thesis Table 5.5" in text
