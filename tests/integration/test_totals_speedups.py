"""lvmdo.drivers.totals_speedups: the one-assignment color scatter gives OpenMDAO's Jacobian."""
import numpy as np
import pytest

from lvmdo.drivers import totals_speedups as ts


@pytest.mark.parametrize("study_name", ["delta3_gto", "taurus_sso"])
def test_colored_jacobian_equals_openmdaos_setter(study_name):
    """The colored total Jacobian of a mission at its guess with the fast setter equals, entry for
    entry, the one of OpenMDAO's own column-by-column setter (independent calculation: the same
    solves scattered by OpenMDAO's code)."""
    from openmdao.core import total_jac
    from openmdao.utils.coloring import compute_total_coloring

    from lvmdo.drivers.study_driver import make_study_driver
    from lvmdo.study import default_study_path, load_study
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import apply_guess

    study = load_study(default_study_path().parent / f"{study_name}.toml")
    driver = make_study_driver(study.driver)
    assert ts.install(), "this OpenMDAO's setter is not the one lvmdo knows: update KNOWN_SETTER_SHA256"
    assert total_jac._TotalJacInfo.simul_coloring_jac_setter is ts.fast_simul_coloring_jac_setter
    tp = build_trajectory_problem(study, driver=driver)
    prob = tp.prob
    prob.final_setup()
    apply_guess(study, tp)
    prob.run_model()
    coloring = compute_total_coloring(prob, num_full_jacs=1)
    of, wrt = driver._get_ordered_nl_responses(), list(driver._designvars)

    def jacobian():
        driver._coloring_info.coloring = coloring
        driver._total_jac = None
        return driver._compute_totals(of=of, wrt=wrt, return_format="array", driver_scaling=False).copy()

    fast = jacobian()
    cls = total_jac._TotalJacInfo
    try:
        cls.simul_coloring_jac_setter = ts._ORIGINAL
        plain = jacobian()
    finally:
        cls.simul_coloring_jac_setter = ts.fast_simul_coloring_jac_setter
    assert np.count_nonzero(plain) > 1000
    np.testing.assert_array_equal(fast, plain)
