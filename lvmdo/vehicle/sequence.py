"""Per-phase thrust, mass flow and mass drops from a vehicle + phase list (thesis Eqs 4.42–4.58).

Each stage entry is ``count`` identical units; a phase burns some units of some stages and may
jettison dry masses at its end. Thrust and mass flow add over burning units; the effective
specific impulse of a phase is ΣT / (g0 Σṁ), so that ṁ = T / (Isp_eff g0) (Eq 4.9) holds.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from lvmdo.constants import G0


#: relative disagreement allowed between a given Isp and the one implied by thrust and burn time
ISP_CONSISTENCY = 1e-3


def unit_thrust_and_mdot(stage) -> tuple[float, float]:
    """Vacuum thrust and mass flow of one unit from any two of thrust, Isp, burn time.

    Burn time sets ṁ = m_p / t_b (Eq 4.42); then T = Isp g0 ṁ (Eq 4.43) or, with T given,
    the Isp follows. With thrust and Isp only, ṁ = T / (Isp g0) (Eq 4.9).
    """
    if stage.burn_time is not None:
        mdot = stage.propellant_mass / stage.burn_time
        thrust = stage.thrust if stage.thrust is not None else stage.isp * G0 * mdot
    else:
        thrust = stage.thrust
        mdot = thrust / (stage.isp * G0)
    return thrust, mdot


@dataclass(frozen=True)
class PhasePlan:
    name: str
    thrust_vac: float  # N, sum over burning units
    mdot: float  # kg/s, sum over burning units (positive)
    isp: float  # s, effective
    exit_area: float  # m**2, sum over burning units
    duration: float | None  # s, fixed duration or None
    duration_bounds: tuple[float, float]  # s
    drop_mass: float  # kg jettisoned at the phase end
    burn: dict = field(default_factory=dict)

    @property
    def is_coast(self) -> bool:
        return self.thrust_vac == 0.0

    @property
    def max_duration(self) -> float:
        return self.duration if self.duration is not None else self.duration_bounds[1]


@dataclass(frozen=True)
class FlightPlan:
    lift_off_mass: float
    payload_mass: float
    phases: list[PhasePlan]
    #: dry mass still attached at the end of the flight, payload excluded (kg)
    final_dry_mass: float
    #: propellant loaded in the stages that burn in the last phase (kg)
    final_stage_propellant: float

    def mass_bounds(self) -> list[tuple[float, float]]:
        """(initial mass, lowest possible final mass) of each phase, with max durations."""
        out, m = [], self.lift_off_mass
        for ph in self.phases:
            m_end = m - ph.mdot * ph.max_duration
            out.append((m, m_end))
            m = m_end - ph.drop_mass
        return out


def flight_plan(vehicle, phases) -> FlightPlan:
    """Combine vehicle stages and phase list into per-phase propulsion and mass drops.

    Assumes the inputs passed :func:`lvmdo.study.checks.check_trajectory` (names exist, counts fit).
    """
    stages = {s.name: s for s in vehicle.stages}
    plans = []
    for ph in phases:
        thrust = mdot = area = 0.0
        for name, n in ph.burn.items():
            t1, md1 = unit_thrust_and_mdot(stages[name])
            thrust += n * t1
            mdot += n * md1
            area += n * stages[name].exit_area
        isp = thrust / (G0 * mdot) if mdot > 0 else 1.0
        drop = sum(n * stages[name].structural_mass for name, n in ph.jettison.items())
        lo, hi = (ph.duration, ph.duration) if ph.duration is not None else tuple(ph.duration_bounds[:2])
        plans.append(PhasePlan(ph.name, thrust, mdot, isp, area, ph.duration, (lo, hi), drop, dict(ph.burn)))
    lift_off = vehicle.payload_mass + sum(s.count * (s.propellant_mass + s.structural_mass) for s in vehicle.stages)
    dropped = {s.name: 0 for s in vehicle.stages}
    for ph in phases:
        for name, n in ph.jettison.items():
            dropped[name] += n
    final_dry = sum((s.count - dropped[s.name]) * s.structural_mass for s in vehicle.stages)
    last_burn = phases[-1].burn if phases else {}
    final_prop = sum(n * stages[name].propellant_mass for name, n in last_burn.items())
    return FlightPlan(lift_off, vehicle.payload_mass, plans, final_dry, final_prop)
