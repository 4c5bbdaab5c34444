"""Sweeps for Figs 3.6-3.8 and their PNG writer."""
import subprocess
import sys

import numpy as np

from lvmdo.staging import optimal_staging
from lvmdo.staging.sweeps import glom_vs_delta_v, glom_vs_payload, glom_vs_stages

ISP3, EPS3 = [270.0, 305.0, 305.0], [0.15, 0.14, 0.12]  # Table 3.2 stack, 150 kg mission


def test_glom_vs_stages_decreasing_with_diminishing_returns():
    """Fig 3.6: GLOM falls with N; the N=2 -> 3 drop is large, later drops are small (identical stages)."""
    s = glom_vs_stages(300.0, 0.12, 150.0, 8007.14, max_stages=6)
    assert s.x.tolist() == [1, 2, 3, 4, 5, 6]
    assert not s.feasible[0]  # one stage: ΔV 8007 > 300 g0 ln(1/0.12) = 6238 m/s (hand)
    g = s.glom[1:]
    assert np.all(np.diff(g) < 0)
    drops = -np.diff(g)
    assert np.all(np.diff(drops) < 0)  # diminishing returns
    # first N values of a longer sequence are used
    s2 = glom_vs_stages(ISP3, EPS3, 150.0, 8007.14, max_stages=3)
    assert abs(s2.glom[2] - optimal_staging(ISP3, EPS3, 150.0, 8007.14).glom) < 1e-9


def test_glom_vs_delta_v_exponential_and_infeasible_tail():
    """Fig 3.7: ln GLOM grows with ΔV and convexly (GLOM 'increases exponentially')."""
    dvs = np.linspace(5000.0, 18000.0, 14)  # 1000 m/s steps
    s = glom_vs_delta_v(ISP3, EPS3, 150.0, dvs)
    ok = s.feasible
    # max ΔV = g0 (270 ln(1/0.15) + 305 ln(1/0.14) + 305 ln(1/0.12)) = 17245.65 m/s (hand)
    assert ok[:13].all() and not ok[13]
    assert np.all(np.isinf(s.glom[~ok]))
    lg = np.log(s.glom[ok])
    assert np.all(np.diff(lg) > 0) and np.all(np.diff(lg, 2) > 0)


def test_glom_vs_payload_linear():
    """Fig 3.8: GLOM is proportional to m_pl (Λ_k independent of m_pl, Eq 3.37; Eq 3.46 linear)."""
    s = glom_vs_payload(ISP3, EPS3, [50.0, 150.0, 500.0, 2000.0], 8007.14)
    np.testing.assert_allclose(s.glom / s.x, s.glom[1] / 150.0, rtol=1e-12)
    assert abs(s.glom[1] - 5356.807587) < 1e-5  # Table 3.2 col 2 (5356.81 printed)


def test_plots_write_pngs(tmp_path):
    from lvmdo.staging.plots import write_sweep_plots
    sweeps = [glom_vs_stages(300.0, 0.12, 150.0, 8007.14, 5),
              glom_vs_delta_v(ISP3, EPS3, 150.0, np.linspace(5000, 9000, 9)),
              glom_vs_payload(ISP3, EPS3, [50.0, 500.0], 8007.14)]
    paths = write_sweep_plots(tmp_path / "fig", sweeps)
    assert [p.name for p in paths] == ["glom_vs_stages.png", "glom_vs_delta_v.png", "glom_vs_payload.png"]
    for p in paths:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_physics_modules_do_not_import_matplotlib():
    # (lvmdo.staging.component is left out: openmdao.api itself imports matplotlib.)
    code = ("import sys; import lvmdo.staging, lvmdo.staging.sweeps, lvmdo.staging.budget, "
            "lvmdo.staging.parallel, lvmdo.staging.lagrange; print('matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
