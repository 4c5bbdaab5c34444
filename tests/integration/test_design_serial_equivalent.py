"""Delta III serial equivalent (4SLV, Table 5.1) and the 2SLV conversion back (Table 5.2)."""
from pathlib import Path

import numpy as np
import pytest

from lvmdo.catalog import read_study_dict
from lvmdo.constants import G0
from lvmdo.staging import evaluate_serial, optimal_staging
from lvmdo.staging.parallel import average_isp
from lvmdo.study import load_study
from lvmdo.study.loader import validate_study
from lvmdo.vehicle.sequence import flight_plan
from lvmdo.vehicle.serial_equivalent import parallel_from_serial, serial_equivalent, serial_study_tables

ROOT = Path(__file__).resolve().parents[2]
PAYLOAD = 4164.0
# Table 5.2, first block: "4SLV in serial - optimized"
T52_MS = np.array([10832.0, 5059.0, 1586.0, 3069.0])
T52_MP = np.array([102592.0, 58094.0, 7276.0, 20811.0])
T52_TB = np.array([59.5, 55.6, 20.0, 866.0])


@pytest.fixture(scope="module")
def eq():
    s = load_study(ROOT / "studies" / "delta3_gto.toml")
    return serial_equivalent(s.vehicle, s.phases)



def _assert_same_flight_plan(study, ref_study):
    """The two studies' flight plans agree phase by phase (thrust, mass flow, durations, drops) and in
    lift-off and final dry mass, to round-off."""
    got, ref = flight_plan(study.vehicle, study.phases), flight_plan(ref_study.vehicle, ref_study.phases)
    assert got.lift_off_mass == pytest.approx(ref.lift_off_mass, rel=1e-14)
    assert got.final_dry_mass == pytest.approx(ref.final_dry_mass, rel=1e-14)
    for a, b in zip(got.phases, ref.phases):
        assert (a.thrust_vac, a.mdot, a.max_duration, a.drop_mass) == pytest.approx(
            (b.thrust_vac, b.mdot, b.max_duration, b.drop_mass), rel=1e-13)

def test_table_5_1(eq):
    """Isp to the printed 0.1 s, t_b exactly; ε to the printed 0.001 except stage 1: 13680/143270 =
    0.0955 printed as 0.096 (the thesis's own optimum uses 0.0955: 10832/(10832+102592) = 0.09550)."""
    np.testing.assert_allclose(eq.isp, [287.2, 289.8, 301.7, 467.2], atol=0.05)
    np.testing.assert_allclose(eq.structural_ratio, [0.096, 0.080, 0.179, 0.129], atol=0.0006)
    np.testing.assert_allclose(eq.burn_time, [75.2, 75.2, 110.6, 700.0], rtol=1e-15)
    assert eq.structural_ratio[0] == pytest.approx(T52_MS[0] / (T52_MS[0] + T52_MP[0]), abs=3e-5)
    # Eq 3.20: phase 1 = 6 boosters (75.2 s of 75.2 s) + the core's 75.2 of 261 s
    b, c = eq.units["booster"], eq.units["stage1"]
    assert eq.isp[0] == pytest.approx(average_isp(b["isp"], 6 * 17010.0, c["isp"], 95550.0 * 75.2 / 261.0), rel=1e-13)
    # the serial stack is the same vehicle: 301454 kg at lift-off (Table 4.2 incl. payload)
    assert eq.vehicle_mass + PAYLOAD == pytest.approx(301454.0, rel=1e-14)


