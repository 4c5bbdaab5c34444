"""KnotThrustComp: the ODE-side piecewise-linear thrust of a designed motor (Sec 5.2.1, Fig 5.13)."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from lvmdo.design.knot_thrust import KnotThrustComp
from lvmdo.design.thrust_shape import ThrustShapeComp

RNG = np.random.default_rng(7)


def _run(knots, tb, t, t_ign=0.0):
    prob = om.Problem()
    prob.model.add_subsystem("kt", KnotThrustComp(num_nodes=len(t), n_knots=len(knots)), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("knots", knots)
    prob.set_val("burn_time", tb)
    prob.set_val("time", t)
    prob.set_val("ignition_time", t_ign)
    prob.run_model()
    return prob


@pytest.mark.parametrize("nk", [2, 4, 16])
def test_values_are_linear_interpolation(nk):
    """Against numpy's linear interpolation of the knots on t/t_b (clamped outside the burn)."""
    knots = RNG.uniform(1.0e5, 3.0e6, nk)
    tb, t_ign = 96.85, 12.0
    t = np.concatenate([RNG.uniform(t_ign - 5.0, t_ign + tb + 5.0, 40), [t_ign, t_ign + tb]])
    prob = _run(knots, tb, t, t_ign)
    expect = np.interp((t - t_ign) / tb, np.linspace(0.0, 1.0, nk), knots)
    np.testing.assert_allclose(prob.get_val("thrust_vac"), expect, rtol=1e-14)


@pytest.mark.parametrize("nk", [2, 4, 16])
def test_check_partials(nk):
    """Complex step, at nodes inside segments and outside the burn (clamped: zero time derivative)."""
    knots = RNG.uniform(1.0e5, 3.0e6, nk)
    t = np.concatenate([RNG.uniform(0.5, 89.5, 25), [-3.0, 95.0]])
    prob = _run(knots, 90.0, t, 0.3)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-6, rtol=1e-9)


def test_impulse_consistent_with_thrust_shape():
    """∫ T_vac dt of KnotThrustComp over the burn (Gauss-Legendre on each segment: exact for lines)
    equals ThrustShapeComp's impulse for the same T_i, slopes, t_b: the ODE burns the designed m_p."""
    n, tb = 15, 96.85
    slopes = RNG.uniform(-6.0e4, 1.5e4, n)
    shape = om.Problem()
    shape.model.add_subsystem("ts", ThrustShapeComp(n_segments=n, t_max_design=3.5e6), promotes=["*"])
    shape.setup()
    shape.set_val("thrust_initial", 3.0e6)
    shape.set_val("slopes", slopes)
    shape.set_val("burn_time", tb)
    shape.run_model()
    x, w = np.polynomial.legendre.leggauss(2)
    h = tb / n
    t = (np.arange(n)[:, None] * h + 0.5 * h * (1.0 + x[None, :])).ravel()
    wt = np.tile(0.5 * h * w, n)
    prob = _run(shape.get_val("knots"), tb, t)
    assert np.sum(wt * prob.get_val("thrust_vac")) == pytest.approx(shape.get_val("impulse")[0], rel=1e-13)
