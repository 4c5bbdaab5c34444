"""lvmdo as a library: load a study, solve it, or put lvmdo's OpenMDAO model in your own problem.

Studies
    :func:`load_study` reads a study (a TOML file, the name of a shipped example such as
    ``"delta3_gto"`` or a dict of the same tables) with overrides (the CLI's ``--set KEY=VALUE``)
    and validates it into a :class:`Study` (the pydantic model of the study file): bad input raises :class:`StudyError`, whose message is the line ``lvmdo
    check`` prints before exiting with code 2 (``file:field: problem (allowed: ...)``).

Solving
    :func:`solve` solves any study kind and returns a :class:`Result` (``.kind``, ``.status``,
    ``.converged``, ``.summary``: the numbers of the run's ``summary.json``). Without a
    ``run_dir`` nothing is left on disk: OpenMDAO's work files go to a temporary directory that is
    removed, and the total coloring is not stored in lvmdo's coloring cache (a cached one is
    used). :func:`run` is ``lvmdo run``: run directory, report.md / report.html and plots.

Embedding
    :func:`build_model` builds the OpenMDAO model of a trajectory or (coupled) design study as a
    :class:`Model` whose ``group`` is an ``om.Group`` that is *not* set up::

        import openmdao.api as om
        from lvmdo import api

        model = api.build_model(api.load_study("delta3_gto"))
        prob = om.Problem()
        prob.model.add_subsystem("delta3", model.group)
        prob.driver = api.make_driver("ipopt", tol=1e-6, print_level=0)
        prob.setup(mode="fwd")   # forward mode: lvmdo's choice for its trajectory NLPs
        model.apply_guess(prob, path="delta3")
        prob.run_driver()
        prob.get_val("delta3." + model.outputs["final_mass"], units="kg")   # 7529.70 kg

    The group declares lvmdo's design variables, constraints and objective (max final mass,
    Eq 4.73, on the last phase's ``m``; a ``max_payload`` study: max ``payload.m_payload``; a
    design study: min ``design.glom.glom``). ``build_model(study, objective=False)`` leaves the
    objective out so that the user declares their own (``prob.model.add_objective(...)``; OpenMDAO
    allows one objective per problem).

Components
    The reusable OpenMDAO components and groups, each with analytic partials and units:
    :class:`AscentODE`, :class:`StagingComp`, :class:`VehicleDesignGroup` (with
    :class:`DesignedStage`, :class:`StructuralRatio`, :class:`PowerLawMER`),
    :class:`OrbitElementsComp`, :class:`ThrustShapeComp`, :class:`StageSizingComp`,
    :class:`GlomComp`; solid motors: :class:`MotorStageComp` (a designed motor's burn-back as thrust
    knots, burn time, Isp, p_c and erosive margins), :class:`MotorMassComp` (case, insulation,
    nozzle), :class:`MotorPerformanceComp` (a motor's integral figures, for fits); geometry and
    drag: :class:`BodyGeometry` / :class:`Section` (an axisymmetric body), :class:`DragBuildupComp`
    (its zero-lift drag build-up over Mach and Reynolds), :class:`StackBodyComp` (each flight
    phase's body from a stack of stages), :class:`StageStructureComp` (skirts, TVC, wiring, dry mass
    and ε of a stage);
    :func:`make_driver` builds a driver by name.

Speed-ups
    :func:`speedups` is a context manager that puts lvmdo's version-gated speed-ups of OpenMDAO
    and Dymos internals in place for the block and restores the originals after it (same
    iterates, faster colorings and Jacobians; ``docs/upstream.md``). :func:`solve` uses them; a
    user's own problem opts in with ``with api.speedups(): prob.run_driver()``.
    ``LVMDO_NO_SPEEDUPS=1`` switches them off.
"""
from __future__ import annotations

import importlib
import shutil
import tempfile
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

# Dymos reads OpenMDAO's deprecated INF_BOUND at import, which warns; not actionable for users.
# OpenMDAO installs its own warning filters (in front) when om_warnings is imported, so ours
# must come after that import to take precedence (as in lvmdo.cli).
import openmdao.utils.om_warnings  # noqa: F401

warnings.filterwarnings("ignore", message="The INF_BOUND sentinel")

import openmdao.api as om  # noqa: E402

