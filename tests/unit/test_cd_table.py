"""C_D(Mach) tables (components/aero) and CdMachComp."""
import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

from lvmdo.aero.cd_table import CdMachComp, CdTable, list_cd_tables, load_cd_table

# OpenTsiolkovsky sample table and GELATO example (public-data.md)
OT_M = [0.0, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0]
OT_CD = [0.28, 0.29, 0.35, 0.64, 0.67, 0.69, 0.66, 0.62, 0.58, 0.55, 0.48, 0.42, 0.38, 0.355, 0.33]
GE_M = [0.0, 0.7, 1.0, 1.5, 2.0, 5.0]
GE_CD = [0.30, 0.30, 0.65, 0.65, 0.60, 0.30]


def test_files_and_reference_areas():
    names = list_cd_tables()
    assert {"vega_full", "vega_upper", "vega_stage1", "vega_stage2", "vega_stage3"} <= set(names)
    # thesis Sec. 4.3.1: S = 7.07 m**2 for the 3 m first stage
    assert load_cd_table("vega_full").s_ref == pytest.approx(7.07, abs=0.005)
    for n in names:
        t = load_cd_table(n)
        assert (list(t.mach), list(t.cd)) in [(OT_M, OT_CD), (GE_M, GE_CD)]
        assert "NOT the thesis" not in t.source  # the disclaimer is in the file header
        np.testing.assert_allclose(t(t.mach), t.cd, rtol=1e-14)  # interpolates the data


def test_monotone_no_overshoot_and_clamped():
    t = load_cd_table("vega_stage1")  # GELATO: flat 0.30 to M 0.7, flat 0.65 from 1.0 to 1.5
    m = np.linspace(-1.0, 7.0, 8001)
    cd = t(m)
    assert cd.min() >= 0.30 - 1e-15 and cd.max() <= 0.65 + 1e-15
    np.testing.assert_allclose(t(np.linspace(0.0, 0.7, 50)), 0.30, rtol=1e-14)
    assert t(-1.0) == pytest.approx(0.30) and t(7.0) == pytest.approx(0.30)
    assert t.evaluate(7.0)[1] == 0.0


def test_component_partials():
    nn = 9
    tab = load_cd_table("vega_full")
    p = om.Problem()
    p.model.add_subsystem("cd", CdMachComp(num_nodes=nn, table=tab), promotes=["*"])
    p.setup(force_alloc_complex=True)
    m = np.array([0.1, 0.5, 0.9, 1.05, 1.3, 2.2, 3.7, 4.9, 6.0])
    p.set_val("mach", m)
    p.run_model()
    np.testing.assert_allclose(p.get_val("cd"), tab(m), rtol=1e-14)
    assert_partials(p, method="cs", atol=1e-10, rtol=1e-8)


def test_tuple_table_and_validation():
    c = CdMachComp(num_nodes=2, table=(GE_M, GE_CD))
    p = om.Problem()
    p.model.add_subsystem("cd", c)
    p.setup()
    p.set_val("cd.mach", [1.2, 3.0])
    p.run_model()
    assert p.get_val("cd.cd")[0] == pytest.approx(0.65)
    with pytest.raises(ValueError):
        CdTable(np.array([0.0, 0.0]), np.array([0.3, 0.3]))