def test_same_delta_v_as_the_parallel_vehicle(eq):
    """Rocket equation phase by phase on the original Delta III (Fig 5.2/5.3: identical trajectories),
    computed by hand with the phase's T/ṁ as exhaust velocity."""
    m = 301454.0
    dv = 0.0
    for mdot_t, thrust, t, drop in [(1723.2728050868182, 4854100.0, 75.2, 13680.0),
                                    (1044.6823795549035, 2968600.0, 75.2, 6840.0),
                                    (366.0919540229885, 1083100.0, 110.6, 8830.0),
                                    (16820.0 / 700.0, 110094.0, 700.0, 0.0)]:
        dv += thrust / mdot_t * np.log(m / (m - mdot_t * t))
        m -= mdot_t * t + drop
    ev = evaluate_serial(eq.isp, eq.structural_mass, eq.propellant_mass, PAYLOAD)
    assert ev.delta_v == pytest.approx(dv, rel=1e-12)


def test_table_5_2_serial_block_is_a_lagrange_optimum(eq):
    """The thesis's optimised 4SLV is the minimum-GLOM staging (Eq 3.39) of Table 5.1's stages at its
    own ΔV (11172.7 m/s): masses within 0.15 % (stage 3: 7267 vs 7276 kg, the printed ε's rounding),
    GLOM 209287 vs 209328 kg (0.02 %); burn times t = m_p/ṁ (Eq 5.1, ṁ fixed) to the printed digit."""
    dv = evaluate_serial(eq.isp, T52_MS, T52_MP, PAYLOAD).delta_v
    r = optimal_staging(eq.isp, eq.structural_ratio, PAYLOAD, dv)
    np.testing.assert_allclose(r.propellant_mass, T52_MP, rtol=1.5e-3)
    np.testing.assert_allclose(r.structural_mass, T52_MS, rtol=1.5e-3)
    assert r.glom - PAYLOAD == pytest.approx(209328.0, rel=3e-4)
    t = T52_MP / eq.mass_flow
    assert np.all(np.abs(t - T52_TB) <= [0.05, 0.05, 0.5, 0.5])


