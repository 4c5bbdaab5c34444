"""dGLOM*/dθ of a coupled design (lvmdo.post.design_sensitivity, ``lvmdo sens`` on a design study)
against central finite differences of re-optimizations and against the ideal-rocket / Lagrange
staging growth factor of thesis Ch. 3: studies/sens_design_vega_const.toml on a coarse mesh in the
default run (six FD checks), the shipped mesh with all its checks under ``-m validation``."""
import json
import math
from pathlib import Path

import pytest
from cli_helpers import run_lvmdo, sens_parameter, sens_summary, set_args

ROOT = Path(__file__).resolve().parents[2]
STUDY = "studies/sens_design_vega_const.toml"
#: coarse mesh (study: 8 / 6 / 6 / 8 segments) and six checked parameters (central FD of
#: re-optimizations: 12 re-optimizations warm-started from the optimum), each mapping θ onto the
#: design model differently (designed-stage Isp: two inputs; AVUM Isp: the phase parameter; AVUM
#: structure: GLOM item + final dry mass + reserve; C_D: s_ref; the target: the transfer apogee
#: bound + reserve + circularisation fraction)
CHECKED = ["payload_mass", "isp:Z9", "isp:AVUM", "structural_mass:AVUM", "cd_scale", "target.altitude"]
COARSE = [f"phases.{k}.segments={n}" for k, n in enumerate((4, 3, 3, 4))] + [
    "sensitivity.check=[" + ", ".join(f'"{n}"' for n in CHECKED) + "]"]


def lvmdo(*args, timeout=1800):
    return run_lvmdo(*args, timeout=timeout)


_sets = set_args


_param = sens_parameter


@pytest.fixture(scope="module")
def coarse(tmp_path_factory):
    return sens_summary(STUDY, tmp_path_factory.mktemp("sens_design"), COARSE)


def ideal_payload_growth(summary) -> float:
    """dGLOM/dm_pl of the ideal-rocket model of the design (thesis Ch. 3), independent of the NLP.

    The three designed stages are a minimum-GLOM serial staging (Lagrange, Eqs 3.28-3.49,
    ``lvmdo.staging.optimal_staging``) under the fixed items m_up (AVUM loaded, payload), the 540 kg
    fairing dropping with stage 2 as the trajectory drops it (drop_mass), for the ideal ΔV they give
    at the optimum (rocket equation, Eq 3.4). With ΔV fixed the growth factor ∂GLOM/∂m_up is a
    central difference of that staging (without the drop it would be GLOM/m_up, Eqs 3.45-3.46).
    A payload kilogram also rides on the AVUM, whose ideal ΔV c_A ln(m_A0/m_f) (m_A0 = m_pl + AVUM
    loaded; m_f from the held-back propellant, (1 − k) m_f = m_pl + m_dry + reserve, Eqs A.14-A.15)
    falls; the designed stages make up that ΔV at ∂GLOM/∂ΔV (central difference of the staging)."""
    from lvmdo.constants import G0
    from lvmdo.staging import optimal_staging
    from lvmdo.study import load_study
    from lvmdo.trajectory.builder import circularisation_fraction

    d = summary["design"]
    st = d["stages"]
    isp, eps = [s["isp"] for s in st], [s["structural_ratio"] for s in st]
    fairing = d["fixed_items"]["fairing"]
    drops = [0.0, fairing, 0.0]  # with Z23 (phase z23 jettisons it)
    m_up = sum(v for k, v in d["fixed_items"].items() if k != "fairing")
    m, dv = m_up, 0.0
    for s, f in zip(reversed(st), reversed(drops)):
        m0 = m + s["m_p"] + s["m_s"] + f
        dv += G0 * s["isp"] * math.log(m0 / (m0 - s["m_p"]))
        m = m0

    def glom(mu, v):
        return float(optimal_staging(isp, eps, mu, v, drop_mass=drops).glom)

    dg_dmu = (glom(m_up + 1.0, dv) - glom(m_up - 1.0, dv)) / 2.0
    dg_dv = (glom(m_up, dv + 1.0) - glom(m_up, dv - 1.0)) / 2.0
    avum = summary["phases"][-1]
    k = circularisation_fraction(load_study(ROOT / STUDY))
    d_res = next(t["factor"] for t in _param(summary, "payload_mass")["terms"]  # ∂reserve/∂m_pl, Eqs 4.10-4.14
                 if "transfer reserve" in t["name"])                                 # (0.011)
    c_a = G0 * 314.6  # AVUM Isp, components/motors/AVUM.toml
    d_dv_avum = c_a * (1.0 / avum["m0"] - (1.0 + d_res) / (1.0 - k) / avum["mf"])
    return dg_dmu - dg_dv * d_dv_avum


