"""Re-integrate the optimal controls explicitly, phase to phase, and measure the final-orbit error.

The controls of each Radau segment are the Lagrange polynomial through the segment's nodes
(what the collocation used); the states are integrated by scipy's DOP853 from the launch
state through every phase, with the mass drops between phases, one integration per control
segment (the control's rate jumps at the segment boundaries: integrated across them, DOP853
rejected about half of its steps there). The difference between this
trajectory's final orbit and the collocation's tells how well the discretised solution
satisfies the equations of motion (Eqs 4.1, 4.2, 4.9).
"""
from __future__ import annotations

import bisect
import math

import numpy as np
from scipy.integrate import solve_ivp

from lvmdo.orbits.elements import rv_to_elements
from lvmdo.trajectory.dynamics import phase_forces, state_derivative


class SegmentControls:
    """u(t) of a phase for the integrator: on each Radau segment the Lagrange polynomial through the
    segment's nodes (what the collocation used), normalised to |u| = 1. The polynomial is
    precomputed once per segment as its power series in the local time s = (t − t_mid) / (Δt / 2)
    ∈ [−1, 1] (the Vandermonde solve of the 3-4 nodes of a segment) and evaluated by Horner's
    rule, a few µs per call where an interpolator object costs ~50."""

    def __init__(self, t, u, segment_indices):
        self.starts, self.mid, self.half, self.coef = [], [], [], []
        for i0, i1 in segment_indices:
            ts, us = np.asarray(t[i0:i1], float), np.asarray(u[i0:i1], float)
            mid, half = 0.5 * (ts[0] + ts[-1]), 0.5 * (ts[-1] - ts[0])
            half = half if half > 0 else 1.0
            self.starts.append(float(ts[0]))
            self.mid.append(mid)
            self.half.append(half)
            self.coef.append(np.linalg.solve(np.vander((ts - mid) / half), us))  # highest power first

    def __call__(self, t):
        k = min(max(bisect.bisect_right(self.starts, t) - 1, 0), len(self.starts) - 1)
        s = (t - self.mid[k]) / self.half[k]
        c = self.coef[k]
        u = c[0]
        for row in c[1:]:
            u = u * s + row
        n = math.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
        return u / n if n > 0 else u


def fly(study, tp, solution, m0: float, rtol=1e-10, atol=1e-8) -> dict:
    """Integrate ``solution``'s controls (each phase's u on its Radau segments, over its times)
    explicitly through the model of the built problem ``tp`` from the launch state and lift-off
    mass ``m0``, with the drops between phases: ``{"success", "histories": [(phase, t, y, u(t),
    PhaseForces)], "final": y}`` or ``{"success": False, "message"}``. The re-simulation flies a problem's own
    solution; a dispersion flies the nominal's through a dispersed model (open loop)."""
    y = np.concatenate([tp.r0, tp.v0, [float(m0)]])
    histories = []
    all_forces = phase_forces(study, tp)
    for name, plan, forces, ph_sol in zip(tp.phase_names, tp.plan.phases, all_forces, solution.phases):
        t = ph_sol["time"]
        if plan.is_coast:
            u_of = lambda tt: np.array([1.0, 0.0, 0.0])  # noqa: E731  (no thrust: direction irrelevant)
        else:
            u_of = SegmentControls(t, ph_sol["u"], tp.phase(name).options["transcription"].grid_data.segment_indices)

        def rhs(tt, yy, t0=t[0], forces=forces, u_of=u_of):
            rd, vd, md = state_derivative(yy[:3], yy[3:6], yy[6], u_of(tt), forces, t_phase=tt - t0)
            return np.concatenate([rd, vd, [md]])

        # one integration per control segment: the control's rate jumps at the segment boundaries,
        # where an integration across them rejects steps (about half of DOP853's right-hand sides)
        breaks = [t[0]] + ([b for b in u_of.starts[1:] if t[0] < b < t[-1]] if not plan.is_coast else []) + [t[-1]]
        ts, ys, step = [t[:1]], [y[None]], None
        for a, b in zip(breaks[:-1], breaks[1:]):
            sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=rtol, atol=atol, dense_output=False,
                            first_step=None if step is None else min(step, b - a))
            if not sol.success:
                return {"success": False, "message": f"phase {name}: {sol.message}"}
            ts.append(sol.t[1:]), ys.append(sol.y.T[1:])
            y = sol.y[:, -1].copy()
            step = sol.t[-1] - sol.t[-2] if len(sol.t) > 2 else None
        histories.append((name, np.concatenate(ts), np.concatenate(ys), u_of, forces))
        y = y.copy()
        y[6] -= plan.drop_mass
    y[6] += tp.plan.phases[-1].drop_mass  # no drop after the last phase
    return {"success": True, "histories": histories, "final": y}


def resimulate(study, tp, solution, rtol=1e-10, atol=1e-8) -> dict:
    """Chained explicit integration of the solved controls; returns errors and the final state."""
    # lift-off mass of the solution (the payload may be a design variable)
    flown = fly(study, tp, solution, float(solution.phases[0]["m"][0]), rtol, atol)
    if not flown["success"]:
        return flown
    y = flown["final"]
    histories = [h[:3] for h in flown["histories"]]
    last = solution.phases[-1]
    r_col, v_col, m_col = last["r"][-1], last["v"][-1], last["m"][-1]
    r_sim, v_sim, m_sim = y[:3], y[3:6], y[6]
    el_col, el_sim = rv_to_elements(r_col, v_col), rv_to_elements(r_sim, v_sim)
    return {
        "success": True,
        "method": "scipy DOP853, rtol 1e-10, one integration per control segment, chained through all phases",
        "position_error": float(np.linalg.norm(r_sim - r_col)),
        "velocity_error": float(np.linalg.norm(v_sim - v_col)),
        "mass_error": float(m_sim - m_col),
        "a_error": float(el_sim.a - el_col.a),
        "e_error": float(el_sim.e - el_col.e),
        "inc_error_deg": float(np.degrees(el_sim.inc - el_col.inc)),
        "raan_error_deg": float(np.degrees(_wrap_pi(el_sim.raan - el_col.raan))),
        "argp_error_deg": float(np.degrees(_wrap_pi(el_sim.argp - el_col.argp))),
        "final_state": {"r": r_sim.tolist(), "v": v_sim.tolist(), "m": float(m_sim)},
        "histories": histories,
    }


def _wrap_pi(x):
    return float((x + np.pi) % (2 * np.pi) - np.pi)