from lvmdo import pipeline  # noqa: E402
from lvmdo.aero.buildup import BodyGeometry, Section  # noqa: E402
from lvmdo.aero.buildup_comp import DragBuildupComp  # noqa: E402
from lvmdo.design.coupling import DesignCoupling  # noqa: E402
from lvmdo.design.group import DesignedStage, VehicleDesignGroup  # noqa: E402
from lvmdo.drivers import coloring_cache  # noqa: E402
from lvmdo.drivers.factory import make_driver as _make_driver  # noqa: E402
from lvmdo.errors import StudyError  # noqa: E402
from lvmdo.geometry.body import StackBodyComp, StageStructureComp  # noqa: E402
from lvmdo.kinds import approach_module  # noqa: E402
from lvmdo.mass.sizing import PowerLawMER, StructuralRatio  # noqa: E402
from lvmdo.mass.sizing_comp import GlomComp, StageMassComp  # noqa: E402
from lvmdo.ode.ascent_ode import AscentODE  # noqa: E402
from lvmdo.orbits.components import OrbitElementsComp  # noqa: E402
from lvmdo.propulsion.motor_mass_comp import MotorMassComp  # noqa: E402
from lvmdo.propulsion.motor_performance_comp import MotorPerformanceComp  # noqa: E402
from lvmdo.propulsion.motor_stage_comp import MotorStageComp  # noqa: E402
from lvmdo.propulsion.thrust_shape_comp import ThrustShapeComp  # noqa: E402
from lvmdo.result import Result  # noqa: E402
from lvmdo.staging.component import StagingComp  # noqa: E402
from lvmdo.study.load import load_study as _load_study_file  # noqa: E402
from lvmdo.study.loader import apply_overrides, validate_study  # noqa: E402
from lvmdo.study.schema import Study  # noqa: E402
from lvmdo.study.toml_text import toml_value  # noqa: E402
from lvmdo.trajectory.builder import TrajectoryProblem, build_trajectory_group  # noqa: E402
from lvmdo.trajectory.guess import apply_guess as _apply_guess  # noqa: E402
from lvmdo.trajectory.outputs import HeadlineMassesComp  # noqa: E402
from lvmdo.upstream import speedups  # noqa: E402
from lvmdo.vehicle.design import designed_stages, reference_design, resolve_design_study, trajectory_study  # noqa: E402

__all__ = [
    "load_study", "solve", "run", "build_model", "Model", "make_driver",
    "Study", "Result", "StudyError",
    "AscentODE", "StagingComp", "VehicleDesignGroup", "DesignedStage", "StructuralRatio", "PowerLawMER",
    "OrbitElementsComp", "ThrustShapeComp", "StageSizingComp", "GlomComp",
    "MotorStageComp", "MotorMassComp", "MotorPerformanceComp",
    "BodyGeometry", "Section", "DragBuildupComp", "StackBodyComp", "StageStructureComp",
    "speedups",
]

#: the stage sizing component: m_s and m_stage from m_p (Eq 3.12 or an MER), the agreed API name
#: of :class:`lvmdo.mass.sizing.StageMassComp`
StageSizingComp = StageMassComp

_OVERRIDES_ALLOWED = "a dict {'dotted.key': value} or a list of 'KEY=VALUE' strings"


def _override_strings(overrides) -> list[str]:
    """``overrides`` as the CLI's ``--set`` strings (a dict's values written as TOML values)."""
    if overrides is None:
        return []
    if isinstance(overrides, str):
        return [overrides]
    if isinstance(overrides, dict):
        out = []
        for key, value in overrides.items():
            try:
                out.append(f"{key}={toml_value(value)}")
            except TypeError:
                raise StudyError(str(key), f"cannot be set to a {type(value).__name__}",
                                 "a TOML value: number, string, boolean, list or table") from None
        return out
    if isinstance(overrides, (list, tuple)) and all(isinstance(o, str) for o in overrides):
        return list(overrides)
    raise StudyError("overrides", f"is a {type(overrides).__name__}", _OVERRIDES_ALLOWED)


def load_study(source, overrides=None) -> Study:
    """Read and validate a study.

    ``source``: a study file path, the name of a shipped example (``"delta3_gto"``, see ``lvmdo
    list``) or a dict of the study's tables (as TOML would parse them; component paths in it are
    relative to the working directory or catalog names). ``overrides``: a dict ``{"dotted.key":
    value}`` or a list of ``"KEY=VALUE"`` strings, the keys of the CLI's ``--set``
    (``"phases.1.segments"``: list items by index). Returns the validated :class:`Study`.

    Raises :class:`StudyError` with the message ``lvmdo check`` prints (exit code 2): the file (not
    for a dict), the dotted field, the problem and the allowed range.
    """
    texts = _override_strings(overrides)
    if isinstance(source, dict):
        study = validate_study(apply_overrides(source, texts))
        if study.study.kind == "doe":
            raise StudyError("study.kind", "a DOE study is read from its file (its cases may name files "
                             "relative to it)", "trajectory, design or staging for a dict; a DOE study file")
        return study
    if not isinstance(source, (str, Path)):
        raise StudyError("", f"a study source cannot be a {type(source).__name__}",
                         "a study file path, an example study name or a dict")
    return _load_study_file(source, texts)


