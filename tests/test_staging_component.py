"""StagingComp (OpenMDAO): values equal optimal_staging, exact partials pass check_partials."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from lvmdo.staging import optimal_staging
from lvmdo.staging.component import StagingComp


def _problem(n, isp, eps, mpl, dv):
    prob = om.Problem()
    prob.model.add_subsystem("stg", StagingComp(num_stages=n), promotes=["*"])
    prob.setup(force_alloc_complex=False)
    prob.set_val("isp", isp, units="s")
    prob.set_val("structural_ratio", eps)
    prob.set_val("payload_mass", mpl, units="kg")
    prob.set_val("delta_v", dv, units="m/s")
    prob.run_model()
    return prob


CASES = [
    (2, [270.0, 305.0], [0.15, 0.14], 150.0, 8007.14),  # Table 3.2 col 1
    (3, [360.0, 450.0, 400.0], [0.15, 0.12, 0.11], 2000.0, 10633.98),  # Table 3.2 col 4
    (4, [281.0, 266.0, 295.0, 460.0], [0.123, 0.18, 0.126, 0.151], 2500.0, 12421.8),  # Table 3.3 serial
    (1, [320.0], [0.1], 100.0, 4000.0),
]


@pytest.mark.parametrize("n, isp, eps, mpl, dv", CASES)
def test_values_match_function(n, isp, eps, mpl, dv):
    prob = _problem(n, isp, eps, mpl, dv)
    r = optimal_staging(isp, eps, mpl, dv)
    assert prob.get_val("glom", units="kg")[0] == pytest.approx(r.glom, rel=1e-14)
    np.testing.assert_allclose(prob.get_val("stage_mass", units="kg"), r.stage_mass, rtol=1e-14)
    np.testing.assert_allclose(prob.get_val("mass_ratio"), r.mass_ratio, rtol=1e-14)


@pytest.mark.parametrize("n, isp, eps, mpl, dv", CASES)
def test_check_partials(n, isp, eps, mpl, dv):
    """Analytic (implicit-function theorem on Eq 3.39) vs central finite differences."""
    prob = _problem(n, isp, eps, mpl, dv)
    data = prob.check_partials(method="fd", form="central", step=1e-6, step_calc="rel_avg", out_stream=None)
    assert_check_partials(data, atol=1e-5, rtol=2e-6)


def test_glom_sensitivity_is_the_lagrange_multiplier():
    """Envelope theorem on Eq 3.34: d ln(m_0/m_pl)/dΔV = -p, so d m_0/dΔV = -p m_0 (independent of FD)."""
    isp, eps, mpl, dv = [270.0, 305.0, 305.0], [0.15, 0.14, 0.12], 150.0, 8007.14
    prob = _problem(3, isp, eps, mpl, dv)
    r = optimal_staging(isp, eps, mpl, dv)
    J = prob.compute_totals(of=["glom"], wrt=["delta_v", "payload_mass"])
    assert J["glom", "delta_v"][0, 0] == pytest.approx(-r.multiplier * r.glom, rel=1e-10)
    assert J["glom", "payload_mass"][0, 0] == pytest.approx(r.glom / mpl, rel=1e-12)  # GLOM linear in m_pl (Fig 3.8)


def test_inactive_stage_partials():
    """A stage fixed at Λ = 1 (ΔV too small) has zero mass; partials still match FD."""
    prob = _problem(2, [200.0, 450.0], [0.3, 0.05], 100.0, 200.0)
    assert prob.get_val("stage_mass")[0] == 0.0
    # larger step: ΔV_k here is constant in ε, so FD sees only solver noise (|F| <= 1e-13 ΔV) / step
    data = prob.check_partials(method="fd", form="central", step=1e-5, step_calc="rel_avg", out_stream=None)
    assert_check_partials(data, atol=1e-5, rtol=2e-6)


def test_infeasible_raises_analysis_error():
    prob = om.Problem()
    prob.model.add_subsystem("stg", StagingComp(num_stages=2), promotes=["*"])
    prob.setup()
    prob.set_val("isp", [270.0, 305.0])
    prob.set_val("structural_ratio", [0.15, 0.14])
    prob.set_val("delta_v", 20000.0)
    with pytest.raises(om.AnalysisError, match="increase Isp"):
        prob.run_model()


def test_optimizer_drives_through_component():
    """Outer SLSQP on payload_mass so that GLOM = 11508.4 kg recovers m_pl = 150 kg (Table 3.2 col 1)."""
    prob = om.Problem()
    prob.model.add_subsystem("stg", StagingComp(num_stages=2), promotes=["*"])
    prob.model.add_subsystem("obj", om.ExecComp("f = (glom - 11508.4)**2 / 1e4", glom={"units": "kg"}), promotes=["*"])
    prob.model.add_design_var("payload_mass", lower=10.0, upper=1000.0, units="kg")
    prob.model.add_objective("f")
    prob.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", tol=1e-14, disp=False)
    prob.setup()
    prob.set_val("isp", [270.0, 305.0])
    prob.set_val("structural_ratio", [0.15, 0.14])
    prob.set_val("delta_v", 8007.14)
    prob.set_val("payload_mass", 300.0)
    prob.run_driver()
    assert prob.get_val("payload_mass")[0] == pytest.approx(150.0, abs=0.01)
