"""The samples of a dispersion study, expanded: one validated trajectory study per sample (the
base study with the dispersed quantities moved), as the cases of a DOE
(:class:`lvmdo.study.doe_design.Design`), so that they run through the DOE machinery: records,
``--resume``, failures as data, MPI ranks sharing the samples. The nominal is not a case: it is
solved first, apart (lvmdo.pipeline.dispersion), and every sample starts from it.

Sampling: ``[dispersion] samples`` points of a scrambled Sobol' sequence, a Latin hypercube or
plain random numbers in [0, 1)^d (scipy.stats.qmc, seeded), one dimension per quantity, mapped
through each quantity's inverse distribution function (normal, uniform, truncated normal). Each
sample's deviations become ``--set`` overrides of the base study (``vehicle.stages.0.isp=[…, "s"]``),
so a sample can be run alone: the report lists the worst ones with their ``--set`` lines.
"""
from __future__ import annotations

import hashlib
import json
import math
import warnings
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy import stats
from scipy.stats import qmc

from lvmdo.catalog import read_study_dict
from lvmdo.errors import StudyError
from lvmdo.propulsion.motor_catalog import stage_table
from lvmdo.study.dispersion_spec import VOCABULARY
from lvmdo.study.doe_design import Case, Design, case_overrides, resolve_base
from lvmdo.study.loader import validate_study
from lvmdo.vehicle.design import designed_stages, reference_design, trajectory_study


@dataclass(eq=False)
class DispersionDesign(Design):
    #: (samples, quantities) deviations: δ of a relative quantity, m/s of a wind component
    deviations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    #: the quantity names, in column order
    names: list = field(default_factory=list)
    #: the validated base study (the nominal)
    nominal: object = None
    #: name -> 1 σ of its deviation (the linear check's σ_i; a uniform's (high - low) / √12)
    sigmas: dict = field(default_factory=dict)
    #: a design base: the validated design study (the samples disperse its optimal vehicle, flown
    #: with maximum payload; built at run time, :func:`rebuild_cases`), else None
    design_base: object = None

    def __eq__(self, other) -> bool:  # the same samples: a study read back from its study.toml
        return (isinstance(other, DispersionDesign) and self.fingerprint == other.fingerprint
                and [c.overrides for c in self.cases] == [c.overrides for c in other.cases])


def unit_samples(n: int, d: int, method: str, seed: int) -> np.ndarray:
    """(n, d) points in (0, 1): a scrambled Sobol' sequence, a Latin hypercube or plain random."""
    if method == "sobol":
        with warnings.catch_warnings():  # balance properties want n = 2^m; any n is a valid low-discrepancy set
            warnings.simplefilter("ignore", UserWarning)
            u = qmc.Sobol(d, scramble=True, seed=seed).random(n)
    elif method == "lhs":
        u = qmc.LatinHypercube(d, seed=seed).random(n)
    else:
        u = np.random.default_rng(seed).random((n, d))
    return np.clip(u, 1e-12, 1.0 - 1e-12)


def deviation(spec, u: np.ndarray) -> np.ndarray:
    """The deviations of one quantity for unit samples ``u`` (inverse distribution function)."""
    if spec.distribution == "normal":
        return stats.norm.ppf(u) * spec.sigma
    lo, hi = spec.bounds
    if spec.distribution == "uniform":
        return lo + (hi - lo) * u
    if spec.sigma == 0:
        return np.zeros_like(u)
    return stats.truncnorm.ppf(u, lo / spec.sigma, hi / spec.sigma) * spec.sigma


def sigma_of(spec) -> float:
    """1 σ of the distribution of δ (the linear variance check)."""
    if spec.distribution == "normal":
        return float(spec.sigma)
    lo, hi = spec.bounds
    if spec.distribution == "uniform":
        return float((hi - lo) / math.sqrt(12.0))
    return float(stats.truncnorm.std(lo / spec.sigma, hi / spec.sigma) * spec.sigma) if spec.sigma else 0.0


