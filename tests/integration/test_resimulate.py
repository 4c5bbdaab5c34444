"""The re-simulation (lvmdo.post.resimulate) integrates each control segment separately with the
segment's control polynomial in power form: it must land where an independent integration of the
same controls lands — one DOP853 pass per phase across the segments at rtol 1e-12, the controls
from scipy's BarycentricInterpolator through each segment's nodes."""
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import BarycentricInterpolator

from lvmdo.catalog import read_study_dict
from lvmdo.study.loader import apply_overrides, validate_study

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def guessed():
    """Delta III with the guided-ascent guess as its (unsolved) trajectory: controls, times, masses."""
    from lvmdo.post.solution import extract_solution
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import apply_guess

    st = validate_study(apply_overrides(read_study_dict(ROOT / "studies" / "delta3_gto.toml"), []))
    tp = build_trajectory_problem(st)
    apply_guess(st, tp)
    tp.prob.run_model()
    return st, tp, extract_solution(tp)


def test_segment_controls_equal_barycentric_interpolation(guessed):
    """SegmentControls (power series per segment, Horner) is the Lagrange polynomial through each
    segment's nodes, normalised: within 1e-13 of scipy's barycentric form at 400 times per phase."""
    from lvmdo.post.resimulate import SegmentControls

    st, tp, sol = guessed
    for name, ph in zip(tp.phase_names, sol.phases):
        t, u = ph["time"], ph["u"]
        seg = tp.phase(name).options["transcription"].grid_data.segment_indices
        ctrl = SegmentControls(t, u, seg)
        for tt in np.linspace(t[0], t[-1], 400):
            k = min(max(int(np.searchsorted(t[seg[:, 0]], tt, side="right")) - 1, 0), len(seg) - 1)
            i0, i1 = seg[k]
            ref = BarycentricInterpolator(t[i0:i1], u[i0:i1], axis=0)(tt)
            np.testing.assert_allclose(ctrl(tt), ref / np.linalg.norm(ref), rtol=0, atol=1e-13)


def test_resimulation_equals_one_pass_integration(guessed):
    """Final state of the chained re-simulation (rtol 1e-10, one integration per control segment)
    against one pass per phase at rtol 1e-12 (measured: 1.0e-3 m, 1.1e-6 m/s, 6e-10 kg apart)."""
    from lvmdo.post.resimulate import resimulate
    from lvmdo.trajectory.dynamics import phase_forces, state_derivative

    st, tp, sol = guessed
    out = resimulate(st, tp, sol)
    assert out["success"]
    y = np.concatenate([tp.r0, tp.v0, [float(sol.phases[0]["m"][0])]])
    for name, plan, forces, ph in zip(tp.phase_names, tp.plan.phases, phase_forces(st, tp), sol.phases):
        t, u = ph["time"], ph["u"]
        seg = tp.phase(name).options["transcription"].grid_data.segment_indices
        interp = [BarycentricInterpolator(t[i0:i1], u[i0:i1], axis=0) for i0, i1 in seg]
        starts = t[seg[:, 0]]

        def rhs(tt, yy, t0=t[0], forces=forces, interp=interp, starts=starts):
            k = min(max(int(np.searchsorted(starts, tt, side="right")) - 1, 0), len(interp) - 1)
            uu = interp[k](tt)
            rd, vd, md = state_derivative(yy[:3], yy[3:6], yy[6], uu / np.linalg.norm(uu), forces, t_phase=tt - t0)
            return np.concatenate([rd, vd, [md]])

        y = solve_ivp(rhs, (t[0], t[-1]), y, method="DOP853", rtol=1e-12, atol=1e-9).y[:, -1].copy()
        y[6] -= plan.drop_mass
    y[6] += tp.plan.phases[-1].drop_mass
    fs = out["final_state"]
    assert np.linalg.norm(np.array(fs["r"]) - y[:3]) < 0.05  # m
    assert np.linalg.norm(np.array(fs["v"]) - y[3:6]) < 1e-4  # m/s
    assert fs["m"] == pytest.approx(y[6], abs=1e-6)  # kg
