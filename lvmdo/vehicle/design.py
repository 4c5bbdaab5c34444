"""The designed vehicle of a ``kind = "design"`` study: which stages are designed, their
technology (Isp, ε), bounds, the reference vehicle from optimal staging, and the trajectory study
of a given design (thesis Ch. 5).

The trajectory machinery (flight plan, guess, builder, post-processing, report) works on ordinary
trajectory studies; :func:`trajectory_study` turns a design study plus one set of design values
(propellant mass, thrust, burn time per designed stage) into such a study: each designed stage
becomes a constant-thrust stage (T = Isp g0 m_p / t_b, Eqs 5.1–5.2) without its motor's thrust
table, and the phase that burns it lasts its burn time.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from lvmdo.constants import G0, P0_SEA_LEVEL
from lvmdo.errors import StudyError
from lvmdo.mass.sizing import PowerLawMER, StructuralRatio
from lvmdo.staging import optimal_staging
from lvmdo.study.schema import StageSpec
from lvmdo.vehicle.ideal import stage_delta_v
from lvmdo.vehicle.limits import default_thrust_bounds
from lvmdo.vehicle.motor_design import motor_stage, size_motor
from lvmdo.vehicle.physical import aero_bodies, check_geometry, geometry_active, stack_values
from lvmdo.vehicle.sequence import unit_thrust_and_mdot
from lvmdo.vehicle.serial_equivalent import serial_equivalent, serial_study_tables


@dataclass(frozen=True)
class DesignedStage:
    """A designed stage resolved against the vehicle and the phases (SI units)."""

    name: str
    phase: int  # the phase that burns it (alone, its whole propellant)
    drop_phase: int  # the phase at whose end its dry mass drops (len(phases) if never)
    isp: float
    eps: float  # structural ratio used by staging and, without an MER, by the sizing
    thrust_model: str
    segments: int  # linear pieces (shaped) — 0 for constant thrust
    t_b: float  # initial / fixed burn time
    t_b_bounds: tuple[float, float] | None  # None: fixed burn time
    thrust_bounds: tuple[float, float]
    thrust_max: float | None
    thrust_ratio_max: float | None
    slope_bounds: tuple[float, float]
    model: object = None  # lvmdo.mass.sizing.StructuralMassModel: ε (Eq 3.12) or an MER
    exit_area: float = 0.0
    fixed_thrust: float | None = None  # decoupled with ṁ fixed: t_b = Isp g0 m_p / T
    m_p_bounds: tuple[float, float] | None = None  # coupled: propellant within [low, high] (kg)
    #: thrust_model = "motor": the motor (lvmdo.vehicle.motor_design.MotorStage); ``model`` and
    #: ``isp`` then size the reference vehicle only (the design's come from the motor)
    motor: object = None

    def burn_time_of(self, m_p: float) -> float:
        """The burn time of a constant-thrust design of propellant ``m_p`` (Eqs 5.1–5.2)."""
        return self.isp * G0 * m_p / self.fixed_thrust if self.fixed_thrust else self.t_b

    def thrust_of(self, m_p: float) -> float:
        return self.fixed_thrust if self.fixed_thrust else self.isp * G0 * m_p / self.t_b

    @property
    def free_burn_time(self) -> bool:
        return self.t_b_bounds is not None

    def structural_mass(self, m_p: float) -> float:
        return float(self.model.mass(m_p)[0])


@dataclass
class DesignValues:
    """One design: per designed stage the propellant, the burn time and the thrust knots (N).

    ``max(segments, 1) + 1`` knots evenly spaced over t_b, as :class:`ThrustShapeComp` outputs
    them (a constant thrust: two equal knots). A motor stage also has its structural mass ``m_s``
    (kg), Isp (s, knot-consistent), nozzle exit area (m**2) and ``motor`` geometry (the design
    variables of :mod:`lvmdo.vehicle.motor_design`, SI); with geometry, the stack and the drag
    bodies (:func:`apply_geometry`)."""

    m_p: dict[str, float]
    t_b: dict[str, float]
    knots: dict[str, list[float]] = field(default_factory=dict)
    m_s: dict[str, float] = field(default_factory=dict)
    isp: dict[str, float] = field(default_factory=dict)
    exit_area: dict[str, float] = field(default_factory=dict)
    motor: dict[str, dict] = field(default_factory=dict)
    #: ``[design] aero / mass = "geometry"``: the stack (:func:`lvmdo.vehicle.physical.stack_values`)
    #: and phase index → (lowest attached stage, BodyGeometry) of the phases with drag
    geometry: dict = field(default_factory=dict)
    bodies: dict = field(default_factory=dict)

    def structural_mass(self, d) -> float:
        """m_s of designed stage ``d``: the design's own (a motor's) or its model's of m_p."""
        return self.m_s[d.name] if d.name in self.m_s else d.structural_mass(self.m_p[d.name])

    def average_thrust(self, name: str) -> float:
        k = self.knots[name]
        n = len(k) - 1  # trapezoid over evenly spaced knots
        return float((0.5 * k[0] + sum(k[1:-1]) + 0.5 * k[-1]) / n)


