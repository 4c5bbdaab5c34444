"""``lvmdo n2``: the N2 diagram of a study's OpenMDAO model, written into a run directory."""
from __future__ import annotations

import tempfile
from pathlib import Path

import openmdao.api as om

from lvmdo.approaches.decoupled_design import build_outer_problem
from lvmdo.approaches.staging_study import mission_delta_v
from lvmdo.approaches.trajectory_study import openmdao_workdir
from lvmdo.design.coupling import DesignCoupling
from lvmdo.pipeline import RUN_LOG, run_log
from lvmdo.reports.rundir import run_directory
from lvmdo.staging.component import StagingComp
from lvmdo.trajectory.builder import build_trajectory_problem
from lvmdo.trajectory.guess import apply_guess
from lvmdo.vehicle.design import designed_stages, reference_design, resolve_design_study, trajectory_study


def _staging_problem(study):
    spec = study.staging
    prob = om.Problem(name=study.study.name, reports=None)
    prob.model.add_subsystem("staging", StagingComp(num_stages=len(spec.isp)), promotes=["*"])
    prob.setup()
    prob.set_val("delta_v", mission_delta_v(spec)[0], units="m/s")
    prob.set_val("isp", spec.isp, units="s")
    prob.set_val("structural_ratio", spec.structural_ratio)
    prob.set_val("payload_mass", spec.payload_mass, units="kg")
    return prob


def _design_problem(study):
    """The coupled design problem (design group, trajectory phases, separations, GLOM) at the
    reference vehicle, or the decoupled loop's outer model."""
    study, _ = resolve_design_study(study)
    stages = designed_stages(study)
    if study.design.approach == "decoupled":
        return build_outer_problem(study, stages, tempfile.mkdtemp(prefix="lvmdo_n2_"))

    values = reference_design(study, stages)
    tstudy = trajectory_study(study, stages, values)
    tp = build_trajectory_problem(tstudy, extension=DesignCoupling(study, stages, values))
    apply_guess(tstudy, tp)
    return tp.prob


def build_model(study):
    """The set-up (not solved) problem of a study, with the study's values in it."""
    if study.study.kind == "staging":
        return _staging_problem(study)
    if study.study.kind == "design":
        return _design_problem(study)

    tp = build_trajectory_problem(study)
    apply_guess(study, tp)
    return tp.prob


def write_n2(study, reports_root) -> Path:
    with run_directory(reports_root, study.study.name) as rd:
        # what OpenMDAO / Dymos print while the model is set up, and the warnings: run.log
        with openmdao_workdir(rd.path), run_log(rd.path / RUN_LOG):
            prob = build_model(study)
            prob.final_setup()
            om.n2(prob, outfile=str(rd.path / "n2.html"), show_browser=False, title=study.study.name)
    return rd.final / "n2.html"