def test_table_5_2_2slv(eq):
    """Conversion of Table 5.2's serial block back to 9 identical boosters + core + 2nd stage (the 2SLV).

    Every unit is consistent (Eqs 5.1–5.2 with the fixed unit ṁ of Sec 5.1.1): t_b = m_p/ṁ and
    T = Isp g0 ṁ to rounding (1e-15 measured), so the thrusts are Table 4.2's. Identical boosters burn
    one t_B, so both booster phases last t_B = (6 t1 + 3 t2)/9 (each type's propellant conserved),
    the core the rest t_C − 2 t_B, the upper stage t4 (computed by hand below from t_k = m_p,k/ṁ_k).
    Against the thesis's rounded rows: boosters 13170.4 vs 13200 kg (0.22 %), core 49428.7 vs 49150 kg
    (0.57 %; the thesis gives the core the rest, 49150 ≈ 167962 − 118800 − 12 kg), booster structure
    1765.7 vs 1766 kg (0.02 %); deterministic arithmetic, so the bounds (0.3 / 0.6 / 0.1 %) only
    cover the thesis's rounding. Its "616345 N, 59.5 s" are Isp g0 13200/59.5 (ṁ 221.8 kg/s, not the
    fixed 226.2 kg/s): our booster burns 58.23 s at 628.5 kN. The vehicle mass is the serial total
    exactly, 209319 vs the printed 209328 (whose rows sum to 209310)."""
    p = parallel_from_serial(eq, T52_MP, T52_MS)
    assert p.variant == "identical_units"
    bo, core, up = p.stage("booster"), p.stage("stage1"), p.stage("stage2")
    for st in p.stages:  # every unit: t_b = m_p / ṁ (Eq 5.1), T = Isp g0 ṁ (Eq 5.2), ṁ the unit's own
        assert st.mass_flow == eq.units[st.name]["mass_flow"]
        assert st.burn_time == pytest.approx(st.propellant_mass / st.mass_flow, rel=1e-15)
        assert st.thrust == pytest.approx(st.isp * G0 * st.mass_flow, rel=1e-15)
    assert (bo.thrust, core.thrust, up.thrust) == pytest.approx((628500.0, 1083100.0, 110094.0), rel=1e-14)
    assert bo.count == 9
    assert bo.propellant_mass == pytest.approx(13200.0, rel=3e-3)
    assert bo.structural_mass == pytest.approx(1766.0, rel=1e-3)
    assert core.propellant_mass == pytest.approx(49150.0, rel=6e-3)
    assert core.structural_mass == pytest.approx(1586.0, abs=1e-9)
    assert up.propellant_mass == pytest.approx(20811.0, rel=1e-15)
    assert up.structural_mass == pytest.approx(3069.0, abs=1e-9)
    assert p.vehicle_mass == pytest.approx(T52_MS.sum() + T52_MP.sum(), rel=1e-14)  # mass conserved
    assert p.vehicle_mass == pytest.approx(209328.0, rel=1e-4)
    # phase durations by hand: t_k = m_p,k / ṁ_k, ṁ_k = Σ n ṁ_u (Table 4.2's unit flows)
    mb, mc, mu = 17010.0 / 75.2, 95550.0 / 261.0, 16820.0 / 700.0
    t = T52_MP / np.array([6 * mb + mc, 3 * mb + mc, mc, mu])
    t_b = (6 * t[0] + 3 * t[1]) / 9.0
    np.testing.assert_allclose(p.phase_duration, [t_b, t_b, t[0] + t[1] + t[2] - 2 * t_b, t[3]], rtol=1e-13)
    assert bo.burn_time == pytest.approx(t_b, rel=1e-13) and t_b == pytest.approx(58.225, abs=1e-3)
    assert core.burn_time == pytest.approx(t[:3].sum(), rel=1e-13) and up.burn_time == pytest.approx(t[3], rel=1e-13)
    # what identical units move between phases: ṁ_k (t'_k − t_k), summing to 0 (all fuel burned)
    dmp = np.array([6 * mb + mc, 3 * mb + mc, mc, mu]) * (p.phase_duration - t)
    np.testing.assert_allclose(p.delta_propellant, dmp, rtol=1e-9, atol=1e-9)
    assert p.delta_propellant == pytest.approx([-2254.0, 2732.9, -478.8, 0.0], abs=0.1)
    assert p.delta_propellant.sum() == pytest.approx(0.0, abs=1e-8)
    # structure: 6 and 3 boosters of 1765.67 kg drop instead of 10832 / 5059 kg
    assert p.delta_drop == pytest.approx([6 * bo.structural_mass - 10832.0, 3 * bo.structural_mass - 5059.0, 0, 0],
                                         abs=1e-9)
    assert p.delta_drop.sum() == pytest.approx(0.0, abs=1e-9)
    # ideal ΔV (rocket equation per phase): 11163.7 against the serial optimum's 11172.7 m/s
    assert p.serial_delta_v_ideal == pytest.approx(evaluate_serial(eq.isp, T52_MS, T52_MP, PAYLOAD).delta_v, rel=1e-14)
    assert p.serial_delta_v_ideal - p.delta_v_ideal == pytest.approx(9.06, abs=0.01)