DEFAULT_BURN_TIME = 90.0  # s, Sec 5.1.3 item 9: "an average value of similar SRMs (Figure D.1)"


def resolve_design_study(study):
    """``(study, equivalent)``: the study the design works on and its serial equivalent or None.

    With ``[design] serial_equivalent`` the vehicle is replaced by its serial equivalent
    (Sec 5.1.2): one stage ``serial<k>`` per phase, with the phase's Isp, fixed mass flow and
    thrust (Table 5.1), the phases keeping their other settings; the equivalent
    (:class:`~lvmdo.vehicle.serial_equivalent.SerialEquivalent`) converts the optimum back."""
    if not study.design.serial_equivalent:
        return study, None

    try:
        eq = serial_equivalent(study.vehicle, study.phases)
    except ValueError as exc:
        raise StudyError("design.serial_equivalent", str(exc).split(" (allowed")[0],
                         "a vehicle of constant-thrust stages whose phases burn all their propellant") from None
    tables = serial_study_tables(eq, payload_mass=study.design.payload_mass)
    stages = [StageSpec(**st) for st in tables["vehicle"]["stages"]]
    phases = []
    for old, new in zip(study.phases, tables["phases"]):
        upd = {"burn": new["burn"], "jettison": new.get("jettison", {}), "duration": new.get("duration"),
               "duration_bounds": new.get("duration_bounds")}
        phases.append(old.model_copy(update=upd))
    vehicle = study.vehicle.model_copy(update={"stages": stages})
    return study.model_copy(update={"vehicle": vehicle, "phases": phases}), eq


