"""Bad trajectory inputs are rejected before any model is built (issue 4)."""
import copy
from pathlib import Path

import pytest
import tomllib

from lvmdo.errors import StudyError
from lvmdo.study import validate_study

BASE = tomllib.loads((Path(__file__).resolve().parents[2] / "studies" / "delta3_gto.toml").read_text())


def _err(mutate) -> StudyError:
    data = copy.deepcopy(BASE)
    mutate(data)
    with pytest.raises(StudyError) as info:
        validate_study(data)
    return info.value


def test_base_is_valid():
    validate_study(copy.deepcopy(BASE))


def test_inclination_below_latitude():
    e = _err(lambda d: d["target"].update(inc=[20.0, "deg"]))
    assert e.field == "target.inc" and "Eq A.5" in e.problem and "28.5" in e.allowed


def test_unreachable_orbit_energy():
    # with a 60 t payload the stages' ideal delta-V (rocket equation, no losses) cannot reach GTO
    # energy from the pad: the bound E_f <= (v0 + dV)^2/2 - mu/r0 of trajectory_checks._check_energy
    e = _err(lambda d: d["vehicle"].update(payload_mass=[60.0, "t"]))
    assert e.field == "target.a" and "unreachable" in e.problem


def test_phase_burns_more_propellant_than_loaded():
    e = _err(lambda d: d["phases"][2].update(duration=[150.0, "s"]))
    assert e.field == "phases[2].duration" and "propellant" in e.problem


def test_jettisoned_units_cannot_burn_again():
    def mutate(d):
        d["phases"][1]["burn"] = {"booster": 6, "stage1": 1}  # only 3 boosters left after phase 1
    e = _err(mutate)
    assert e.field == "phases[1].burn.booster" and "still attached" in e.problem


def test_negative_mass():
    e = _err(lambda d: d["vehicle"]["stages"][0].update(structural_mass=[-1, "kg"]))
    assert e.field == "vehicle.stages[0].structural_mass" and ">= 0" in e.allowed


def test_incompatible_units():
    e = _err(lambda d: d["launch"].update(latitude=[28.5, "m"]))
    assert e.field == "launch.latitude" and "not compatible" in e.problem


def test_unknown_stage_in_phase():
    e = _err(lambda d: d["phases"][0]["burn"].update(stage9=1))
    assert e.field == "phases[0].burn.stage9" and "booster" in e.allowed


def test_duration_and_bounds_exclusive():
    e = _err(lambda d: d["phases"][3].update(duration=[600.0, "s"]))
    assert e.field == "phases[3].duration"


def test_perigee_inside_earth():
    e = _err(lambda d: d["target"].update(a=[7.0e6, "m"], e=0.2))
    assert e.field == "target.e" and "inside the Earth" in e.problem


def test_inconsistent_isp():
    e = _err(lambda d: d["vehicle"]["stages"][2].update(isp=[400.0, "s"]))
    assert e.field == "vehicle.stages[2].isp" and "disagrees" in e.problem