def _check_study(study) -> None:
    if not isinstance(study, Study):
        raise TypeError(f"expected a Study (lvmdo.api.load_study), got {type(study).__name__}")


def solve(study: Study, run_dir=None, progress=None) -> Result:
    """Solve a study of any kind; returns its :class:`Result`.

    ``run_dir`` None (default): nothing is written — the solver's work files go to a temporary
    directory that is removed, no coloring is stored in the cache; what is printed on stdout
    during the solve (OpenMDAO's and Dymos's reports, and a ``progress`` callback's prints: print
    to ``sys.stderr`` to see them live) and the warnings are kept as text in
    ``result.data["log"]`` (in ``run_dir/run.log`` with a run directory). With a ``run_dir`` the approach
    writes its files there (``cases.db``, OpenMDAO's output folders, ``run.log``), but no report
    (:func:`run` writes those). ``progress``: called after each IPOPT iteration (lvmdo's IPOPT
    driver) with the iteration's data. ``result.converged`` is False for a solve that did not
    converge (status ``not_converged`` / ``failed``); bad input found while solving raises
    :class:`StudyError`.
    """
    _check_study(study)
    approach = importlib.import_module(approach_module(study.study.kind))
    if run_dir is not None:
        path = Path(run_dir)
        path.mkdir(parents=True, exist_ok=True)
        with pipeline.run_log(path / pipeline.RUN_LOG):
            result = approach.solve(study, path, progress=progress)
    else:
        tmp = Path(tempfile.mkdtemp(prefix="lvmdo-"))
        try:
            with coloring_cache.read_only(), pipeline.run_log(tmp / pipeline.RUN_LOG):
                result = approach.solve(study, tmp, progress=progress)
            log = tmp / pipeline.RUN_LOG
            result.data["log"] = log.read_text(encoding="utf-8") if log.is_file() else ""
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    result.summary.setdefault("study", study.study.name)
    result.summary.setdefault("kind", study.study.kind)
    return result


def run(study: Study, reports_root="reports", progress=None) -> pipeline.Outcome:
    """``lvmdo run``: solve the study and write its run directory ``<reports_root>/<study
    name>/<timestamp>/`` (summary.json, study.toml, report.md / report.html, plots, run.log).

    Returns the outcome: ``.result`` (:class:`Result`), ``.run_dir`` (Path), ``.report_errors``
    (what is missing from the report, e.g. a failed plot) and ``.exit_code`` (the CLI's: 0, or
    1 when not converged or the report is incomplete). Bad input raises :class:`StudyError`.
    """
    _check_study(study)
    return pipeline.run_study(study, reports_root, progress=progress)


def make_driver(name: str = "ipopt", **options):
    """An OpenMDAO driver by name: ``"ipopt"`` (lvmdo's cyipopt driver, a drop-in for
    ``om.pyOptSparseDriver(optimizer="IPOPT")``), ``"slsqp"`` (``om.ScipyOptimizeDriver``),
    ``"pyoptsparse:IPOPT"``, ``"pyoptsparse:SNOPT"`` (need pyOptSparse).

    ``options``: ``tol``, ``max_iter``, ``print_level`` for every driver; ``coloring`` (default
    True: dynamic total coloring, what a Dymos model needs); any other driver option by name;
    ``opt_settings`` (dict) and the remaining keys go to the optimizer's own settings (e.g.
    ``mu_strategy="adaptive"`` for IPOPT; a study's own solves add
    :data:`lvmdo.drivers.study_driver.STUDY_IPOPT_SETTINGS`, pass them to get its iterations).
    An unknown name raises
    :class:`lvmdo.drivers.names.UnknownDriver`, a missing package ``DriverNotAvailable``
    (both ``ValueError``).
    """
    return _make_driver(name, **options)


