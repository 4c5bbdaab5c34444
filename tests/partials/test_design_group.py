"""VehicleDesignGroup: thrust shape -> stage mass -> GLOM wired (Tables 5.5, 5.13)."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_totals

from lvmdo.constants import G0
from lvmdo.design.group import DesignedStage, VehicleDesignGroup
from lvmdo.mass.sizing import VEGA_STRUCTURAL_RATIOS, StructuralRatio

VEGA_ISP = (280.0, 287.5, 295.9)


def _vega(n_segments=(0, 0, 0), t_max=(None, None, None), tr=(None, None, None)):
    stages = [DesignedStage(f"s{k + 1}", VEGA_ISP[k], StructuralRatio(VEGA_STRUCTURAL_RATIOS[k]), n_segments[k],
                            t_max[k], tr[k]) for k in range(3)]
    prob = om.Problem()
    prob.model.add_subsystem("design", VehicleDesignGroup(stages=stages, items={"avum": 1265.0, "payload": 1488.0}),
                             promotes=["*"])
    return prob


def test_table_5_5_constant_thrust():
    """Table 5.5: T 2758 / 531.7 / 173.3 kN for 90 s give m_p (Eqs 5.1-5.2), stage masses (Eq 3.12,
    Vega ε) and GLOM = Σ + 1265 + 1488 = 127245 kg within the thrusts' print rounding: half a digit
    ΔT (0.5 / 0.05 / 0.05 kN) moves m_k by ΔT t_b / (Isp g0 (1 - ε_k)) (18.0 / 1.8 / 1.7 kg), plus
    0.5 kg for the printed m_k; GLOM within the sum (22.5 kg)."""
    prob = _vega()
    prob.setup(force_alloc_complex=True)
    for name, t in zip(("s1", "s2", "s3"), (2758e3, 531.7e3, 173.3e3)):
        prob.set_val(f"{name}_thrust_initial", t, units="N")
        prob.set_val(f"{name}_burn_time", 90.0, units="s")
    prob.run_model()
    tol = np.array([0.5e3, 0.05e3, 0.05e3]) * 90.0 / (np.array(VEGA_ISP) * G0 * (1 - np.array(VEGA_STRUCTURAL_RATIOS)))
    assert np.all(np.abs(prob.get_val("stage_mass") - [99205.0, 19181.0, 6105.0]) <= tol + 0.5)
    assert prob.get_val("glom", units="kg")[0] == pytest.approx(127245.0, abs=tol.sum() + 1.5)
    # the group's m_1 by hand: T t_b / (Isp g0) / (1 - ε1)
    m1 = 2758e3 * 90.0 / (280.0 * G0) / (1 - VEGA_STRUCTURAL_RATIOS[0])
    assert prob.get_val("stage_mass")[0] == pytest.approx(m1, rel=1e-14)


def test_shaped_totals_and_equal_burn_time():
    """Derivatives of GLOM and the constraints w.r.t. every design variable through the group
    (complex step); Taurus-like equal burn time of stages 2 and 3."""
    stages = [DesignedStage("s1", 278.98, StructuralRatio(0.0913), 5, 2.0e6, 1.5),
              DesignedStage("s2", 286.44, StructuralRatio(0.1404), 5, 5.0e5, 1.3),
              DesignedStage("s3", 292.25, StructuralRatio(0.1346), 3, 1.5e5, 1.3),
              DesignedStage("s4", 288.99, StructuralRatio(0.2851), 0)]
    prob = om.Problem()
    prob.model.add_subsystem("design", VehicleDesignGroup(stages=stages, items={"fairing": 300.0, "payload": 787.0},
                                                          equal_burn_time=["s2", "s3"]), promotes=["*"])
    dvs = []
    rng = np.random.default_rng(5)
    for st, ti, tb in zip(stages, (1.8e6, 4.5e5, 1.4e5, 2.8e4), (76.6, 70.22, 70.0, 90.0)):
        prob.model.add_design_var(f"{st.name}_thrust_initial")
        prob.model.add_design_var(f"{st.name}_burn_time")
        dvs.append((f"{st.name}_thrust_initial", ti))
        dvs.append((f"{st.name}_burn_time", tb))
        if st.n_segments:
            prob.model.add_design_var(f"{st.name}_slopes")
            dvs.append((f"{st.name}_slopes", rng.uniform(-0.01, 0.004, st.n_segments) * st.t_max_design))
    prob.model.add_objective("glom")
    prob.model.add_constraint("burn_time_difference", equals=0.0)
    prob.model.add_constraint("design.thrust_s1.tr_margin", upper=0.0)
    prob.model.add_constraint("design.thrust_s3.knots", upper=1.5e5)
    prob.setup(force_alloc_complex=True)
    for name, val in dvs:
        prob.set_val(name, val)
    prob.run_model()
    assert prob.get_val("burn_time_difference")[0] == pytest.approx(70.0 - 70.22, abs=1e-12)
    mp = sum(prob.get_val(f"design.thrust_{s.name}.propellant_mass")[0] / (1 - s.structure.epsilon) for s in stages)
    assert prob.get_val("glom")[0] == pytest.approx(mp + 300.0 + 787.0, rel=1e-14)
    data = prob.check_totals(method="cs", out_stream=None)
    assert len(data) == 4 * 11  # 4 responses x 11 design variables
    assert_check_totals(data, atol=1e-6, rtol=1e-9)