def test_table_5_2_per_group_is_the_serial_flight_plan(eq):
    """The exact variant (one booster type per group): 6 × 13466.2 kg burning t1 = 59.53 s and 3 ×
    12578.6 kg burning t2 = 55.61 s; its trajectory study has the serial optimum's flight plan phase
    by phase (thrust, ṁ, durations, drops, lift-off mass), so it flies the 4SLV's trajectory (Figs
    5.2–5.3). The 2SLV's tables validate too, and burn all their propellant (check_trajectory)."""
    from lvmdo.study.trajectory_checks import check_trajectory
    from lvmdo.vehicle.serial_equivalent import parallel_study_tables

    p = parallel_from_serial(eq, T52_MP, T52_MS, variant="per_group")
    g, a = p.stage("booster_boost6"), p.stage("booster_boost3")
    mb = 17010.0 / 75.2
    t = T52_MP / eq.mass_flow
    assert (g.count, a.count) == (6, 3)
    assert (g.propellant_mass, a.propellant_mass) == pytest.approx((mb * t[0], mb * t[1]), rel=1e-14)
    assert (g.burn_time, a.burn_time) == pytest.approx((t[0], t[1]), rel=1e-14)
    assert (g.structural_mass, a.structural_mass) == pytest.approx((10832.0 / 6, 5059.0 / 3), rel=1e-14)
    assert p.stage("stage1").propellant_mass == pytest.approx(parallel_from_serial(eq, T52_MP, T52_MS)
                                                              .stage("stage1").propellant_mass, rel=1e-15)
    assert p.vehicle_mass == pytest.approx(T52_MS.sum() + T52_MP.sum(), rel=1e-14)
    np.testing.assert_allclose(p.delta_propellant, 0.0, atol=1e-9)
    base = read_study_dict(ROOT / "studies" / "delta3_gto.toml")
    serial = validate_study(base | serial_study_tables(eq, T52_MP, T52_MS))
    exact = validate_study(base | parallel_study_tables(eq, p))
    _assert_same_flight_plan(exact, serial)
    for q in (exact, validate_study(base | parallel_study_tables(eq, parallel_from_serial(eq, T52_MP, T52_MS)))):
        check_trajectory(q)  # no stage burns more than it carries
        plan = flight_plan(q.vehicle, q.phases)
        burnt = sum(ph.mdot * ph.max_duration for ph in plan.phases)
        assert burnt == pytest.approx(T52_MP.sum(), rel=1e-13)  # all fuel burned, nothing left


def test_identical_units_that_cannot_fly_the_sequence(eq):
    """t3' = t3 − (t1 − t2)/3 (from t_B = (6 t1 + 3 t2)/9): a serial vehicle with t1 = 80 s, t2 = 40 s,
    t3 = 5 s would need the core to burn out before the air-lit boosters: refused, not flown."""
    mp = eq.mass_flow * np.array([80.0, 40.0, 5.0, 700.0])
    with pytest.raises(ValueError, match="cannot fly the sequence"):
        parallel_from_serial(eq, mp)
    assert parallel_from_serial(eq, mp, variant="per_group").phase_duration == pytest.approx([80, 40, 5, 700])
    with pytest.raises(ValueError, match="allowed: identical_units, per_group"):
        parallel_from_serial(eq, mp, variant="two")


def test_parallel_trajectory_study(eq):
    """The 2SLV's maximum-payload study from the design study on the 4SLV: the original stages with the
    converted unit masses / thrust / burn time, the phases' own settings (mesh) kept, payload = the
    desired one, objective max_payload (Eq 4.89)."""
    from lvmdo.study.loader import apply_overrides
    from lvmdo.vehicle.design import resolve_design_study
    from lvmdo.vehicle.serial_equivalent import parallel_trajectory_study

    data = read_study_dict(ROOT / "studies" / "design_delta3_2slv_decoupled.toml")
    study, equivalent = resolve_design_study(validate_study(apply_overrides(data, ["phases.1.segments=7"])))
    p = parallel_from_serial(equivalent, T52_MP, T52_MS, payload_mass=study.design.payload_mass)
    t = parallel_trajectory_study(study, equivalent, p)
    assert t.study.kind == "trajectory" and t.objective.kind == "max_payload"
    assert t.vehicle.payload_mass == pytest.approx(PAYLOAD)
    assert [s.name for s in t.vehicle.stages] == ["booster", "stage1", "stage2"]
    assert t.phases[1].segments == 7 and t.phases[1].burn == {"booster": 3, "stage1": 1}
    assert t.phases[3].duration is None and t.phases[3].duration_bounds[1] == pytest.approx(p.phase_duration[3])
    plan = flight_plan(t.vehicle, t.phases)
    assert plan.lift_off_mass == pytest.approx(p.glom, rel=1e-14)
    assert plan.phases[0].thrust_vac == pytest.approx(6 * 628500.0 + 1083100.0, rel=1e-14)
    assert [ph.max_duration for ph in plan.phases] == pytest.approx(list(p.phase_duration), rel=1e-14)


