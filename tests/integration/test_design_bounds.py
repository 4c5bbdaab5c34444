"""``propellant_mass_bounds`` of a designed stage (coupled approach): a loading limit of a motor
case, or a fixed loading (equal bounds), imposed on the stage's m_p = I / (Isp g0) (Eqs 5.1-5.2)
in the coupled NLP (lvmdo.design.coupling)."""
from __future__ import annotations

import copy
from pathlib import Path

import pytest

from lvmdo.catalog import read_study_dict
from lvmdo.errors import StudyError
from lvmdo.study.loader import apply_overrides, validate_study

STUDIES = Path(__file__).resolve().parents[2] / "studies"
CONST = STUDIES / "design_vega_peo_coupled_const.toml"
#: coarse mesh of the default run (the study: 8 / 6 / 6 / 8 segments), as tests/integration/test_design_study.py
COARSE = [f"phases.{k}.segments={n}" for k, n in {0: 5, 1: 4, 2: 4, 3: 5}.items()]


def _study(*overrides):
    return validate_study(apply_overrides(copy.deepcopy(read_study_dict(CONST)), COARSE + list(overrides)))


def _solve(study, tmp_path):
    from lvmdo.approaches.design_study import solve

    res = solve(study, tmp_path)
    assert res.status == "optimal", res.summary["nlp"]["message"]
    return res.summary["design"]


@pytest.fixture(scope="module")
def free(tmp_path_factory):
    return _solve(_study(), tmp_path_factory.mktemp("free"))


def test_fixed_loading_is_flown_and_costs_glom(free, tmp_path):
    """Z23 fixed at Table 5.5's 16,974 kg: the optimum carries exactly that (the constraint is an
    equality), and its GLOM is not below the free optimum (a minimum under one more constraint).
    Measured on this mesh: free 127,007.5 kg (Z23 19,189.5 kg), fixed 127,216.8 kg (+0.16 % for a
    -11.5 % stage 2: the split is flat in GLOM, thesis Sec 5.1.4)."""
    d = _solve(_study('design.stages.1.propellant_mass_bounds=[[16974, 16974], "kg"]'), tmp_path)
    z23 = next(s for s in d["stages"] if s["name"] == "Z23")
    free_z23 = next(s for s in free["stages"] if s["name"] == "Z23")
    assert abs(free_z23["m_p"] - 16974.0) > 1000.0  # the bound moves the design (free: ~19.7 t)
    assert z23["m_p"] == pytest.approx(16974.0, abs=0.01)
    assert {b["bound"] for b in z23["active_bounds"]} == {"propellant_mass_lower", "propellant_mass_upper"}
    assert d["glom"] >= free["glom"] * (1 - 1e-9)
    # m_p = T t_b / (Isp g0) still holds for the constant thrust (Eqs 5.1-5.2)
    assert z23["T_avg"] * z23["t_b"] / (287.5 * 9.80665) == pytest.approx(16974.0, rel=1e-9)


def test_loading_limit_is_active_below_the_free_optimum(free, tmp_path):
    """An upper limit 1 t below the free optimum's P80 loading binds at its value."""
    p80 = next(s for s in free["stages"] if s["name"] == "P80")["m_p"]
    hi = round(p80 - 1000.0)
    d = _solve(_study(f'design.stages.0.propellant_mass_bounds=[[50000, {hi}], "kg"]'), tmp_path)
    got = next(s for s in d["stages"] if s["name"] == "P80")["m_p"]
    assert got == pytest.approx(hi, abs=0.01)
    p80 = next(s for s in d["stages"] if s["name"] == "P80")
    assert [b["bound"] for b in p80["active_bounds"]] == ["propellant_mass_upper"]
    assert p80["limits"]["propellant_mass"]["source"] == "propellant_mass_bounds (given)"
    assert d["glom"] >= free["glom"] * (1 - 1e-9)


def test_decoupled_cannot_bound_a_loading():
    data = read_study_dict(STUDIES / "design_vega_peo_decoupled.toml")
    data = apply_overrides(data, ['design.stages.0.propellant_mass_bounds=[[50000, 90000], "kg"]'])
    with pytest.raises(StudyError) as err:
        validate_study(data)
    assert err.value.field == "design.stages[0].propellant_mass_bounds"
