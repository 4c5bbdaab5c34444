"""The solved trajectory as plain numpy arrays, per phase (what reports and checks consume)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: timeseries extracted from every phase: name -> (units, description)
TIMESERIES = {
    "time": ("s", "time since lift-off"),
    "r": ("m", "ECI position (3)"),
    "v": ("m/s", "ECI velocity (3)"),
    "m": ("kg", "vehicle mass"),
    "u": (None, "thrust direction, unit vector (3)"),
    "h": ("m", "altitude above the spherical Earth"),
    "v_rel_mag": ("m/s", "Earth-relative speed"),
    "mach": (None, "Mach number"),
    "q": ("Pa", "dynamic pressure"),
    "heat_flux": ("W/m**2", "aerothermal heat flux q v_rel (Eq 4.39)"),
    "axial_accel": ("m/s**2", "axial acceleration (T - D)/m (Eq 4.38)"),
    "alpha": ("rad", "angle of attack (Eqs 4.3-4.4)"),
    "q_alpha": ("Pa*rad", "q times alpha"),
    "thrust": ("N", "thrust"),
    "rho": ("kg/m**3", "air density"),
}


@dataclass
class PhaseSolution:
    name: str
    data: dict  # name -> ndarray, first axis = time nodes

    def __getitem__(self, key):
        return self.data[key]


@dataclass
class TrajectorySolution:
    phases: list[PhaseSolution]
    payload_mass: float
    final_dry_mass: float
    meta: dict = field(default_factory=dict)

    def stacked(self, key: str) -> np.ndarray:
        """A timeseries over the whole flight (phase boundaries appear twice)."""
        return np.concatenate([p[key] for p in self.phases], axis=0)

    def phase_of_node(self) -> np.ndarray:
        return np.concatenate([[p.name] * len(p["time"]) for p in self.phases])


def extract_solution(tp, prob=None) -> TrajectorySolution:
    """Read every phase's timeseries from a solved (or evaluated) TrajectoryProblem."""
    prob = prob or tp.prob
    phases = []
    for name, plan in zip(tp.phase_names, tp.plan.phases):
        base = f"traj.{name}.timeseries"
        data = {}
        for key, (units, _) in TIMESERIES.items():
            path = f"{base}.{key}"
            try:
                val = prob.get_val(path, units=units) if units else prob.get_val(path)
            except KeyError:
                if key == "u":  # coast: the parameter u is not a timeseries; no thrust direction
                    val = np.full((len(data["time"]), 3), np.nan)
                else:
                    raise
            val = np.array(val, dtype=float)
            if val.ndim == 2 and val.shape[1] == 1:
                val = val[:, 0]
            data[key] = val
        phases.append(PhaseSolution(name, data))
    return TrajectorySolution(phases, tp.plan.payload_mass, tp.plan.final_dry_mass)