def check_quantities(spec, base) -> None:
    """StudyError naming the field of an unknown quantity, a σ < 0, bounds reversed or missing, a
    stage the base has not."""
    stages = [s.name for s in base.vehicle.stages] if base.vehicle else []
    seen = set()
    for i, q in enumerate(spec.quantities):
        where = f"dispersion.quantities[{i}]"
        kind, _, arg = q.name.partition(":")
        if kind not in VOCABULARY:
            raise StudyError(f"{where}.name", f"unknown quantity '{q.name}'",
                             ", ".join(f"{k}:<stage>" if v[0] else k for k, v in VOCABULARY.items()))
        if VOCABULARY[kind][0] == "stage" and arg not in stages:
            raise StudyError(f"{where}.name", f"'{q.name}': no such stage in the base study",
                             ", ".join(f"{kind}:{s}" for s in stages))
        if VOCABULARY[kind][0] is None and arg:
            raise StudyError(f"{where}.name", f"'{q.name}': {kind} takes no ':' argument", kind)
        if q.name in seen:
            raise StudyError(f"{where}.name", f"'{q.name}' is dispersed twice", "each quantity once")
        seen.add(q.name)
        if q.distribution in ("normal", "truncnormal") and q.sigma is None:
            raise StudyError(f"{where}.sigma", f"a {q.distribution} distribution needs sigma", "sigma >= 0")
        if q.distribution in ("uniform", "truncnormal") and q.bounds is None:
            raise StudyError(f"{where}.bounds", f"a {q.distribution} distribution needs bounds", "[low, high]")
        if q.distribution == "normal" and q.bounds is not None:
            raise StudyError(f"{where}.bounds", "a normal distribution is not bounded", "distribution = "
                             "\"truncnormal\" to truncate it, or leave bounds out")
        if q.distribution == "uniform" and q.sigma is not None:
            raise StudyError(f"{where}.sigma", "a uniform distribution is given by its bounds", "leave sigma out")
        if q.bounds is not None:
            lo, hi = q.bounds
            if q.distribution == "truncnormal" and not lo < 0 < hi:
                raise StudyError(f"{where}.bounds", f"[{lo:g}, {hi:g}] does not contain the nominal 0",
                                 "low < 0 < high")
            low_limit = -0.5 if VOCABULARY[kind][1] == "relative" else -200.0
            if lo <= low_limit or hi >= -low_limit:
                raise StudyError(f"{where}.bounds", f"[{lo:g}, {hi:g}] is beyond a dispersion",
                                 f"within ({low_limit:g}, {-low_limit:g})")
        if q.sigma is not None and q.sigma > (0.2 if VOCABULARY[kind][1] == "relative" else 50.0):
            raise StudyError(f"{where}.sigma", f"{q.sigma:g} is beyond a dispersion",
                             "at most 0.2 (20 %) of a relative quantity, 50 m/s of a wind component")


def _stage_index(base, name: str) -> int:
    return next(k for k, s in enumerate(base.vehicle.stages) if s.name == name)


def sample_settings(base, names: list[str], row: np.ndarray) -> dict:
    """Dotted key -> value (as ``--set`` writes it) of one sample's deviations ``row``."""
    out, wind = {}, [0.0, 0.0]
    durations = {}  # phase index -> duration factor (a thrust dispersion's shorter burn)
    scale = defaultdict(dict)  # stage key -> thrust / thrust_scale, of the thrust and Isp dispersions together
    for name, dev in zip(names, row):
        kind, _, arg = name.partition(":")
        dev = float(dev)
        if kind in ("wind_east", "wind_north"):
            wind[0 if kind == "wind_east" else 1] = dev
            continue
        if kind == "cd_scale":
            out["aero.cd_scale"] = base.aero.cd_scale * (1.0 + dev)
            continue
        if kind == "density_scale":
            out["environment.density_scale"] = base.environment.density_scale * (1.0 + dev)
            continue
        k = _stage_index(base, arg)
        st = base.vehicle.stages[k]
        key = f"vehicle.stages.{k}"
        if kind == "thrust":  # the burn rate: T and ṁ × k, the burn time / k, the same impulse
            k_t = 1.0 + dev
            if stage_table(st) is not None:
                scale[key]["thrust_scale"] = scale[key].get("thrust_scale", st.thrust_scale) * k_t
                out[f"{key}.burn_time_scale"] = st.burn_time_scale / k_t
            elif st.burn_time is not None:  # ṁ = m_p / t_b: the burn time sets it
                out[f"{key}.burn_time"] = [st.burn_time / k_t, "s"]
                if st.thrust is not None:
                    scale[key]["thrust"] = scale[key].get("thrust", st.thrust) * k_t
            else:
                scale[key]["thrust"] = scale[key].get("thrust", st.thrust) * k_t
            for i, ph in enumerate(base.phases):
                if arg in ph.burn and ph.duration is not None:
                    durations[i] = durations.get(i, 1.0) / k_t
        elif kind == "isp":  # the same ṁ: T × (1 + δ)
            out[f"{key}.isp"] = [st.isp * (1.0 + dev), "s"]
            if stage_table(st) is not None:
                scale[key]["thrust_scale"] = scale[key].get("thrust_scale", st.thrust_scale) * (1.0 + dev)
            elif st.thrust is not None:
                scale[key]["thrust"] = scale[key].get("thrust", st.thrust) * (1.0 + dev)
        elif kind == "propellant_mass":
            out[f"{key}.propellant_mass"] = [st.propellant_mass * (1.0 + dev), "kg"]
            if stage_table(st) is not None:  # a solid's loading: the same burn, (1 + δ) times the thrust
                scale[key]["thrust_scale"] = scale[key].get("thrust_scale", st.thrust_scale) * (1.0 + dev)
        elif kind == "structural_mass":
            out[f"{key}.structural_mass"] = [st.structural_mass * (1.0 + dev), "kg"]
    for key, values in scale.items():
        for name, value in values.items():
            out[f"{key}.{name}"] = value if name == "thrust_scale" else [value, "N"]
    for i, f in durations.items():
        out[f"phases.{i}.duration"] = [base.phases[i].duration * f, "s"]
    if any(wind):
        speed = math.hypot(*wind)
        toward = math.atan2(wind[0], wind[1])  # azimuth from north, clockwise
        out["environment.wind_speed"] = [speed, "m/s"]
        out["environment.wind_direction"] = [math.degrees(math.remainder(toward + math.pi, 2 * math.pi)), "deg"]
    return out