def test_kkt_of_the_design_optimum(coarse):
    s = coarse["sensitivity"]
    assert s["at_optimum"] and s["objective_kind"] == "min_glom"
    # stationarity solved by least squares: measured residual 2.69e-6 (scaled, relative; this tree
    # 2026-12-18), the q and a limits added to the P80 phase active (4 inequality rows)
    assert s["kkt"]["residual"] < 3e-5 and s["kkt"]["sign_violations"] == 0
    assert s["kkt"]["active"]["inequality"] >= 2
    assert s["objective_value"] == pytest.approx(coarse["glom"], rel=1e-9)
    # an independent value: IPOPT's own multipliers of the separations and the lift-off constraint;
    # measured (this tree) 1.9e-5 .. 4.1e-5 relative (separation.liftoff the largest), q 3.5e-6
    for name, (ours, ipopt) in s["driver_multipliers"].items():
        if name.startswith("separation") or name in ("remaining.m", "traj.p80.timeseries.q"):
            assert ours == pytest.approx(ipopt, rel=4e-4), name


def test_payload_sensitivity_matches_reoptimizations_and_the_ideal_rocket(coarse):
    p = _param(coarse, "payload_mass")
    fd = p["fd"]
    assert fd["converged"]
    # measured on this mesh (this tree): 51.147907 kg/kg (multipliers) vs 51.148099 (central FD,
    # h = 1.488 kg): 3.7e-6 relative
    assert p["derivative"] == pytest.approx(fd["derivative"], rel=4e-5)
    assert fd["plus"]["objective"] > coarse["glom"] > fd["minus"]["objective"]
    # the ideal-rocket / Lagrange model (thesis Ch. 3, see ideal_payload_growth): measured 58.61 kg/kg
    # (43.96 at fixed ΔV + 14.65 for the ΔV the AVUM loses) vs the NLP's 51.15 (-12.7 %, 2026-12-18).
    # A model difference, not an error: the ideal model holds the ΔV fixed, while the NLP's losses
    # fall as the vehicle grows (drag D/m at the same frontal area); 15 % allowed. (With the fairing
    # wrongly carried as payload through stage 3 this model gave 53.50, -4.4 %: a better match for a
    # wrong reason.)
    ideal = ideal_payload_growth(coarse)
    assert p["derivative"] == pytest.approx(ideal, rel=0.15)
    # and well above the bare growth factor GLOM/m_up = 38.8 that ignores the AVUM's ΔV loss
    assert p["derivative"] > 1.2 * coarse["glom"] / sum(coarse["design"]["fixed_items"].values())


@pytest.mark.parametrize("name, measured", [
    # multiplier vs central FD of re-optimizations on this mesh, relative (this tree, 2026-12-18);
    # allowed 10x. The FD agrees with the regression values recorded 2026-12-15 (-495.96370,
    # -78.074607, 57.434840, 9578.0041, 0.033129673) to 2e-8 relative.
    ("isp:Z9", 5.4e-7),                # -495.963966 vs -495.963699 kg/s
    ("isp:AVUM", 1.9e-6),              # -78.074457 vs -78.074607 kg/s
    ("structural_mass:AVUM", 3.4e-6),  # 57.435036 vs 57.434840 kg/kg
    ("cd_scale", 1.4e-6),              # 9578.0178 vs 9578.0040 kg
    ("target.altitude", 5.4e-6),       # 0.03312985 vs 0.03312967 kg/m
])
def test_more_sensitivities_match_reoptimizations(coarse, name, measured):
    p = _param(coarse, name)
    assert p["fd"]["converged"], name
    assert p["derivative"] == pytest.approx(p["fd"]["derivative"], rel=10 * measured), name


def test_signs_a_designer_expects(coarse):
    # more Isp or a lighter structure -> a lighter vehicle; a tighter q / a limit -> heavier
    for n in ("isp:P80", "isp:Z23", "isp:Z9", "isp:AVUM", "q_max:p80", "axial_accel_max:p80"):
        assert _param(coarse, n)["derivative"] < 0, n
    for n in ("structural_ratio:P80", "structural_ratio:Z23", "structural_ratio:Z9", "structural_mass:AVUM",
              "payload_mass", "cd_scale", "target.altitude"):
        assert _param(coarse, n)["derivative"] > 0, n
    # a designed stage's Isp moves two inputs (propellant for the impulse, mass flow): both terms listed
    terms = {t["name"] for t in _param(coarse, "isp:P80")["terms"]}
    assert terms == {"design.P80.shape.isp", "traj.p80.parameters:isp"}