def designed_stages(study) -> list[DesignedStage]:
    """Resolve ``[design] stages`` against ``vehicle.stages`` and ``phases``; raises StudyError."""
    spec = study.design
    vstages = {s.name: s for s in study.vehicle.stages}
    out = []
    seen = set()
    for j, ds in enumerate(spec.stages):  # pairs are ordered by the schema (OrderedPair)
        where = f"design.stages[{j}]"
        if ds.name not in vstages:
            raise StudyError(f"{where}.name", f"'{ds.name}' is not a stage of the vehicle", ", ".join(vstages))
        if ds.name in seen:
            raise StudyError(f"{where}.name", f"stage '{ds.name}' designed twice", "each stage once")
        seen.add(ds.name)
        st = vstages[ds.name]
        if st.count != 1:
            raise StudyError(f"{where}.name", f"stage '{ds.name}' has {st.count} units", "a single-unit stage")
        burns = [i for i, ph in enumerate(study.phases) if ds.name in ph.burn]
        if not burns:
            raise StudyError(f"{where}.name", f"no phase burns stage '{ds.name}'",
                             "a stage that one [[phases]] entry burns")
        if len(burns) > 1 or len(study.phases[burns[0]].burn) > 1:
            raise StudyError(f"{where}.name", f"stage '{ds.name}' must burn alone in exactly one phase "
                             f"(burns in {[study.phases[i].name for i in burns]})",
                             "one phase per designed stage, burning only it")
        drop = next((i for i, ph in enumerate(study.phases) if ds.name in ph.jettison), len(study.phases))
        if ds.thrust is not None and (ds.burn_time is not None or ds.burn_time_bounds is not None
                                      or spec.approach != "decoupled" or ds.thrust_model != "constant"):
            raise StudyError(f"{where}.thrust", "a fixed thrust (burn time following from m_p) is for constant-thrust "
                             "stages of the decoupled approach, without burn_time or burn_time_bounds",
                             "thrust with approach = 'decoupled', or burn_time / burn_time_bounds")
        if ds.burn_time is not None and ds.burn_time_bounds is not None:
            raise StudyError(f"{where}.burn_time", "give burn_time (fixed) or burn_time_bounds (free), not both",
                             "one of burn_time, burn_time_bounds")
        bounds = None
        if ds.burn_time_bounds is not None:
            bounds = tuple(ds.burn_time_bounds)
        t_b = ds.burn_time if ds.burn_time is not None else (
            min(max(DEFAULT_BURN_TIME, bounds[0]), bounds[1]) if bounds else DEFAULT_BURN_TIME)
        eps = ds.structural_ratio
        if eps is None:
            eps = st.structural_mass / (st.structural_mass + st.propellant_mass)
        isp = ds.isp if ds.isp is not None else st.isp
        if isp is None:  # thrust and burn time given: Isp = T / (g0 m_p / t_b) (Eqs 4.42–4.43)
            thrust, mdot = unit_thrust_and_mdot(st)
            isp = thrust / (G0 * mdot)
        shaped = ds.thrust_model in ("shaped", "motor")
        motor = None
        if ds.thrust_model == "motor":
            if spec.approach != "coupled":
                raise StudyError(f"{where}.thrust_model", "a designed motor needs the coupled approach",
                                 "'constant' or 'shaped' with approach = 'decoupled'")
            motor = motor_stage(ds.motor, where)
            isp = motor.delivered_isp(math.sqrt(motor.bounds["eps"][0] * motor.bounds["eps"][1]))
        if shaped and ds.thrust_max is None:
            raise StudyError(f"{where}.thrust_max", f"a {ds.thrust_model} thrust needs T_max (Eqs 5.5, 5.8: every "
                             "knot at most T_max)", "> 0 N")
        if ds.thrust_bounds is not None:
            tb = tuple(ds.thrust_bounds)
        elif shaped:  # [T_max/(2 TR), T_max], TR default 2: the rule and its reasons in lvmdo.vehicle.limits
            tb = default_thrust_bounds(ds.thrust_max, ds.thrust_ratio_max)
        elif spec.approach == "decoupled":  # the staging sizes the stage, the burn time sets T
            tb = (0.0, math.inf)
        else:
            raise StudyError(f"{where}.thrust_bounds", "a constant thrust needs bounds set by the designer "
                             "(Sec 5.2.1)", "[low, high] vacuum thrust")
        if ds.thrust_max is not None and tb[1] > ds.thrust_max * (1 + 1e-12):
            raise StudyError(f"{where}.thrust_bounds", f"upper bound {tb[1]:g} N exceeds thrust_max",
                             f"<= {ds.thrust_max:g} N")
        slopes = tuple(ds.slope_bounds)
        if not slopes[0] <= 0.0 <= slopes[1]:
            raise StudyError(f"{where}.slope_bounds", "must contain 0 (a constant thrust is always allowed)",
                             "[low <= 0, high >= 0] per second")

        fixed_thrust = ds.thrust
        if (fixed_thrust is None and spec.approach == "decoupled" and ds.burn_time is None
                and ds.burn_time_bounds is None and st.thrust is not None):
            fixed_thrust = unit_thrust_and_mdot(st)[0]  # the stage's own ṁ (Sec 5.1.1, Table 5.1)

        mer = ds.structural_mer
        model = StructuralRatio(eps) if mer is None else PowerLawMER(mer.a, mer.b, mer.c, source="study file")
        # a decoupled study cannot give it: lvmdo.study.usage rejects it (the staging sizes the stages)
        mp_bounds = tuple(ds.propellant_mass_bounds) if ds.propellant_mass_bounds is not None else None
        out.append(DesignedStage(ds.name, burns[0], drop, isp, eps, ds.thrust_model,
                                 ds.segments if shaped else 0, t_b, bounds, tb, ds.thrust_max,
                                 ds.thrust_ratio_max, slopes, model, st.exit_area, fixed_thrust,
                                 m_p_bounds=mp_bounds, motor=motor))
    out.sort(key=lambda d: d.phase)
    out = _fairing_in_stage(study, out)  # [design] fairing = "in_stage": the fairing inside one ε
    _check_equal_groups(spec.equal_burn_times, {d.name: d for d in out})
    check_geometry(study, out)  # aero / mass = "geometry": a stack of designed motors
    return out


