"""StagingComp (OpenMDAO): values equal optimal_staging, exact partials pass check_partials."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials
from partials_check import assert_partials

from lvmdo.staging import optimal_staging
from lvmdo.staging.component import StagingComp


def _problem(n, isp, eps, mpl, dv, drops=None):
    prob = om.Problem()
    comp = prob.model.add_subsystem("stg", StagingComp(num_stages=n), promotes=["*"])
    if drops is None:  # f = 0 is the edge of f >= 0: a one-sided difference there
        comp.set_check_partial_options("drop_mass", form="forward", step=1e-3, step_calc="abs")
    prob.setup(force_alloc_complex=False)
    if drops is not None:
        prob.set_val("drop_mass", drops, units="kg")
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


def _split(data):
    """check_partials data without / with only the drop_mass columns."""
    rest = {c: {k: v for k, v in d.items() if k[1] != "drop_mass"} for c, d in data.items()}
    drops = {c: {k: v for k, v in d.items() if k[1] == "drop_mass"} for c, d in data.items()}
    return rest, drops


@pytest.mark.parametrize("n, isp, eps, mpl, dv", CASES)
def test_check_partials(n, isp, eps, mpl, dv):
    """Analytic (implicit-function theorem on Eq 3.39) vs central finite differences; the drop_mass
    columns at f = 0 by a forward difference of 1e-3 kg: measured <= 4.0e-5 absolute there (1.3e-5
    relative: the no-drop root stops at |F| <= 1e-13 ΔV, ~4e-8 kg of GLOM, seen through a 1e-3 kg
    step), bound 4e-4 + 1e-4 relative. The envelope theorem below checks them without FD noise."""
    prob = _problem(n, isp, eps, mpl, dv)
    data = assert_partials(prob, method="fd", form="central", step=1e-6, step_calc="rel_avg", atol=1e-5, rtol=2e-6,
                           keep=lambda of, wrt: wrt != "drop_mass")
    assert_check_partials(_split(data)[1], atol=4e-4, rtol=1e-4)


DROP_CASES = [  # all drops > 0: a central difference needs f - h >= 0
    (3, [280.0, 287.5, 295.9], [8533 / 96243, 2486 / 26300, 1433 / 12000], 2753.0, 8829.15, [100.0, 540.0, 50.0]),
    (4, [281.0, 266.0, 295.0, 460.0], [0.123, 0.18, 0.126, 0.151], 2500.0, 12421.8, [300.0, 540.0, 50.0, 100.0]),
    (3, [280.0, 287.5, 295.9], [8533 / 96243, 2486 / 26300, 1433 / 12000], 300.0, 7000.0, [2e4, 5e3, 1e3]),
]


@pytest.mark.parametrize("n, isp, eps, mpl, dv, drops", DROP_CASES)
def test_check_partials_with_drops(n, isp, eps, mpl, dv, drops):
    """With drop masses (the backward pass of lvmdo.staging.drops, implicit-function theorem on its
    root), every input: central differences, measured <= 1.2e-3 absolute on entries of 1e2-1e5 (3.8e-6
    relative: FD noise at a 1e-6 step on 1e5 kg), bound 1e-2 + 4e-5 relative; the third case has
    stage 1 inactive."""
    prob = _problem(n, isp, eps, mpl, dv, drops)
    assert_partials(prob, method="fd", form="central", step=1e-6, step_calc="rel_avg", atol=1e-2, rtol=4e-5)


@pytest.mark.parametrize("n, isp, eps, mpl, dv, drops", DROP_CASES + [(c[0], *c[1:5], [0.0] * c[0]) for c in CASES])
def test_glom_sensitivity_to_drops_is_the_envelope(n, isp, eps, mpl, dv, drops):
    """Envelope theorem: at the optimum dGLOM/df_k = ∂m_0,1/∂f_k at fixed Λ = Π_{j<=k} φ_j with
    φ_j = m_0,j/(m_0,j+1 + f_j) (Eq 3.9 with drops), from the result's masses — not from the IFT code.
    Measured <= 1.8e-15 relative (bound 2e-14), with and without drops."""
    prob = _problem(n, isp, eps, mpl, dv, drops)
    r = optimal_staging(isp, eps, mpl, dv, drop_mass=drops)
    m0 = np.append(r.initial_mass, mpl)
    phi = m0[:-1] / (m0[1:] + np.asarray(drops))
    J = prob.compute_totals(of=["glom"], wrt=["drop_mass"])
    np.testing.assert_allclose(J["glom", "drop_mass"][0], np.cumprod(phi), rtol=2e-14)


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
    assert_partials(prob, method="fd", form="central", step=1e-5, step_calc="rel_avg", atol=1e-5, rtol=2e-6)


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
