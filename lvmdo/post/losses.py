"""Velocity losses of a solved ascent, per phase: drag ∫ |D|/m dt and, in the burns, gravity
∫ −g·v̂ dt (m/s; in a coast the speed traded for height is not a loss of the propulsion),
the two losses of the ΔV budget (thesis Sec 3.1.4, Fig 3.3) read off the optimal trajectory
instead of the budget's fits.

The forces are the phase's own ODE (:func:`lvmdo.ode.fused.evaluate` of
:func:`lvmdo.trajectory.dynamics.phase_forces`: its C_D table, or its body's drag build-up with
the optimal geometry) at the solution's nodes; the integrals are trapezoids over the nodes (the
Radau nodes of each segment, a segment boundary twice with zero width).
"""
from __future__ import annotations

import numpy as np

from lvmdo.ode.fused import evaluate
from lvmdo.trajectory.dynamics import phase_forces


def phase_losses(study, tp, solution) -> list[dict]:
    """Per phase: name, drag_loss, gravity_loss (m/s) and the largest drag (N) and C_D there."""
    out = []
    for forces, ph, plan in zip(phase_forces(study, tp), solution.phases, tp.plan.phases):
        t, r, v, m = ph["time"], ph["r"], ph["v"], ph["m"]
        n = len(t)
        vhat = v / np.linalg.norm(v, axis=1, keepdims=True)
        u = ph["u"]
        u = np.where(np.isfinite(u), u, vhat)  # a coast's thrust direction: any unit vector
        x = {"r": r, "v": v, "u": u, "m": m, "t_phase": t - t[0], **forces.node_inputs(n)}
        q = evaluate(forces.model, x, jac=False, floor_thrust=True)
        g = q["g"].val
        gravity = 0.0 if plan.is_coast else float(np.trapezoid(-np.sum(g * vhat, axis=1), t))
        row = {"name": ph.name, "gravity_loss": gravity,
               "drag_loss": 0.0, "drag_max": 0.0, "cd_at_drag_max": None}
        if forces.model.aero:
            drag = q["drag_mag"].val[:, 0]
            k = int(np.argmax(drag))
            row.update(drag_loss=float(np.trapezoid(drag / m, t)), drag_max=float(drag[k]),
                       cd_at_drag_max=float(q["cd"].val[k, 0]) if "cd" in q else None)
        out.append(row)
    return out