def _check_equal_groups(groups, by_name):
    for g, names in enumerate(groups):
        where = f"design.equal_burn_times[{g}]"
        if len(names) < 2:
            raise StudyError(where, "a group needs at least two stages", "two or more designed stage names")
        for n in names:
            if n not in by_name:
                raise StudyError(where, f"'{n}' is not a designed stage", ", ".join(by_name))
            if by_name[n].motor is not None:
                raise StudyError(where, f"stage '{n}' is a designed motor: its burn time follows from its grain",
                                 "stages with thrust_model 'constant' or 'shaped' and burn_time_bounds")
            if not by_name[n].free_burn_time:
                raise StudyError(where, f"stage '{n}' has a fixed burn time", "stages with burn_time_bounds")


def _fairing_phase(study) -> int | None:
    """Index of the phase at whose end the fairing drops (None: never jettisoned)."""
    return next((k for k, ph in enumerate(study.phases) if ph.jettison_fairing), None)


def fairing_in_stage(study) -> bool:
    """``[design] fairing = "in_stage"``: the fairing is counted in a designed stage's structure."""
    return study.design is not None and study.design.fairing == "in_stage"


def _fairing_in_stage(study, stages: list[DesignedStage]) -> list[DesignedStage]:
    """With ``fairing = "in_stage"`` (thesis Table 5.12, Sec 5.1.3) the stage whose structure the
    fairing leaves with gets ε = (m_s + m_fairing)/(m_s + m_p) of the base vehicle's stage
    (Vega Z23: (2486 + 540)/26300 = 0.115057) unless the study gives its structural_ratio (then that
    ratio holds the fairing). Raises StudyError on ``design.fairing`` when the fairing does not drop
    with a designed stage's structure, or that stage is sized by an MER (no ratio to hold it)."""
    if not fairing_in_stage(study):
        return stages
    m_f, k = study.vehicle.fairing_mass, _fairing_phase(study)
    allowed = "'separate', or 'in_stage' with the fairing jettisoned in the phase that drops a designed stage"
    if k is None or m_f <= 0.0:
        raise StudyError("design.fairing", "'in_stage' needs a fairing (vehicle.fairing_mass > 0) that a phase "
                         "jettisons (jettison_fairing)", allowed)
    d = next((d for d in stages if d.drop_phase == k), None)
    if d is None:
        raise StudyError("design.fairing", f"the fairing drops at the end of phase '{study.phases[k].name}', "
                         "where no designed stage's structure drops", allowed)
    spec = next(ds for ds in study.design.stages if ds.name == d.name)
    if spec.structural_mer is not None:
        raise StudyError("design.fairing", f"'in_stage' counts the fairing in the structural ratio of '{d.name}', "
                         "which is sized by a structural_mer", "a structural ratio for that stage, or 'separate'")
    if spec.structural_ratio is not None:
        return stages

    st = next(s for s in study.vehicle.stages if s.name == d.name)
    eps = (st.structural_mass + m_f) / (st.structural_mass + st.propellant_mass)
    return [replace(x, eps=eps, model=StructuralRatio(eps)) if x is d else x for x in stages]


def fixed_items(study, stages: list[DesignedStage]) -> dict[str, float]:
    """The fixed masses of the GLOM (kg): each undesigned stage (loaded, e.g. AVUM 1265 kg), the
    fairing and the payload — the bookkeeping of Table 5.12 with the fairing split out of m2; with
    ``fairing = "in_stage"`` the fairing is inside its stage's structure and not an item."""
    designed = {d.name for d in stages}
    items = {s.name: s.count * (s.propellant_mass + s.structural_mass) for s in study.vehicle.stages
             if s.name not in designed}
    if not fairing_in_stage(study):
        items["fairing"] = study.vehicle.fairing_mass
    items["payload"] = study.design.payload_mass
    return items


