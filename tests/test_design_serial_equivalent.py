"""Delta III serial equivalent (4SLV, Table 5.1) and the 2SLV conversion back (Table 5.2)."""
from pathlib import Path

import numpy as np
import pytest

from lvmdo.constants import G0
from lvmdo.design.serial_equivalent import parallel_from_serial, serial_equivalent, serial_study_tables
from lvmdo.staging import evaluate_serial, optimal_staging
from lvmdo.staging.parallel import average_isp
from lvmdo.study.loader import load_study, read_study_dict, validate_study
from lvmdo.vehicle.sequence import flight_plan

ROOT = Path(__file__).resolve().parents[1]
PAYLOAD = 4164.0
# Table 5.2, first block: "4SLV in serial - optimized"
T52_MS = np.array([10832.0, 5059.0, 1586.0, 3069.0])
T52_MP = np.array([102592.0, 58094.0, 7276.0, 20811.0])
T52_TB = np.array([59.5, 55.6, 20.0, 866.0])


@pytest.fixture(scope="module")
def eq():
    s = load_study(ROOT / "studies" / "delta3_gto.toml")
    return serial_equivalent(s.vehicle, s.phases)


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
    """Conversion of Table 5.2's serial block back to 9 boosters + core + 2nd stage (the 2SLV rows).
    Tolerances: boosters 0.3 % and core 0.6 % (the thesis rounds the booster to 13200 kg and gives the
    core the rest, 49150 ≈ 167962 − 118800 − 12 kg; our rule gives 13170 / 49429 kg), thrust the same
    (Isp g0 m_p/t_b), second stage to 0.05 % (866 s printed for 866.09 s); the vehicle mass is the
    serial total exactly, 209316 vs the printed 209328 (whose rows sum to 209310)."""
    p = parallel_from_serial(eq, T52_MP, T52_MS)
    bo, core, up = p.stage("booster"), p.stage("stage1"), p.stage("stage2")
    assert bo.count == 9
    assert bo.propellant_mass == pytest.approx(13200.0, rel=3e-3)
    assert bo.structural_mass == pytest.approx(1766.0, rel=1e-3)
    assert bo.thrust == pytest.approx(616345.0, rel=3e-3)
    assert bo.burn_time == pytest.approx(59.5, abs=0.05)
    assert core.propellant_mass == pytest.approx(49150.0, rel=6e-3)
    assert core.structural_mass == pytest.approx(1586.0, abs=1.0)
    assert core.thrust == pytest.approx(1077174.0, rel=6e-3)
    assert core.burn_time == pytest.approx(135.0, abs=0.05)
    assert up.propellant_mass == pytest.approx(20811.0, rel=1e-12)
    assert up.structural_mass == pytest.approx(3069.0, abs=1.0)
    assert up.thrust == pytest.approx(110103.0, rel=5e-4)
    assert up.burn_time == pytest.approx(866.0, abs=0.5)
    assert p.vehicle_mass == pytest.approx(T52_MS.sum() + T52_MP.sum(), rel=1e-14)  # mass conserved
    assert p.vehicle_mass == pytest.approx(209328.0, rel=1e-4)
    # the core keeps its Table 4.2 mass flow, so its thrust is unchanged (Eq 5.2)
    assert core.thrust == pytest.approx(core.isp * G0 * core.mass_flow, rel=1e-12)


def test_identity_on_the_original_vehicle(eq):
    """Converting the serial equivalent of Delta III itself gives Delta III back (Table 4.2)."""
    p = parallel_from_serial(eq, eq.propellant_mass, eq.structural_mass)
    for name, mp, ms, thrust in [("booster", 17010.0, 2280.0, 628500.0), ("stage1", 95550.0, 8830.0, 1083100.0),
                                 ("stage2", 16820.0, 2480.0, 110094.0)]:
        st = p.stage(name)
        assert st.propellant_mass == pytest.approx(mp, rel=1e-12)
        assert st.structural_mass == pytest.approx(ms, rel=1e-12)
        assert st.thrust == pytest.approx(thrust, rel=1e-12)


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
    got, ref = flight_plan(study.vehicle, study.phases), flight_plan(original.vehicle, original.phases)
    assert got.lift_off_mass == pytest.approx(ref.lift_off_mass, rel=1e-14)
    assert got.final_dry_mass == pytest.approx(ref.final_dry_mass, rel=1e-14)
    for a, b in zip(got.phases, ref.phases):
        assert (a.thrust_vac, a.mdot, a.max_duration, a.drop_mass) == pytest.approx(
            (b.thrust_vac, b.mdot, b.max_duration, b.drop_mass), rel=1e-13)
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