def test_identity_on_the_original_vehicle(eq):
    """Converting the serial equivalent of Delta III itself gives Delta III back (Table 4.2, Table 4.3's
    durations 75.2 / 75.2 / 110.6 / 700 s); the per-group variant gives two groups of the same booster."""
    p = parallel_from_serial(eq, eq.propellant_mass, eq.structural_mass)
    for name, mp, ms, thrust, tb in [("booster", 17010.0, 2280.0, 628500.0, 75.2),
                                     ("stage1", 95550.0, 8830.0, 1083100.0, 261.0),
                                     ("stage2", 16820.0, 2480.0, 110094.0, 700.0)]:
        st = p.stage(name)
        assert st.propellant_mass == pytest.approx(mp, rel=1e-12)
        assert st.structural_mass == pytest.approx(ms, rel=1e-12)
        assert st.thrust == pytest.approx(thrust, rel=1e-12)
        assert st.burn_time == pytest.approx(tb, rel=1e-12)
    assert p.phase_duration == pytest.approx([75.2, 75.2, 110.6, 700.0], rel=1e-12)
    g = parallel_from_serial(eq, eq.propellant_mass, eq.structural_mass, variant="per_group")
    assert [(s.name, s.count) for s in g.stages] == [("booster_boost6", 6), ("booster_boost3", 3), ("stage1", 1),
                                                     ("stage2", 1)]
    assert g.stage("booster_boost3").propellant_mass == pytest.approx(17010.0, rel=1e-12)


def test_rejects_fairing_and_thrust_tables():
    s = load_study(ROOT / "studies" / "taurus_sso.toml")
    with pytest.raises(ValueError, match="fairing"):
        serial_equivalent(s.vehicle, s.phases)
    vehicle = s.vehicle.model_copy(update={"fairing_mass": 0.0})
    with pytest.raises(ValueError, match="constant-thrust burns only"):
        serial_equivalent(vehicle, s.phases)


def test_serial_study_flies_the_same_plan(eq):
    """The 4SLV written as study tables validates and has Delta III's flight plan phase by phase
    (thrust, mass flow, durations, drops, lift-off mass): the basis of Figs 5.2-5.3. With Table 5.2's
    masses the burn times are 59.5 / 55.6 / 20 / 866 s (fixed mass flows, Eq 5.1)."""
    base = read_study_dict(ROOT / "studies" / "delta3_gto.toml")
    study = validate_study(base | serial_study_tables(eq))
    original = load_study(ROOT / "studies" / "delta3_gto.toml")
    _assert_same_flight_plan(study, original)
    opt = serial_study_tables(eq, T52_MP, T52_MS)
    tb = [s["burn_time"] for s in opt["vehicle"]["stages"]]
    assert np.all(np.abs(np.array(tb) - T52_TB) <= [0.05, 0.05, 0.5, 0.5])
    assert validate_study(base | opt).vehicle.stages[3].propellant_mass == pytest.approx(20811.0)


@pytest.mark.validation
def test_4slv_flies_delta3_trajectory(eq, tmp_path):
    """Figs 5.2-5.3: the 4SLV's optimal trajectory is Delta III's. Measured: final mass 7529.703 kg
    (SOCS 7529.712 kg; lvmdo's Delta III 7529.70 kg), t_f 924.14 s (PSOPT 924.1413 s), and the
    885.7 kg left in the second stage are Table 5.2's "886 kg excess fuel". ~36 s on 2 loaded cores."""
    from lvmdo.pipeline import run_study

    base = read_study_dict(ROOT / "studies" / "delta3_gto.toml")
    data = base | serial_study_tables(eq)
    data["study"] = dict(base["study"], name="delta3_4slv")
    out = run_study(validate_study(data), tmp_path)
    s = out.result.summary
    assert out.result.converged
    assert s["final_mass"] == pytest.approx(7529.712, abs=0.02)
    assert s["final_time"] == pytest.approx(924.1413, abs=0.01)
    assert s["remaining_propellant"] == pytest.approx(886.0, abs=0.5)