def test_design_run_directory(coarse):
    run = Path(coarse["run_dir"])
    for name in ("sensitivity.json", "sensitivity.csv", "tornado.png", "design.csv", "report.md", "report.html"):
        assert (run / name).is_file(), name
    assert "Sensitivities of the optimum" in (run / "report.html").read_text()
    assert "Designed vehicle" in (run / "report.md").read_text()
    # lvmdo report rebuilds the sens run with its sensitivity section and tornado chart
    for name in ("report.html", "tornado.png"):
        (run / name).unlink()
    p = lvmdo("report", str(run), timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    assert (run / "tornado.png").is_file()
    page = (run / "report.html").read_text()
    assert "Sensitivities of the optimum" in page and "Designed vehicle" in page
    assert (run / "report.md").read_text().count("## Sensitivities of the optimum") == 1


@pytest.mark.parametrize("override,problem", [
    ('sensitivity.parameters=["structural_ratio:AVUM"]', "no such designed stage"),
    ('sensitivity.parameters=["structural_mass:P80"]', "follows from its propellant"),
    ('design.approach="decoupled"', "coupled approach"),
])
def test_bad_design_sensitivity_input_exit_2(tmp_path, override, problem):
    p = lvmdo("sens", STUDY, "--set", override, "--out", str(tmp_path / "r"), timeout=120)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip().splitlines()
    assert len(line) == 1 and line[0].startswith(f"error: {STUDY}:") and problem in line[0], p.stderr
    assert not (tmp_path / "r").exists()


def test_payload_mass_is_only_a_design_parameter(tmp_path):
    p = lvmdo("sens", "studies/delta3_gto.toml", "--set", 'sensitivity.parameters=["payload_mass"]',
              "--out", str(tmp_path / "r"), timeout=120)
    assert p.returncode == 2 and "unknown parameter 'payload_mass'" in p.stderr, p.stderr


@pytest.mark.validation
def test_vega_design_sensitivities_vs_finite_differences(tmp_path):
    """The shipped study: every checked dGLOM*/dθ against central FD of re-optimizations (13
    parameters from one optimum; FD 10 re-optimizations), within about 10x the error measured on
    this tree (2026-12-18, lvmdo sens --check, optimal, GLOM 127546.67 kg): isp:P80 -647.58995 vs
    -647.59086 kg/s (1.4e-6), structural_ratio:Z23 296238.70 vs 296238.45 kg (8.4e-7),
    payload_mass 50.963321 vs 50.963375 (1.1e-6), q_max:p80 -0.06058176 vs -0.06058157 kg/Pa
    (3.1e-6), axial_accel_max:p80 -58.2416 vs -58.2132 kg/(m/s^2) (4.9e-4). The ideal-rocket
    growth factor (ideal_payload_growth, the fairing dropped with stage 2 as the trajectory drops
    it): 58.48 vs the NLP's 50.96 (-12.9 %, measured on this tree 2026-12-18): the model difference
    test_payload_sensitivity_matches_reoptimizations_and_the_ideal_rocket explains (fixed ΔV against
    losses that fall as the vehicle grows), 15 % allowed as there. (53.39 and 8 % were this test's
    numbers with the fairing carried as payload through stage 3, the wrong bookkeeping.)"""
    p = lvmdo("sens", STUDY, "--check", "--json", "--quiet", "--out", str(tmp_path), timeout=5400)
    assert p.returncode == 0, p.stderr[-3000:]
    s = json.loads(p.stdout)
    checked = [q for q in s["sensitivity"]["parameters"] if "fd" in q]
    assert {q["name"] for q in checked} == {"isp:P80", "structural_ratio:Z23", "payload_mass", "q_max:p80",
                                           "axial_accel_max:p80"}
    rel = {"isp:P80": 1.4e-5, "structural_ratio:Z23": 1e-5, "payload_mass": 1.1e-5, "q_max:p80": 3e-5,
           "axial_accel_max:p80": 5e-3}  # 10x measured, docstring
    for q in checked:
        assert q["fd"]["converged"], q["name"]
        assert q["derivative"] == pytest.approx(q["fd"]["derivative"], rel=rel[q["name"]]), q["name"]
    assert _param(s, "payload_mass")["derivative"] == pytest.approx(ideal_payload_growth(s), rel=0.15)
