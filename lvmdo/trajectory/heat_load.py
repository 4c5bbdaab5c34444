"""Total aerodynamic heat load, thesis Eq 4.40: Q = ∫ q̇ dt ≤ Q_max over the phases with aero.

q̇ is the ODE's ``heat_flux`` = q v_rel (Eq 4.39). Outside the atmosphere (``aero = false``
phases) the model has no drag and q̇ is taken as zero, so only aero phases are summed.

The integral is the Radau (Legendre–Gauss–Radau) quadrature of each segment, the one the
collocation itself implies: on a segment [t_b, t_e] with LGR nodes τ_i and weights w_i on
[-1, 1) (the segment's end node carries weight 0),

    Q_seg = (t_e − t_b)/2 · Σ_i w_i q̇(τ_i),

which is exactly the final value a Dymos state with rate ``heat_flux`` would reach (Radau
collocation is equivalent to its integral form with these weights), without adding a state and
its defects to the NLP. An n-point LGR rule is exact for polynomials of degree 2n − 2 on a
segment; a trapezoid over the same nodes is only second order.

The component reads each phase's grid at ``setup``, so a Dymos grid refinement (which changes
the transcription and sets the problem up again) re-sizes its inputs.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om


def grid_of(obj):
    """The Dymos GridData of a phase (read from its transcription) or a GridData itself."""
    if hasattr(obj, "node_weight"):
        return obj
    return obj.options["transcription"].grid_data


def radau_heat_load(time, heat_flux, grid) -> float:
    """Σ over segments of (t_e − t_b)/2 · Σ w_i q̇_i (J/m² for s and W/m²) at a phase's nodes."""
    t = np.asarray(time).ravel()  # no float cast: the component is complex-step safe
    qd = np.asarray(heat_flux).ravel()
    w = grid.node_weight
    total = 0.0
    for b, e in grid.segment_indices:
        total = total + 0.5 * (t[e - 1] - t[b]) * np.dot(w[b:e], qd[b:e])
    return total


class HeatLoadComp(om.ExplicitComponent):
    """Inputs ``time_<phase>`` (s) and ``heat_flux_<phase>`` (W/m²) at every timeseries node of
    each phase in ``grids``; outputs ``Q_<phase>`` and their sum ``Q`` (J/m²), Eq 4.40."""

    def initialize(self):
        self.options.declare("grids", types=dict, recordable=False,
                             desc="phase name -> Dymos phase (its transcription's grid is read at "
                                  "setup) or GridData")

    def setup(self):
        self._grids = {name: grid_of(obj) for name, obj in self.options["grids"].items()}
        self.add_output("Q", val=0.0, units="J/m**2", desc="total aerodynamic heat load (Eq 4.40)")
        for name, grid in self._grids.items():
            nn = grid.num_nodes
            self.add_input(f"time_{name}", val=np.zeros(nn), units="s")
            self.add_input(f"heat_flux_{name}", val=np.zeros(nn), units="W/m**2")
            self.add_output(f"Q_{name}", val=0.0, units="J/m**2", desc=f"heat load of phase {name}")
            q_cols = np.flatnonzero(grid.node_weight != 0.0)
            t_cols = np.unique(np.column_stack([grid.segment_indices[:, 0], grid.segment_indices[:, 1] - 1]))
            for out in ("Q", f"Q_{name}"):
                self.declare_partials(out, f"heat_flux_{name}", rows=np.zeros_like(q_cols), cols=q_cols)
                self.declare_partials(out, f"time_{name}", rows=np.zeros_like(t_cols), cols=t_cols)

    def compute(self, inputs, outputs):
        total = 0.0
        for name, grid in self._grids.items():
            q = radau_heat_load(inputs[f"time_{name}"], inputs[f"heat_flux_{name}"], grid)
            outputs[f"Q_{name}"] = q
            total += q
        outputs["Q"] = total

    def compute_partials(self, inputs, partials):
        for name, grid in self._grids.items():
            t, qd = inputs[f"time_{name}"], inputs[f"heat_flux_{name}"]
            w = grid.node_weight
            d_q = np.zeros(grid.num_nodes)  # dQ/dq̇_i = w_i (t_e − t_b)/2
            d_t = np.zeros(grid.num_nodes)  # dQ/dt_e = +S/2, dQ/dt_b = −S/2 with S = Σ w q̇
            for b, e in grid.segment_indices:
                d_q[b:e] = 0.5 * (t[e - 1] - t[b]) * w[b:e]
                s = np.dot(w[b:e], qd[b:e])
                d_t[e - 1] += 0.5 * s
                d_t[b] -= 0.5 * s
            q_cols = np.flatnonzero(w != 0.0)
            t_cols = np.unique(np.column_stack([grid.segment_indices[:, 0], grid.segment_indices[:, 1] - 1]))
            for out in ("Q", f"Q_{name}"):
                partials[out, f"heat_flux_{name}"] = d_q[q_cols]
                partials[out, f"time_{name}"] = d_t[t_cols]


def aero_phases(study, names) -> list[str]:
    """The phases whose heat flux counts (``phases[k].aero``)."""
    return [n for n, spec in zip(names, study.phases) if spec.aero]


def add_heat_load(model, study, traj, names, limit=None):
    """Add ``heat_load`` (HeatLoadComp over the aero phases of ``traj``) and, with a limit
    (default ``study.vehicle.heat_load_max``), the constraint Q ≤ Q_max scaled by Q_max.

    Returns the phases summed (none: nothing added, Q ≡ 0 trivially meets any limit).
    """
    summed = aero_phases(study, names)
    if not summed:
        return summed
    grids = {n: traj.phases._get_subsystem(n) for n in summed}
    model.add_subsystem("heat_load", HeatLoadComp(grids=grids))
    for n in summed:
        model.connect(f"traj.{n}.timeseries.time", f"heat_load.time_{n}")
        model.connect(f"traj.{n}.timeseries.heat_flux", f"heat_load.heat_flux_{n}")
    limit = study.vehicle.heat_load_max if limit is None else limit
    if limit is not None:
        model.add_constraint("heat_load.Q", upper=limit, ref=limit, units="J/m**2")
    return summed


def heat_load_summary(study, tp, solution) -> dict:
    """Q (J/m²) of the solved trajectory, total and per aero phase, with the limit if any."""
    phases = {}
    for p in solution.phases:
        if p.name in aero_phases(study, tp.phase_names):
            phases[p.name] = float(radau_heat_load(p["time"], p["heat_flux"], grid_of(tp.phase(p.name))))
    return {"Q": float(sum(phases.values())), "phases": phases, "limit": study.vehicle.heat_load_max,
            "unit": "J/m**2"}