def test_parallel_summary_and_report():
    """``design.parallel`` of a serial-equivalent design (without the flight): the 2SLV's GLOM uses the
    desired payload (here 3000 kg, not the base study's 4164 kg), its phases' Δm_p sum to 0 and the
    exact variant's are 0; the report states the flight, and a flight that did not converge or was
    not flown says so (report.md section and the terminal table's title)."""
    from lvmdo.approaches.decoupled_design import constant_thrust_values, parallel_summary
    from lvmdo.reports.design_report import parallel_section, parallel_table
    from lvmdo.study.loader import apply_overrides
    from lvmdo.vehicle.design import designed_stages, resolve_design_study

    data = read_study_dict(ROOT / "studies" / "design_delta3_2slv_decoupled.toml")
    study, equivalent = resolve_design_study(validate_study(apply_overrides(data, ["design.payload_mass=3000"])))
    stages = designed_stages(study)
    values = constant_thrust_values(stages, T52_MP)
    p = parallel_summary(equivalent, values, stages, study=study)
    m_s = [d.structural_mass(m) for d, m in zip(stages, T52_MP)]
    assert p["glom"] == pytest.approx(T52_MP.sum() + sum(m_s) + 3000.0, rel=1e-14)
    assert p["exact"]["glom"] == pytest.approx(p["glom"], rel=1e-14)
    assert sum(ph["delta_m_p"] for ph in p["phases"]) == pytest.approx(0.0, abs=1e-8)
    assert all(ph["delta_m_p"] == pytest.approx(0.0, abs=1e-9) for ph in p["exact"]["phases"])
    assert "flight" not in p and p["stages"][0]["count"] == 9
    p["flight"] = {"status": "optimal", "payload_max": 4142.17, "payload_desired": 4164.0, "difference": -21.83,
                   "iterations": 177, "max_violation": 8.9e-8, "run_dir": "parallel_2slv"}
    text = "\n".join(parallel_section(p))
    assert "2SLV flown: optimal, maximum payload **4142.2 kg** against the desired 4164.0 kg (-21.8 kg)" in text
    assert "| booster | 9 |" in text and "booster_boost3 3 ×" in text
    assert parallel_table(p)[0] == "2SLV flown: optimal, payload 4142.2 kg (desired 4164.0, -21.8 kg)"
    p["flight"]["status"] = "not_converged"
    assert "**2SLV flight NOT CONVERGED** (not_converged)" in "\n".join(parallel_section(p))
    assert parallel_table(p)[0].startswith("2SLV flight NOT CONVERGED (not_converged), payload 4142.2 kg")
    p["flight"] = {"status": "not_flown", "message": "StudyError: x", "payload_desired": 4164.0}
    assert "**2SLV not flown**: StudyError: x" in "\n".join(parallel_section(p))
    assert parallel_table(p)[0] == "2SLV (not flown: StudyError: x)"
    # a serial optimum that identical units cannot fly (t1 = 80, t2 = 40, t3 = 5 s): reported, not raised
    bad = parallel_summary(equivalent, constant_thrust_values(stages, equivalent.mass_flow * [80.0, 40.0, 5.0, 700.0]),
                           stages, study=study)
    assert "cannot fly the sequence" in bad["error"] and bad["flight"]["status"] == "not_flown"
    assert bad["exact"]["phases"][0]["duration"] == pytest.approx(80.0, rel=1e-12)
    assert "Not converted: parallel_from_serial: identical units cannot fly" in "\n".join(parallel_section(bad))
    assert parallel_table(bad)[0].startswith("2SLV: not converted") and parallel_table(bad)[2] == []
