"""Per-phase thrust, mass flow and mass drops from a vehicle + phase list (thesis Eqs 4.42–4.58).

Each stage entry is ``count`` identical units; a phase burns some units of some stages and may
jettison dry masses at its end. Thrust and mass flow add over burning units; the effective
specific impulse of a phase is ΣT / (g0 Σṁ), so that ṁ = T / (Isp_eff g0) (Eq 4.9) holds.

A stage with a solid-motor thrust table (``motor = ...``) burns in one phase that starts at
its ignition: T_vac(t − t_ignition) from the table, ṁ = T_vac / (Isp g0). The mass dropped at a
jettison is the stage's structural mass plus whatever propellant it did not burn (the
tail-off trimmed by the phase duration, thesis Sec 4.3.2); the payload fairing drops at the
end of the phase that names it (``jettison_fairing``).

Lift-off on a solid motor (Sec 4.3.4: "the lift-off takes place when the thrust equals the
vehicle's weight"): the first phase's clock starts when the sea-level thrust T_vac − p0 A_e
reaches the weight m0 g0 during the ignition rise; the table is shifted by that delay and the
propellant burnt on the pad is not in the lift-off mass. Starting at ignition instead makes
the vehicle sink through the pad for a few tenths of a second, where the angle of attack is
~180° and the α path constraint (Eq 4.81) cannot be met.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from lvmdo.constants import G0, P0_SEA_LEVEL
from lvmdo.propulsion.motor_catalog import stage_table

#: relative disagreement allowed between a given Isp and the one implied by thrust and burn time
ISP_CONSISTENCY = 1e-3


def unit_thrust_and_mdot(stage) -> tuple[float, float]:
    """Vacuum thrust and mass flow of one unit from any two of thrust, Isp, burn time.

    Burn time sets ṁ = m_p / t_b (Eq 4.42); then T = Isp g0 ṁ (Eq 4.43) or, with T given,
    the Isp follows. With thrust and Isp only, ṁ = T / (Isp g0) (Eq 4.9). Both times the stage's
    ``thrust_scale``.
    """
    if stage.burn_time is not None:
        mdot = stage.propellant_mass / stage.burn_time
        thrust = stage.thrust if stage.thrust is not None else stage.isp * G0 * mdot
    else:
        thrust = stage.thrust
        mdot = thrust / (stage.isp * G0)
    k = getattr(stage, "thrust_scale", 1.0)  # a dispersed thrust level: the same Isp, a shorter burn
    return thrust * k, mdot * k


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
    #: solid-motor thrust table (of one unit) and the number of units burning, or None
    table: object = None
    table_units: int = 0
    #: propellant (kg) burnt over the longest duration (all phases)
    burned_max: float = 0.0
    #: s from ignition to lift-off (first phase on a thrust table), already removed from ``table``
    liftoff_delay: float = 0.0
    #: piecewise-linear vacuum thrust of a designed solid stage (total over the burning units),
    #: a :class:`lvmdo.propulsion.thrust_shape.PiecewiseLinearThrust` over the phase (duration =
    #: its burn time), or None; exclusive with ``table``
    thrust_shape: object = None
    #: drag from geometry (a designed vehicle, ``[design] aero = "geometry"``): the phase's body, a
    #: :class:`lvmdo.aero.buildup.BodyGeometry` with its values, or None (C_D table or constant)
    body: object = None

    @property
    def is_coast(self) -> bool:
        return self.thrust_vac == 0.0 and self.table is None and self.thrust_shape is None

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

    #: mass of everything but the payload at lift-off (kg)
    vehicle_mass: float = 0.0

    def mass_bounds(self, payload: float | None = None) -> list[tuple[float, float]]:
        """(initial mass, lowest possible final mass) of each phase, with max durations."""
        m = self.lift_off_mass if payload is None else self.vehicle_mass + payload
        out = []
        for ph in self.phases:
            m_end = m - ph.burned_max
            out.append((m, m_end))
            m = m_end - ph.drop_mass
        return out


def liftoff_delay(table, units: int, exit_area: float, mass: float) -> float:
    """Time from ignition at which units × T_vac − p0 A_e first reaches the weight m g0 (s)."""
    weight = mass * G0

    def excess(t):
        return units * float(table(t)) - P0_SEA_LEVEL * units * exit_area - weight

    if excess(0.0) >= 0:
        return 0.0
    grid = np.linspace(0.0, float(table.t[-1]), 2001)
    for a, b in zip(grid[:-1], grid[1:]):
        if excess(b) >= 0:
            return float(brentq(excess, a, b, xtol=1e-9))
    raise ValueError("the first-phase thrust never exceeds the lift-off weight")


def flight_plan(vehicle, phases) -> FlightPlan:
    """Combine vehicle stages and phase list into per-phase propulsion and mass drops.

    Assumes the inputs passed :func:`lvmdo.study.trajectory_checks.check_trajectory` (names exist, counts fit).
    """
    stages = {s.name: s for s in vehicle.stages}
    # propellant burnt per attached unit (burning and jettisoning take the first attached units)
    units_burned = {s.name: [0.0] * s.count for s in vehicle.stages}
    plans = []
    pad_burn = 0.0
    for k_ph, ph in enumerate(phases):
        thrust = mdot = area = 0.0
        table, units, isp_table = None, 0, 1.0
        lo, hi = (ph.duration, ph.duration) if ph.duration is not None else tuple(ph.duration_bounds[:2])
        burnt = 0.0
        delay = 0.0
        for name, n in ph.burn.items():
            st = stages[name]
            area += n * st.exit_area
            tab = stage_table(st)
            if tab is not None:
                if k_ph == 0:
                    m0 = vehicle.payload_mass + vehicle.fairing_mass + sum(
                        q.count * (q.propellant_mass + q.structural_mass) for q in vehicle.stages)
                    delay = liftoff_delay(tab, n, st.exit_area, m0)
                    if delay > 0:
                        tab = type(tab)(tab.t - delay, tab.thrust_vac, t_cut=tab.t_cut - delay)
                        pad = tab.total_impulse(0.0) / (st.isp * G0)
                        pad_burn += n * pad
                        for i in range(n):
                            units_burned[name][i] += pad
                table, units, isp_table = tab, n, st.isp
                b = (tab.total_impulse(hi) - tab.total_impulse(0.0)) / (st.isp * G0)
            else:
                t1, md1 = unit_thrust_and_mdot(st)
                thrust += n * t1
                mdot += n * md1
                b = md1 * hi
            for i in range(n):
                units_burned[name][i] += b
            burnt += n * b
        if table is not None:
            isp = isp_table
            mdot_mean = burnt / hi
        else:
            isp = thrust / (G0 * mdot) if mdot > 0 else 1.0
            mdot_mean = mdot
        drop = 0.0
        for name, n in ph.jettison.items():
            st = stages[name]
            gone, units_burned[name] = units_burned[name][:n], units_burned[name][n:]
            left = sum(st.propellant_mass - b for b in gone)
            drop += n * st.structural_mass + (left if left > 1e-6 else 0.0)
        if ph.jettison_fairing:
            drop += vehicle.fairing_mass
        plans.append(PhasePlan(ph.name, thrust, mdot_mean, isp, area, ph.duration, (lo, hi), drop, dict(ph.burn),
                               table, units, burnt, delay))
    vehicle_mass = vehicle.fairing_mass - pad_burn + sum(
        s.count * (s.propellant_mass + s.structural_mass) for s in vehicle.stages)
    lift_off = vehicle.payload_mass + vehicle_mass
    dropped = {s.name: 0 for s in vehicle.stages}
    for ph in phases:
        for name, n in ph.jettison.items():
            dropped[name] += n
    final_dry = sum((s.count - dropped[s.name]) * s.structural_mass for s in vehicle.stages)
    if not any(ph.jettison_fairing for ph in phases):
        final_dry += vehicle.fairing_mass
    last_burn = phases[-1].burn if phases else {}
    final_prop = sum(n * stages[name].propellant_mass for name, n in last_burn.items())
    return FlightPlan(lift_off, vehicle.payload_mass, plans, final_dry, final_prop, vehicle_mass)