@dataclass
class Model:
    """The OpenMDAO model of a study, built by :func:`build_model` and not set up.

    ``group``: the om.Group to add to a problem (``prob.model.add_subsystem(name, model.group)``,
    or as the problem's model). ``outputs``: friendly name -> promoted path inside the group of
    scalar outputs to connect a component to or to read (prefix the group's path):
    ``final_mass``, ``glom`` (lift-off mass; a design's GLOM), ``payload_mass`` (kg), ``orbit_a``
    (m), ``orbit_e`` (-), ``orbit_inc`` (rad) of the final state, and for a design study
    ``propellant_mass:<stage>`` (kg) per designed stage. ``study``: the study the model flies (a
    design study's trajectory study of the reference vehicle). ``objective``: what the group
    minimizes or maximizes, in words with its path (None with ``objective=False``).
    """

    group: om.Group
    outputs: dict
    study: Study
    objective: str | None
    _tp: TrajectoryProblem = field(repr=False)

    @property
    def phase_names(self) -> list[str]:
        """The Dymos phases, in flight order (``traj.phases.<name>`` inside the group)."""
        return list(self._tp.phase_names)

    def apply_guess(self, prob: om.Problem, path: str = "") -> None:
        """Write lvmdo's initial guess (the study's ``[guess]``, by default a simulated guided
        ascent) into the group's phases; call after ``prob.setup()``, before running.

        ``path``: where the group sits in ``prob`` (the name given to ``add_subsystem``, dotted if
        nested; "" when it is the problem's model).
        """
        sub = prob.model if not path else prob.model._get_subsystem(path)
        if sub is not self.group:
            raise ValueError(f"{path!r} is not this model's group in the problem" if path else
                             "this model's group is not the problem's model: give path=<its name>")
        if self.group._problem_meta is None:
            raise RuntimeError("call prob.setup() before apply_guess")
        _apply_guess(self.study, replace(self._tp, prob=prob))


def _headline_outputs(group, tp, first_mass: str) -> dict:
    """The ``results`` component (scalar final mass, GLOM, payload) wired into ``group``."""
    group.add_subsystem("results", HeadlineMassesComp())
    group.connect(f"traj.{tp.last}.timeseries.m", "results.m_final", src_indices=[-1])
    if first_mass.startswith("traj."):
        group.connect(first_mass, "results.m_liftoff", src_indices=[0])
    else:
        group.connect(first_mass, "results.m_liftoff")
    if tp.settings.get("payload_free"):
        group.connect("payload.m_payload", "results.m_payload")
    else:
        group.set_input_defaults("results.m_payload", tp.plan.payload_mass, units="kg")
    return {"final_mass": "results.final_mass", "glom": "results.glom", "payload_mass": "results.payload_mass",
            "orbit_a": "orbit.a", "orbit_e": "orbit.e", "orbit_inc": "orbit.inc"}


def build_model(study: Study, objective: bool = True) -> Model:
    """The OpenMDAO model of a trajectory or coupled design study, not set up (see the module
    docstring for the workflow).

    A trajectory study gives its NLP (Radau phases of ``traj``, terminal orbit, budget, payload);
    a multi-step ``[solve] strategy`` or grid refinement is :func:`solve`'s business: the model
    is the study's full NLP, solved once. A coupled design study gives the design disciplines
    (``design.<stage>``, ``design.mass``, ``design.glom``) wired into the trajectory of its
    reference vehicle (Fig 5.12; ``constant_first``'s first step is not run). ``objective``
    False: the group declares no objective (the user adds their own). Not buildable (a
    decoupled design, a staging or DOE study): :class:`StudyError`.
    """
    _check_study(study)
    kind = study.study.kind
    if kind == "trajectory":
        group, tp = build_trajectory_group(study, objective=objective)
        flown = study
        first_mass = f"traj.{tp.phase_names[0]}.timeseries.m"
        obj = ("max payload.m_payload (the payload, Eq 4.89)" if tp.settings.get("payload_free")
               else f"max traj.{tp.last}.timeseries.m[-1] (the final mass, Eq 4.73)")
        extra = {}
    elif kind == "design":
        study, _ = resolve_design_study(study)
        if study.design.approach == "decoupled":
            raise StudyError("design.approach", "is 'decoupled': a loop of NLPs, not one OpenMDAO model "
                             "(api.solve runs it)", "coupled (for build_model)")
        stages = designed_stages(study)
        values = reference_design(study, stages, delta_v=study.design.reference_delta_v)
        flown = trajectory_study(study, stages, values)
        group, tp = build_trajectory_group(flown, extension=DesignCoupling(study, stages, values),
                                           objective=objective)
        first_mass, obj = "design.glom.glom", "min design.glom.glom (the GLOM, Sec 5.2)"
        extra = {f"propellant_mass:{d.name}": f"design.{d.name}.{'motor' if d.motor else 'shape'}.propellant_mass"
                 for d in stages}
    else:
        raise StudyError("study.kind", f"is '{kind}', build_model builds trajectory and design studies",
                         "trajectory, design (api.solve solves every kind)")
    outputs = {**_headline_outputs(group, tp, first_mass), **extra}
    return Model(group, outputs, flown, obj if objective else None, tp)
