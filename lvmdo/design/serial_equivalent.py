"""Serial equivalent of a parallel-staged vehicle and the way back (thesis Sec 5.1.2, Tables 5.1–5.2).

The staging method (Ch. 3) sizes serial stacks, so the decoupled Delta III study first turns the
vehicle of Table 4.2 (9 boosters, core, second stage) and its flight sequence (Table 4.3) into an
equivalent serial vehicle with one stage per flight phase ("4SLV", Table 5.1):

* serial stage k burns what phase k burns: m_p,k = Σ_units ṁ_u × t_k (Eq 5.1 per unit), with the
  phase duration t_k (the last phase: its longest duration, i.e. all fuel burned);
* its Isp is ΣT/(g0 Σṁ), the propellant-weighted Isp of Eq 3.20
  (:func:`lvmdo.staging.parallel.average_isp` for a booster/core pair);
* its structural mass is what drops at the end of the phase (the last phase: the dry mass still
  attached), and ε_k = m_s,k/(m_s,k + m_p,k) (Eq 3.12).

These come from :func:`lvmdo.vehicle.sequence.flight_plan` (one implementation of the sequence
bookkeeping). For Delta III: Isp 287.2 / 289.8 / 301.7 / 467.2 s, ε 0.0955 / 0.0801 / 0.179 /
0.129, t_b 75.2 / 75.2 / 110.6 / 700 s: Table 5.1.

Back to boosters + core (:func:`parallel_from_serial`, Table 5.2 "2SLV"), with the decoupled
approach's constant mass flows (Sec 5.1.1: ṁ fixed, Eqs 5.1–5.2):

* serial burn times t_k = m_p,k / ṁ_k (Table 5.2: 59.5 / 55.6 / 20 / 866 s);
* each unit type's propellant is what its units burn in those phases, Σ_k n_k ṁ_u t_k, shared
  equally among its ``count`` identical units (the thesis's 9 × 13200 kg);
* serial stage k's structural mass is shared among the unit types that drop at its end in
  proportion to their original structure, then equally among the units (9 × 1766 kg);
* a unit's burn time is the burn of its *first* units (the first booster group: 59.5 s; the core
  through phases 1–3: 135 s) and its thrust T = Isp g0 m_p / t_b (Eqs 5.1–5.2), the thesis's
  convention in Table 5.2 (616345 N = 283.3 × g0 × 13200 / 59.5).

The total mass is conserved exactly. The equal-units rule makes the converted vehicle differ
slightly from the serial one phase by phase (the second booster group burns 55.6 s in the serial
vehicle, 59.5 s as a 2SLV unit), as in the thesis. The thesis's own rounding (13200 kg, core
49150 kg = its serial total − 9 × 13200 − 12 kg) is within 0.2 % / 0.6 % of this rule.

:func:`lvmdo.staging.parallel.convert_serial_to_parallel` (one booster group, upper stages
re-sized) does not apply here: Delta III's boosters burn in two groups in two phases.

:func:`serial_study_tables` writes a serial vehicle (the 4SLV, or a staging result for it) as the
``vehicle`` / ``phases`` tables of a trajectory study (SI numbers), so the trajectory of the serial
vehicle can be flown (Figs 5.2–5.3: the 4SLV flies Delta III's trajectory exactly).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lvmdo.constants import G0
from lvmdo.vehicle.sequence import flight_plan, unit_thrust_and_mdot

__all__ = ["SerialStage", "SerialEquivalent", "ConvertedStage", "ParallelDesign", "serial_equivalent",
           "parallel_from_serial", "serial_study_tables"]


@dataclass(frozen=True)
class SerialStage:
    """One stage of the serial equivalent (= one burning flight phase)."""

    phase: str
    isp: float  # s, ΣT/(g0 Σṁ) (Eq 3.20)
    propellant_mass: float  # kg burnt in the phase
    structural_mass: float  # kg dropped at its end (last: dry mass left)
    burn_time: float  # s
    mass_flow: float  # kg/s, Σ n ṁ_u
    thrust: float  # N, Σ n T_u
    burn: dict = field(default_factory=dict)  # stage name -> units burning
    drops: dict = field(default_factory=dict)  # stage name -> units whose structure leaves at the end

    @property
    def structural_ratio(self) -> float:
        return self.structural_mass / (self.structural_mass + self.propellant_mass)  # Eq 3.12


@dataclass(frozen=True)
class SerialEquivalent:
    stages: tuple  # of SerialStage, stage 1 first
    payload_mass: float  # kg
    units: dict  # stage name -> dict(count, propellant_mass, structural_mass, isp, thrust, mass_flow) per unit

    @property
    def isp(self) -> np.ndarray:
        return np.array([s.isp for s in self.stages])

    @property
    def structural_ratio(self) -> np.ndarray:
        return np.array([s.structural_ratio for s in self.stages])

    @property
    def burn_time(self) -> np.ndarray:
        return np.array([s.burn_time for s in self.stages])

    @property
    def mass_flow(self) -> np.ndarray:
        return np.array([s.mass_flow for s in self.stages])

    @property
    def propellant_mass(self) -> np.ndarray:
        return np.array([s.propellant_mass for s in self.stages])

    @property
    def structural_mass(self) -> np.ndarray:
        return np.array([s.structural_mass for s in self.stages])

    @property
    def vehicle_mass(self) -> float:
        """kg, Σ (m_p + m_s) of the serial stages (GLOM without payload)."""
        return float(np.sum(self.propellant_mass + self.structural_mass))


def serial_equivalent(vehicle, phases) -> SerialEquivalent:
    """Serial equivalent (one stage per phase) of a validated study's ``vehicle`` and ``phases``.

    Requires constant-thrust units (no motor thrust tables), no coast phases, no fairing mass, and
    every unit's propellant burnt exactly by the sequence (all fuel burned, as Tables 4.2–4.3).
    """
    if getattr(vehicle, "fairing_mass", 0.0):
        raise ValueError("serial_equivalent: a fairing mass is not supported (it would sit inside a stage's ε)")
    plan = flight_plan(vehicle, phases)
    stages = {s.name: s for s in vehicle.stages}
    units = {}
    for s in vehicle.stages:
        thrust, mdot = unit_thrust_and_mdot(s)
        units[s.name] = dict(count=s.count, propellant_mass=float(s.propellant_mass),
                             structural_mass=float(s.structural_mass), isp=thrust / (G0 * mdot),
                             thrust=float(thrust), mass_flow=float(mdot))
    burnt = {s.name: [0.0] * s.count for s in vehicle.stages}
    out = []
    for k, (ph, pp) in enumerate(zip(phases, plan.phases)):
        if pp.is_coast or pp.table is not None:
            raise ValueError(f"serial_equivalent: phase {ph.name!r} is a coast or burns a thrust table "
                             "(allowed: constant-thrust burns only)")
        t = pp.max_duration
        for name, n in ph.burn.items():
            for i in range(n):
                burnt[name][i] += units[name]["mass_flow"] * t
        if k < len(phases) - 1:
            drops = dict(ph.jettison)
            dropped = pp.drop_mass
            for name, n in ph.jettison.items():
                burnt[name] = burnt[name][n:]
        else:  # everything still attached leaves with the last serial stage
            drops = {name: len(b) for name, b in burnt.items() if b}
            dropped = plan.final_dry_mass
        out.append(SerialStage(phase=ph.name, isp=pp.isp, propellant_mass=pp.mdot * t, structural_mass=dropped,
                               burn_time=t, mass_flow=pp.mdot, thrust=pp.thrust_vac, burn=dict(ph.burn),
                               drops=drops))
    # all fuel burned by the units that were dropped or are left
    total_loaded = sum(s.count * s.propellant_mass for s in stages.values())
    total_burnt = sum(s.propellant_mass for s in out)
    if abs(total_burnt - total_loaded) > 1e-9 * total_loaded:
        raise ValueError(f"serial_equivalent: the phases burn {total_burnt:.3f} kg of {total_loaded:.3f} kg loaded "
                         "(allowed: every unit burns all its propellant)")
    return SerialEquivalent(stages=tuple(out), payload_mass=float(vehicle.payload_mass), units=units)


@dataclass(frozen=True)
class ConvertedStage:
    """One unit type of the converted parallel vehicle (per unit values)."""

    name: str
    count: int
    propellant_mass: float  # kg per unit
    structural_mass: float  # kg per unit
    isp: float  # s
    burn_time: float  # s, burn of the first units
    thrust: float  # N, Isp g0 m_p / t_b (Eqs 5.1-5.2)
    mass_flow: float  # kg/s, the fixed unit mass flow of the serial equivalent


@dataclass(frozen=True)
class ParallelDesign:
    stages: tuple  # of ConvertedStage, in the vehicle's stage order
    serial_burn_time: np.ndarray  # s, t_k = m_p,k / ṁ_k
    payload_mass: float

    @property
    def vehicle_mass(self) -> float:
        """kg, GLOM without the payload (Table 5.2's 209,328 kg)."""
        return float(sum(s.count * (s.propellant_mass + s.structural_mass) for s in self.stages))

    @property
    def glom(self) -> float:
        return self.vehicle_mass + self.payload_mass

    def stage(self, name: str) -> ConvertedStage:
        return next(s for s in self.stages if s.name == name)


def parallel_from_serial(equivalent: SerialEquivalent, propellant_mass, structural_mass=None) -> ParallelDesign:
    """Boosters + core from an optimised serial vehicle (Table 5.2), constant unit mass flows.

    ``propellant_mass`` (N,) kg of the serial stages; ``structural_mass`` (N,) kg defaults to
    ε_k/(1 − ε_k) m_p,k with the equivalent's ε (Eq 3.12).
    """
    stages = equivalent.stages
    mp = np.asarray(propellant_mass, dtype=float)
    if mp.shape != (len(stages),) or np.any(mp <= 0) or not np.all(np.isfinite(mp)):
        raise ValueError(f"parallel_from_serial: propellant_mass needs {len(stages)} finite values > 0 kg")
    eps = equivalent.structural_ratio
    ms = eps / (1.0 - eps) * mp if structural_mass is None else np.asarray(structural_mass, dtype=float)
    t = mp / equivalent.mass_flow  # Eq 5.1 with ṁ fixed
    units = equivalent.units
    prop = {name: 0.0 for name in units}
    struct = {name: 0.0 for name in units}
    for k, st in enumerate(stages):
        for name, n in st.burn.items():
            prop[name] += n * units[name]["mass_flow"] * t[k]
        orig = {name: n * units[name]["structural_mass"] for name, n in st.drops.items()}
        total = sum(orig.values())
        for name, m in orig.items():
            struct[name] += ms[k] * (m / total if total > 0 else 1.0 / len(orig))
    # burn time of each type's first units: the phases they burn in before they are dropped
    first = {name: 0.0 for name in units}
    alive = {name: True for name in units}
    for k, st in enumerate(stages):
        for name, n in st.burn.items():
            if alive[name] and n >= 1:
                first[name] += t[k]
        for name, n in st.drops.items():
            if n >= 1:
                alive[name] = False
    out = []
    for name, u in units.items():
        m_p = prop[name] / u["count"]
        tb = first[name]
        out.append(ConvertedStage(name=name, count=u["count"], propellant_mass=m_p,
                                  structural_mass=struct[name] / u["count"], isp=u["isp"], burn_time=tb,
                                  thrust=u["isp"] * G0 * m_p / tb if tb > 0 else 0.0, mass_flow=u["mass_flow"]))
    return ParallelDesign(stages=tuple(out), serial_burn_time=t, payload_mass=equivalent.payload_mass)


def serial_study_tables(equivalent: SerialEquivalent, propellant_mass=None, structural_mass=None,
                        payload_mass: float | None = None, prefix: str = "serial") -> dict:
    """``{"vehicle": {...}, "phases": [...]}`` of the serial vehicle, to merge over a trajectory study.

    Defaults: the equivalent's own masses and payload. Stage k is ``<prefix><k+1>`` with the
    serial stage's Isp and fixed mass flow (Sec 5.1.1): burn time t_k = m_p,k/ṁ_k (Eq 5.1) and
    thrust ΣT of the phase (Eq 5.2). Phase k keeps its name, burns stage k, lasts t_k and jettisons
    stage k; the last phase has ``duration_bounds = [0, t_k]`` (free final time, as Delta III's) and
    carries its structure to the end.
    """
    st = equivalent.stages
    mp = equivalent.propellant_mass if propellant_mass is None else np.asarray(propellant_mass, dtype=float)
    eps = equivalent.structural_ratio
    ms = (equivalent.structural_mass if propellant_mass is None else eps / (1.0 - eps) * mp) \
        if structural_mass is None else np.asarray(structural_mass, dtype=float)
    stages, phases = [], []
    for k, s in enumerate(st):
        name = f"{prefix}{k + 1}"
        tb = float(mp[k] / s.mass_flow)
        stages.append({"name": name, "propellant_mass": float(mp[k]), "structural_mass": float(ms[k]),
                       "thrust": float(s.thrust), "burn_time": tb})
        ph = {"name": s.phase, "burn": {name: 1}}
        if k < len(st) - 1:
            ph["duration"] = tb
            ph["jettison"] = {name: 1}
        else:
            ph["duration_bounds"] = [0.0, tb]
        phases.append(ph)
    pl = equivalent.payload_mass if payload_mass is None else float(payload_mass)
    return {"vehicle": {"payload_mass": pl, "stages": stages}, "phases": phases}