@dataclass(frozen=True)
class StagingStack:
    """The designed stages as a serial staging stack (Sec 3.2, Eqs 3.28-3.49 with drop masses).

    ``drop_mass`` (kg, one per designed stage, stage order): the fixed items that leave with that
    stage — dropped from the end of its burn phase to before the next designed stage burns (the
    last stage: up to its own separation). ``payload_mass`` (kg): everything still attached after
    the last designed stage (undesigned upper stages loaded, a fairing not yet dropped, the
    payload). ``before_first`` (kg): items dropped before the first designed stage burns — part of
    the GLOM, not of the staging. ``parts``: (item, where, kg) with where a stage name, "payload"
    or "before". Σ drop_mass + payload_mass + before_first = Σ :func:`fixed_items`.
    """

    drop_mass: tuple[float, ...]
    payload_mass: float
    before_first: float
    parts: tuple[tuple[str, str, float], ...]

    def as_dict(self) -> dict:
        return {"drop_mass": list(self.drop_mass), "payload_mass": self.payload_mass,
                "before_first_stage": self.before_first, "parts": [list(p) for p in self.parts]}


def staging_stack(study, stages: list[DesignedStage]) -> StagingStack:
    """Place every fixed item of :func:`fixed_items` on the designed stages' stack by its drop event.

    An undesigned stage is inert mass to the staging only if it does not burn while the designed
    stages fly: one that burns between the first and the last designed burn, or burns before the
    first and is still attached when it ignites, is a StudyError (``design.stages``).
    """
    burn = [d.phase for d in stages]  # sorted (designed_stages)
    first, last = burn[0], burn[-1]
    drops = [0.0] * len(stages)
    parts = []

    def place(item: str, event: int | None, mass: float) -> None:
        if mass == 0.0:
            return
        if event is not None and event < first:
            where = "before"
        else:
            k = max(i for i, b in enumerate(burn) if event is None or b <= event)
            if event is None or (k == len(stages) - 1 and event > stages[k].drop_phase):
                where = "payload"
            else:
                where = stages[k].name
                drops[k] += mass
        parts.append((item, where, mass))

    designed = {d.name for d in stages}
    for st in study.vehicle.stages:
        if st.name in designed:
            continue
        burns = [i for i, ph in enumerate(study.phases) if st.name in ph.burn]
        events = [(i, ph.jettison[st.name]) for i, ph in enumerate(study.phases) if st.name in ph.jettison]
        last_drop = max((i for i, _ in events), default=None) if sum(n for _, n in events) >= st.count else None
        for i in burns:
            if first <= i < last or (i < first and (last_drop is None or last_drop >= first)):
                raise StudyError("design.stages", f"undesigned stage '{st.name}' burns in phase "
                                 f"'{study.phases[i].name}' while the designed stages fly: the staging of the "
                                 "designed stages cannot hold its ΔV",
                                 "undesigned stages that burn after the last designed stage, or burn and drop "
                                 "before the first")
        unit = st.propellant_mass + st.structural_mass
        for i, n in events:
            place(st.name, i, n * unit)
        left = st.count - sum(n for _, n in events)
        if left > 0:
            place(st.name, None, left * unit)
    if not fairing_in_stage(study):
        place("fairing", _fairing_phase(study), study.vehicle.fairing_mass)
    place("payload", None, study.design.payload_mass)
    payload = sum(m for _, where, m in parts if where == "payload")
    before = sum(m for _, where, m in parts if where == "before")
    return StagingStack(tuple(drops), payload, before, tuple(parts))


def stage_delta_v_split(study, stages: list[DesignedStage], m_p, m_s) -> list[float]:
    """Ideal ΔV of each designed stage (rocket equation, Eq 3.4) with these masses on the stack of
    :func:`staging_stack`: stage k drops m_s,k and the items leaving with it (Table 5.9 with the
    fairing dropped with stage 2)."""
    stack = staging_stack(study, stages)
    return [float(v) for v in stage_delta_v([d.isp for d in stages], m_p, m_s, stack.payload_mass,
                                            stack.drop_mass)]


def _serial_delta_v(study, stages: list[DesignedStage], m_p, m_s) -> float:
    """Σ ideal ΔV of the designed stages with these masses (:func:`stage_delta_v_split`)."""
    return float(sum(stage_delta_v_split(study, stages, m_p, m_s)))