def build_dispersion(study, path: Path) -> DispersionDesign:
    """Sample and validate the dispersion study ``study`` (file ``path``)."""
    spec = study.dispersion
    base_path = resolve_base(spec.base, Path(path))
    base_dict = read_study_dict(base_path)
    kind = (base_dict.get("study") or {}).get("kind")
    design_base = None
    if kind == "design":  # its reference vehicle stands for the optimum until the design is solved
        design_base = validate_study(base_dict)
        stages = designed_stages(design_base)
        base_dict = study_dict(max_payload_study(design_base, stages, reference_design(design_base, stages)))
    elif kind != "trajectory":
        raise StudyError("dispersion.base", f"is a '{kind}' study", "a trajectory or design study")
    nominal = validate_study(base_dict)
    check_quantities(spec, nominal)
    names = [q.name for q in spec.quantities]
    u = unit_samples(spec.samples, len(names), spec.sampling, spec.seed)
    dev = np.column_stack([deviation(q, u[:, j]) for j, q in enumerate(spec.quantities)])
    cases = _cases(nominal, base_dict, names, dev, base_path.name)
    fingerprint = hashlib.sha256(json.dumps({"base": base_dict, "cases": [c.overrides for c in cases],
                                             "spec": spec.model_dump(mode="json")},
                                            sort_keys=True, default=str).encode()).hexdigest()[:24]
    return DispersionDesign(study.study.name, base_path, "trajectory", cases, ["sample", *names], fingerprint,
                            deviations=dev, names=names, nominal=nominal,
                            sigmas={q.name: sigma_of(q) for q in spec.quantities}, design_base=design_base)


def _cases(nominal, base_dict: dict, names: list[str], dev: np.ndarray, base_name: str) -> list[Case]:
    """One validated case per row of ``dev``: the overrides of its deviations on ``base_dict``."""
    cases, failures = [], []
    for i, row in enumerate(dev):
        settings = sample_settings(nominal, names, row)
        case = Case(i, settings, {"sample": i, **{n: float(x) for n, x in zip(names, row)}})
        try:
            case.overrides, data = case_overrides(base_dict, {}, settings)
            case.study = validate_study(data)
        except StudyError as exc:
            failures.append((case, exc))
            continue
        cases.append(case)
    if failures:
        case, exc = failures[0]
        raise StudyError(f"dispersion sample {case.index} -> {base_name}:{exc.field}", exc.problem, exc.allowed)
    return cases


def study_dict(study) -> dict:
    """A validated study as the dict it reads back from (the fields it sets, SI, no None):
    what :func:`lvmdo.reports.study_file.write_study_file` writes."""
    def clean(x):
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items() if v is not None}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        return x

    return clean(study.model_dump(mode="python", exclude_unset=True))


def max_payload_study(design_study, stages, values):
    """The trajectory study of a design's vehicle ``values`` (lvmdo.vehicle.design.trajectory_study:
    its stages at their designed propellant, thrust and burn time) flown for maximum payload, the
    design's payload its estimate: the vehicle as built, whose payload the dispersions move."""
    t = trajectory_study(design_study, stages, values, name_suffix="_vehicle")
    objective = t.objective.model_copy(update={"kind": "max_payload"})
    upd = {"objective": objective, "design": None, "sensitivity": None, "reference": {}}
    if t.solve.strategy == "constant_first":  # the design's initialization: the vehicle's trajectory is solved directly
        upd["solve"] = t.solve.model_copy(update={"strategy": "direct"})
    return t.model_copy(update=upd)


def rebuild_cases(design: DispersionDesign, values) -> None:
    """A design base's samples on its solved vehicle ``values`` (replacing the reference vehicle's)."""
    stages = designed_stages(design.design_base)
    nominal = max_payload_study(design.design_base, stages, values)
    base_dict = study_dict(nominal)
    design.nominal = validate_study(base_dict)
    design.cases = _cases(design.nominal, base_dict, design.names, design.deviations, design.base_path.name)


def attach_dispersion(study, path) -> None:
    study.dispersion._design = build_dispersion(study, path)


def dispersion_of(study) -> DispersionDesign:
    design = study.dispersion._design
    if design is None:
        raise StudyError("dispersion", "the samples were not expanded (load the study with lvmdo.study.load_study)")
    return design
