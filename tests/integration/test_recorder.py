"""lvmdo.drivers.recorder: the run's cases.db keeps the optimization history (CaseReader reads
it as OpenMDAO's own) without model metadata or viewer data."""
import sqlite3

import openmdao.api as om
import pytest

from lvmdo.drivers.recorder import history_recorder


def _paraboloid(driver):
    # f = (x-3)^2 + xy + (y+4)^2 - 3, minimum -27.333... at x = 6.667, y = -7.333 (OpenMDAO's
    # paraboloid example, an independent closed form: grad f = 0)
    p = om.Problem(reports=None)
    p.model.add_subsystem("f", om.ExecComp("f = (x-3)**2 + x*y + (y+4)**2 - 3"), promotes=["*"])
    p.model.add_design_var("x", lower=-50, upper=50)
    p.model.add_design_var("y", lower=-50, upper=50)
    p.model.add_objective("f")
    p.driver = driver
    p.setup()
    p.set_val("x", 1.0)
    p.set_val("y", 1.0)
    return p


def test_history_is_recorded_and_readable(tmp_path):
    path = tmp_path / "cases.db"
    p = _paraboloid(om.ScipyOptimizeDriver(optimizer="SLSQP", tol=1e-10, disp=False))
    p.driver.add_recorder(history_recorder(path))
    p.run_driver()
    p.cleanup()
    assert not (tmp_path / "cases.db-wal").exists()  # checkpointed and closed at shutdown
    cr = om.CaseReader(str(path))
    cases = cr.list_cases("driver", out_stream=None)
    assert len(cases) >= 3
    last = cr.get_case(cases[-1])
    assert last.get_objectives()["f"][0] == pytest.approx(-27.0 - 1.0 / 3.0, abs=1e-6)
    assert last.get_design_vars()["x"][0] == pytest.approx(20.0 / 3.0, abs=1e-4)
    with sqlite3.connect(path) as con:
        assert con.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
        # no system / solver options, no N2 viewer data
        assert con.execute("SELECT COUNT(*) FROM system_metadata").fetchone()[0] == 0
        assert con.execute("SELECT COUNT(*) FROM solver_metadata").fetchone()[0] == 0
        assert con.execute("SELECT model_viewer_data FROM driver_metadata").fetchall() == []