def base_stage_delta_v(study, stages: list[DesignedStage]) -> list[float]:
    """ΔV per designed stage of the base vehicle's stages (their m_p, m_s) carrying the desired
    payload: Vega's with 1430 kg (Table 5.8) is Table 5.9's 2779.5 / 2401.5 / 3684.4 m/s."""
    vs = {s.name: s for s in study.vehicle.stages}
    m_s = [vs[d.name].structural_mass for d in stages]
    if fairing_in_stage(study):  # the fairing is in the stage's structure: it still leaves with it
        k = _fairing_phase(study)
        m_s = [m + (study.vehicle.fairing_mass if d.drop_phase == k else 0.0) for m, d in zip(m_s, stages)]
    return stage_delta_v_split(study, stages, [vs[d.name].propellant_mass for d in stages], m_s)


def base_delta_v(study, stages: list[DesignedStage]) -> float:
    """Ideal ΔV of the base vehicle's designed stages with the desired payload (rocket equation,
    :func:`base_stage_delta_v`; Table 5.9's 8865.4 m/s for Vega with its own 1430 kg, 8829.2 m/s
    with the design's 1488 kg), the default reference ΔV of the staging."""
    return float(sum(base_stage_delta_v(study, stages)))


def reference_design(study, stages: list[DesignedStage], delta_v: float | None = None) -> DesignValues:
    """The reference vehicle (Fig 5.12): minimum-GLOM staging of the designed stages for the
    reference ΔV (Eq 3.39; the fixed items placed by :func:`staging_stack`), each m_p clipped to its
    ``propellant_mass_bounds``, with constant thrust T = Isp g0 m_p / t_b at the initial burn times
    (Eqs 5.1–5.2), clipped to the thrust bounds (the m_p then follows the clipped thrust; the NLP
    restores the m_p bounds)."""
    dv = delta_v if delta_v is not None else (study.design.reference_delta_v or base_delta_v(study, stages))
    stack = staging_stack(study, stages)
    res = optimal_staging([d.isp for d in stages], [d.eps for d in stages], stack.payload_mass, dv,
                          drop_mass=stack.drop_mass)
    m_p, t_b, knots = {}, {}, {}
    for d, mp in zip(stages, res.propellant_mass):
        if d.m_p_bounds is not None:  # a bounded loading starts inside its bounds
            mp = min(max(float(mp), d.m_p_bounds[0]), d.m_p_bounds[1])
        t_b[d.name] = d.burn_time_of(float(mp))
        thrust = min(max(d.thrust_of(float(mp)), d.thrust_bounds[0]), d.thrust_bounds[1])
        knots[d.name] = [thrust] * (max(d.segments, 1) + 1)
        m_p[d.name] = thrust * t_b[d.name] / (d.isp * G0)  # consistent with the clipped thrust
    values = DesignValues(m_p, t_b, knots)
    for d in stages:
        if d.motor is not None:  # the motor that holds the staging's m_p and burns it in t_b
            motor_values(d, size_motor(d.motor, m_p[d.name], t_b[d.name], d.segments), values)
    apply_geometry(study, stages, values)
    return values


def apply_geometry(study, stages: list[DesignedStage], values: DesignValues) -> None:
    """With ``[design] aero / mass = "geometry"`` (every designed stage a motor, their values set):
    the stack's geometry and structure (:func:`lvmdo.vehicle.physical.stack_values`) into
    ``values.geometry``, each stage's m_s = motor inert + interstage, skirts, TVC, wiring (mass =
    "geometry"), the phases' drag bodies (aero = "geometry")."""
    if not geometry_active(study):
        return
    sv = stack_values(study, stages, values)
    values.geometry = sv
    if study.design.mass == "geometry":
        for d, m in zip(stages, sv["dry_mass"]):
            values.m_s[d.name] = float(m)
    if study.design.aero == "geometry":
        values.bodies = aero_bodies(study, stages, sv["x"])


def motor_values(d: DesignedStage, geom: dict, values: DesignValues) -> None:
    """Set the values of motor stage ``d`` in ``values`` from the motor's geometry ``geom``: its
    burn-back's knots, burn time, propellant, Isp, exit area (the inert mass from the motor-mass
    relations, plus the stage's other structure)."""
    ms = d.motor
    bb = ms.burnback(geom, d.segments)
    values.m_p[d.name] = bb.propellant_mass
    values.t_b[d.name] = bb.burn_time
    values.knots[d.name] = [float(x) for x in bb.thrust_vac]
    values.isp[d.name] = bb.isp
    values.exit_area[d.name] = geom["eps"] * geom["throat_area"]
    values.motor[d.name] = dict(geom)
    inert, _ = ms.inert_mass(geom, bb)
    values.m_s[d.name] = inert + ms.other_mass


