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

Back to boosters + core (:func:`parallel_from_serial`, Table 5.2 "2SLV"). Every unit keeps its
type's fixed mass flow ṁ_u (Sec 5.1.1) and burns all its propellant, so each unit is consistent:
t_b = m_p/ṁ_u (Eq 5.1), T = Isp g0 ṁ_u (Eq 5.2). The serial optimum gives t_k = m_p,k/ṁ_k
(Table 5.2: 59.5 / 55.6 / 20 / 866 s); a unit burning in phases K burns ṁ_u Σ_K t_k in it, and the
structural mass m_s,k of serial stage k is shared among the units dropping at its end in
proportion to their original structure. Two variants, total mass conserved exactly by both:

* ``"identical_units"`` — **the 2SLV** (the thesis's 9 identical boosters): a type's ``count``
  units are identical, each with the mean propellant (the type's total conserved) and structure
  of its units. Identical units at a fixed ṁ burn one t_B, so the ground-lit and air-lit booster
  phases both last t1' = t2' = t_B = (6 t1 + 3 t2)/9, the core's remainder is t3' = t_C − 2 t_B
  (t_C = m_p,C/ṁ_C = t1 + t2 + t3) and the upper stage lasts t4' = t4: on Table 5.2's optimum
  t_B = 58.23 s (not 59.5 / 55.6 s), t3' = 18.57 s, and the phases burn −2254 / +2733 / −479 / 0 kg
  of propellant against the serial vehicle (structure dropped −238 / +238 kg), 9.1 m/s less
  ideal ΔV (11163.7 against 11172.7 m/s). Units 9 × 13170 kg (1765.7 kg dry, 628.5 kN, 58.23 s),
  core 49429 kg (135.0 s): the thesis's 9 × 13200 / 49150 kg are within 0.23 % / 0.57 %; its
  "616345 N, 59.5 s" (= 283.3 g0 13200 / 59.5) imply ṁ = 221.8 kg/s, not the fixed 226.2 kg/s.
* ``"per_group"`` — exact: one unit type per booster group (``booster_boost6``: 6 × 13466 kg,
  59.53 s; ``booster_boost3``: 3 × 12579 kg, 55.61 s), the phases last t_k and the flight plan
  (thrust, ṁ, durations, drops per phase) is the serial vehicle's, so it flies the loop's optimum.

:func:`parallel_study_tables` / :func:`parallel_trajectory_study` write a converted vehicle as a
trajectory study, so the decoupled design flies its 2SLV (:func:`lvmdo.approaches.decoupled_design.fly_parallel`).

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
from lvmdo.staging.parallel import evaluate_serial
from lvmdo.study.schema import StageSpec
from lvmdo.vehicle.sequence import flight_plan, unit_thrust_and_mdot

__all__ = ["SerialStage", "SerialEquivalent", "ConvertedStage", "ParallelDesign", "VARIANTS", "serial_equivalent",
           "parallel_from_serial", "serial_study_tables", "parallel_study_tables", "parallel_trajectory_study"]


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
    #: the parallel vehicle's own stage and phase specs (the converted vehicle keeps their other settings)
    vehicle_stages: tuple = field(default=(), repr=False, compare=False)
    phases: tuple = field(default=(), repr=False, compare=False)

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
    return SerialEquivalent(stages=tuple(out), payload_mass=float(vehicle.payload_mass), units=units,
                            vehicle_stages=tuple(vehicle.stages), phases=tuple(phases))


@dataclass(frozen=True)
class ConvertedStage:
    """One unit type of the converted parallel vehicle (per unit values, SI)."""

    name: str
    count: int
    propellant_mass: float  # kg per unit
    structural_mass: float  # kg per unit
    isp: float  # s
    burn_time: float  # s, m_p / ṁ (Eq 5.1)
    thrust: float  # N, Isp g0 ṁ (Eq 5.2)
    mass_flow: float  # kg/s, the fixed unit mass flow of the serial equivalent (Sec 5.1.1)
    source: str = ""  # the original vehicle's stage the units are of (== name unless split by group)


@dataclass(frozen=True)
class ParallelDesign:
    """A converted parallel vehicle and its flight phases, beside the serial vehicle it comes from.

    Arrays are per flight phase: ``phase_duration`` (s; the last phase: its longest duration),
    ``phase_propellant`` = ṁ_k × duration (kg), ``phase_drop`` (kg of structure leaving at the end;
    the last: the dry mass left), and the serial vehicle's ``serial_burn_time`` t_k = m_p,k/ṁ_k,
    ``serial_propellant`` m_p,k and ``serial_drop`` m_s,k."""

    variant: str  # "identical_units" (the 2SLV) or "per_group" (one unit type per booster group)
    stages: tuple  # of ConvertedStage, in the vehicle's stage order
    phase_names: tuple
    phase_duration: np.ndarray
    phase_propellant: np.ndarray
    phase_drop: np.ndarray
    phase_isp: np.ndarray  # s, the phase's ΣT/(g0 Σṁ) (Eq 3.20), the serial stage's Isp
    serial_burn_time: np.ndarray
    serial_propellant: np.ndarray
    serial_drop: np.ndarray
    payload_mass: float
    #: per phase {stage name: units} burning / jettisoned (the last phase's structure is not jettisoned)
    burn: tuple = ()
    jettison: tuple = ()

    @property
    def vehicle_mass(self) -> float:
        """kg, GLOM without the payload (Table 5.2's 209,328 kg)."""
        return float(sum(s.count * (s.propellant_mass + s.structural_mass) for s in self.stages))

    @property
    def glom(self) -> float:
        return self.vehicle_mass + self.payload_mass

    @property
    def delta_propellant(self) -> np.ndarray:
        """kg per phase, converted − serial: what the conversion moves between the phases."""
        return self.phase_propellant - self.serial_propellant

    @property
    def delta_drop(self) -> np.ndarray:
        return self.phase_drop - self.serial_drop

    @property
    def delta_v_ideal(self) -> float:
        """m/s, Σ ideal ΔV of the phases (rocket equation, Eq 3.4) with this vehicle's phase masses."""
        return float(evaluate_serial(self.phase_isp, self.phase_drop, self.phase_propellant, self.payload_mass).delta_v)

    @property
    def serial_delta_v_ideal(self) -> float:
        return float(evaluate_serial(self.phase_isp, self.serial_drop, self.serial_propellant, self.payload_mass).delta_v)

    def stage(self, name: str) -> ConvertedStage:
        return next(s for s in self.stages if s.name == name)


VARIANTS = ("identical_units", "per_group")


def parallel_from_serial(equivalent: SerialEquivalent, propellant_mass, structural_mass=None,
                         variant: str = "identical_units", payload_mass: float | None = None) -> ParallelDesign:
    """Boosters + core from an optimised serial vehicle (Table 5.2), constant unit mass flows.

    ``propellant_mass`` (N,) kg of the serial stages; ``structural_mass`` (N,) kg defaults to
    ε_k/(1 − ε_k) m_p,k with the equivalent's ε (Eq 3.12); ``payload_mass`` defaults to the
    equivalent's. Every unit keeps its type's fixed ṁ (Sec 5.1.1), burns t_b = m_p/ṁ (Eq 5.1) at
    T = Isp g0 ṁ (Eq 5.2), and all its propellant. ``variant`` (module docstring):

    * ``"identical_units"`` (the 2SLV): the ``count`` units of a type are identical, each with the
      mean of what its units burn in the serial vehicle; the phase durations follow from the units
      (:func:`_unit_durations`). Raises ValueError if identical units cannot fly the sequence.
    * ``"per_group"``: a type whose units burn in different phases is split into one type per group
      (``<name>_<ignition phase>``); the phases last t_k, the flight plan is the serial vehicle's.
    """
    if variant not in VARIANTS:
        raise ValueError(f"parallel_from_serial: variant {variant!r} (allowed: {', '.join(VARIANTS)})")
    stages = equivalent.stages
    mp = np.asarray(propellant_mass, dtype=float)
    if mp.shape != (len(stages),) or np.any(mp <= 0) or not np.all(np.isfinite(mp)):
        raise ValueError(f"parallel_from_serial: propellant_mass needs {len(stages)} finite values > 0 kg")
    eps = equivalent.structural_ratio
    ms = eps / (1.0 - eps) * mp if structural_mass is None else np.asarray(structural_mass, dtype=float)
    t = mp / equivalent.mass_flow  # Eq 5.1 with ṁ fixed
    units = equivalent.units
    groups = _unit_groups(equivalent)
    # per unit of each group: serial burn time and its share of the structure dropped with it (in
    # proportion to the original unit structures)
    for g in groups:
        g["tau"] = float(sum(t[k] for k in g["phases"]))
        dropped = sum(h["count"] * units[h["type"]]["structural_mass"] for h in groups if h["drop"] == g["drop"])
        s_u = units[g["type"]]["structural_mass"]
        g["m_s"] = float(ms[g["drop"]] * (s_u / dropped if dropped > 0 else
                                          1.0 / sum(h["count"] for h in groups if h["drop"] == g["drop"])))
    out, burn, jettison = [], [], []
    if variant == "per_group":
        multi = {name: sum(g["type"] == name for g in groups) > 1 for name in units}
        for g in groups:
            u = units[g["type"]]
            g["name"] = f"{g['type']}_{stages[g['phases'][0]].phase}" if multi[g["type"]] else g["type"]
            m_p = u["mass_flow"] * g["tau"]
            out.append(ConvertedStage(g["name"], g["count"], m_p, g["m_s"], u["isp"], g["tau"],
                                      u["isp"] * G0 * u["mass_flow"], u["mass_flow"], g["type"]))
        for k in range(len(stages)):
            burn.append({g["name"]: g["count"] for g in groups if k in g["phases"]})
            jettison.append({g["name"]: g["count"] for g in groups if g["drop"] == k and k < len(stages) - 1})
        durations = t.copy()
    else:
        for name, u in units.items():
            mine = [g for g in groups if g["type"] == name]
            n = sum(g["count"] for g in mine)
            m_p = u["mass_flow"] * sum(g["count"] * g["tau"] for g in mine) / n  # the type's propellant conserved
            m_s = sum(g["count"] * g["m_s"] for g in mine) / n
            out.append(ConvertedStage(name, u["count"], m_p, m_s, u["isp"], m_p / u["mass_flow"],
                                      u["isp"] * G0 * u["mass_flow"], u["mass_flow"], name))
        burn = [dict(s.burn) for s in stages]
        jettison = [dict(s.drops) if k < len(stages) - 1 else {} for k, s in enumerate(stages)]
        durations = _unit_durations(equivalent, groups, {s.name: s.burn_time for s in out})
    by_name = {s.name: s for s in out}
    drop = np.array([sum(n * by_name[name].structural_mass for name, n in
                         (jettison[k] if k < len(stages) - 1 else _left(out, jettison)).items())
                     for k in range(len(stages))])
    pl = equivalent.payload_mass if payload_mass is None else float(payload_mass)
    return ParallelDesign(variant=variant, stages=tuple(out), phase_names=tuple(s.phase for s in stages),
                          phase_duration=durations, phase_propellant=equivalent.mass_flow * durations,
                          phase_drop=drop, phase_isp=equivalent.isp, serial_burn_time=t, serial_propellant=mp,
                          serial_drop=np.asarray(ms, dtype=float), payload_mass=pl, burn=tuple(burn),
                          jettison=tuple(jettison))


def _left(stages, jettison) -> dict:
    """Units still attached after the phases' jettisons (the last serial stage's structure)."""
    left = {s.name: s.count for s in stages}
    for j in jettison:
        for name, n in j.items():
            left[name] -= n
    return {name: n for name, n in left.items() if n}


def _unit_groups(equivalent: SerialEquivalent) -> list[dict]:
    """The units of each type that burn in the same phases and drop together (Delta III: 6 ground-lit
    boosters in phase 1, 3 air-lit in phase 2, the core in 1–3, the second stage in 4), with the
    sequence's bookkeeping (a phase burns and jettisons the first attached units of a type)."""
    attached = {name: list(range(u["count"])) for name, u in equivalent.units.items()}
    burns = {(name, i): [] for name, u in equivalent.units.items() for i in range(u["count"])}
    drop = {}
    for k, st in enumerate(equivalent.stages):
        for name, n in st.burn.items():
            for i in attached[name][:n]:
                burns[(name, i)].append(k)
        for name, n in st.drops.items():
            for i in attached[name][:n]:
                drop[(name, i)] = k
            attached[name] = attached[name][n:]
    groups = {}
    for (name, i), phases in burns.items():
        key = (name, tuple(phases), drop[(name, i)])
        groups.setdefault(key, {"type": name, "phases": tuple(phases), "drop": drop[(name, i)], "count": 0})
        groups[key]["count"] += 1
    return sorted(groups.values(), key=lambda g: (list(equivalent.units).index(g["type"]), g["phases"]))


def _unit_durations(equivalent: SerialEquivalent, groups: list[dict], burn_time: dict) -> np.ndarray:
    """Phase durations flown by identical units: phase k lasts until the units whose burn ends in
    it burn out (t_b of their type minus what they burnt in the earlier phases). All such units must
    agree, every duration be > 0, and no unit burn out before the phase it burns in ends."""
    n_ph = len(equivalent.stages)
    d = np.zeros(n_ph)
    for k in range(n_ph):
        ending = [(g["type"], burn_time[g["type"]] - sum(d[j] for j in g["phases"] if j < k))
                  for g in groups if g["phases"] and g["phases"][-1] == k]
        if not ending:
            raise ValueError(f"parallel_from_serial: no unit burns out at the end of phase "
                             f"{equivalent.stages[k].phase!r} (allowed: phases that end with a burnout)")
        values = [v for _, v in ending]
        d[k] = values[0]
        if max(values) - min(values) > 1e-9 * max(abs(v) for v in values) or d[k] <= 0:
            raise ValueError("parallel_from_serial: identical units cannot fly the sequence: the units ending "
                             f"phase {equivalent.stages[k].phase!r} burn out after " +
                             ", ".join(f"{v:.2f} s ({name})" for name, v in ending) +
                             " (allowed: one duration > 0 s per phase)")
        for g in groups:
            if k in g["phases"] and g["phases"][-1] > k:
                rest = burn_time[g["type"]] - sum(d[j] for j in g["phases"] if j <= k)
                if rest <= 0:
                    raise ValueError(f"parallel_from_serial: identical units cannot fly the sequence: "
                                     f"'{g['type']}' burns out before the end of phase "
                                     f"{equivalent.stages[k].phase!r} (allowed: a burn that lasts its phases)")
    return d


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


def parallel_study_tables(equivalent: SerialEquivalent, design: ParallelDesign, payload_mass: float | None = None) -> dict:
    """``{"vehicle": {...}, "phases": [...]}`` of a converted parallel vehicle, to merge over a trajectory
    study (SI numbers): per unit type its m_p, m_s, thrust Isp g0 ṁ and burn time m_p/ṁ (Eqs
    5.1–5.2; exit area and descent C_D of the original stage), per phase its burn and jettison and
    the converted duration; the last phase ``duration_bounds = [0, t]`` (free final time)."""
    orig = {s.name: s for s in equivalent.vehicle_stages}
    stages = []
    for s in design.stages:
        st = {"name": s.name, "count": s.count, "propellant_mass": s.propellant_mass,
              "structural_mass": s.structural_mass, "thrust": s.thrust, "burn_time": s.burn_time}
        if s.source in orig:
            st["exit_area"] = float(orig[s.source].exit_area)
            if orig[s.source].descent_cd_table is not None:
                st["descent_cd_table"] = orig[s.source].descent_cd_table
        stages.append(st)
    phases = []
    last = len(design.phase_names) - 1
    for k, name in enumerate(design.phase_names):
        ph = {"name": name, "burn": dict(design.burn[k]), "jettison": dict(design.jettison[k])}
        if k < last:
            ph["duration"] = float(design.phase_duration[k])
        else:
            ph["duration_bounds"] = [0.0, float(design.phase_duration[k])]
        phases.append(ph)
    pl = design.payload_mass if payload_mass is None else float(payload_mass)
    return {"vehicle": {"payload_mass": pl, "stages": stages}, "phases": phases}


def parallel_trajectory_study(study, equivalent: SerialEquivalent, design: ParallelDesign, name_suffix: str = "_2slv"):
    """The maximum-payload trajectory study of a converted vehicle (thesis Sec 5.1.2: the 2SLV flown).

    ``study`` is the design study on the serial equivalent (:func:`lvmdo.vehicle.design.resolve_design_study`):
    its phases keep their other settings (mesh, aero, constraints) and take the converted burn,
    jettison and durations of :func:`parallel_study_tables`; the payload starts at the desired one
    and is maximised (objective ``max_payload``, Eq 4.89), as the decoupled loop's inner problems."""
    tables = parallel_study_tables(equivalent, design, payload_mass=study.design.payload_mass)
    stages = [StageSpec(**st) for st in tables["vehicle"]["stages"]]
    phases = [old.model_copy(update={"burn": new["burn"], "jettison": new["jettison"], "duration": new.get("duration"),
                                     "duration_bounds": new.get("duration_bounds")})
              for old, new in zip(study.phases, tables["phases"])]
    vehicle = study.vehicle.model_copy(update={"stages": stages, "payload_mass": study.design.payload_mass})
    meta = study.study.model_copy(update={"name": study.study.name + name_suffix, "kind": "trajectory"})
    objective = study.objective.model_copy(update={"kind": "max_payload"})
    return study.model_copy(update={"vehicle": vehicle, "phases": phases, "study": meta, "objective": objective})