def achieved_delta_v(study, stages: list[DesignedStage], values: DesignValues) -> float:
    """Σ ideal ΔV of the designed stages of a design (rocket equation), for the re-staging of the
    thesis's initialization (Sec 5.2.2.2: 'staging optimization again considering the amount of
    velocity change attained by the vehicle')."""
    return _serial_delta_v(study, stages, [values.m_p[d.name] for d in stages],
                           [values.structural_mass(d) for d in stages])


def glom(study, stages: list[DesignedStage], values: DesignValues) -> float:
    """Σ designed stages (m_p + m_s) + the fixed items of :func:`fixed_items` (kg)."""
    designed = sum(values.m_p[d.name] + values.structural_mass(d) for d in stages)
    return sum(fixed_items(study, stages).values()) + designed


def trajectory_study(study, stages: list[DesignedStage], values: DesignValues, *, name_suffix: str = ""):
    """The trajectory study of one design: designed stages as constant-thrust stages of their
    design's propellant, average thrust and burn time, the phase burning each lasting t_b; the
    payload is the desired one (objective ``max_final_mass``: a design fixes the payload). With
    ``fairing = "in_stage"`` the fairing mass is 0 (it is in the structure of the stage it leaves
    with) and its jettison phase is kept for the heat-flux limit (Eq 4.80)."""
    by_name = {d.name: d for d in stages}
    new_stages = []
    for s in study.vehicle.stages:
        d = by_name.get(s.name)
        if d is None:
            new_stages.append(s)
            continue
        mp = values.m_p[d.name]
        new_stages.append(StageSpec(name=s.name, count=1, propellant_mass=mp, structural_mass=values.structural_mass(d),
                                    isp=values.isp.get(d.name, d.isp), thrust=values.average_thrust(d.name),
                                    exit_area=values.exit_area.get(d.name, d.exit_area),
                                    descent_cd_table=s.descent_cd_table))
    phases = list(study.phases)
    for d in stages:
        phases[d.phase] = phases[d.phase].model_copy(update={"duration": values.t_b[d.name], "duration_bounds": None})
    vupd = {"stages": new_stages, "payload_mass": study.design.payload_mass}
    if fairing_in_stage(study):  # the fairing flies inside its stage's structure; the jettison stays
        vupd["fairing_mass"] = 0.0
    vehicle = study.vehicle.model_copy(update=vupd)
    meta = study.study.model_copy(update={"name": study.study.name + name_suffix, "kind": "trajectory"})
    objective = study.objective.model_copy(update={"kind": "max_final_mass"})  # the payload is the desired one
    return study.model_copy(update={"vehicle": vehicle, "phases": phases, "study": meta, "objective": objective})


def check_design(study, stages: list[DesignedStage], ref: DesignValues) -> None:
    """Cross-field checks of a design study (after the trajectory checks of its reference vehicle
    ``ref``, :func:`reference_design`)."""
    first = study.phases[0]
    designed = {d.name: d for d in stages}
    # T/W at lift-off with the largest allowed thrust of the stages burning at lift-off
    thrust = 0.0
    for name, n in first.burn.items():
        if name in designed:
            thrust += designed[name].thrust_bounds[1] - P0_SEA_LEVEL * designed[name].exit_area
        else:
            st = next(s for s in study.vehicle.stages if s.name == name)
            thrust += n * unit_thrust_and_mdot(st)[0]
    m0 = glom(study, stages, ref)
    if thrust < m0 * G0:
        raise StudyError("design.stages", f"lift-off T/W = {thrust / (m0 * G0):.3f} < 1 with the largest allowed "
                         f"thrust ({thrust:.4g} N) and the reference GLOM {m0:.1f} kg",
                         "thrust_bounds whose upper value lifts the vehicle off (T/W > 1)")
    if not math.isfinite(m0):
        raise StudyError("design.reference_delta_v", "the reference staging failed", "a feasible ΔV")

