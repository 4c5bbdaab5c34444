"""Run the cases of a design through OpenMDAO's DOEDriver, recording each as it finishes.

The OpenMDAO model is one independent variable, the case index, and one component,
:class:`CaseRunnerComp`, whose ``compute`` runs that case's whole base study
(:func:`lvmdo.doe.cases.run_case`) and outputs its numbers and its JSON record. A
``ListGenerator`` feeds the indices still to run; a ``SqliteRecorder`` on the driver commits one
row per case, so a run killed at any moment loses at most the case in flight. Each attempt (first
run, each ``--resume``) and each MPI rank writes its own database under ``records/``; the case
table is rebuilt from all of them (:mod:`lvmdo.doe.table`).

MPI: the ranks split the cases round-robin (``cases[rank::size]``) and each runs a serial
DOEDriver; OpenMDAO itself stays serial (``OPENMDAO_USE_MPI=0``), so every case's own problem is
built on a single process exactly as without MPI (see docs/architecture.md).
"""
from __future__ import annotations

import json
import math
import os
import warnings
from pathlib import Path

import numpy as np

from lvmdo.approaches.trajectory_study import openmdao_workdir
from lvmdo.doe.cases import STATUS_CODE, finish_report, run_case
from lvmdo.study.doe_design import NUMERIC


def mpi_comm():
    """COMM_WORLD when started by mpirun with more than one rank (mpi4py imported only then)."""
    size = os.environ.get("OMPI_COMM_WORLD_SIZE") or os.environ.get("PMI_SIZE") or os.environ.get("PMIX_SIZE")
    if not size or int(size) <= 1:
        return None
    from mpi4py import MPI

    return MPI.COMM_WORLD if MPI.COMM_WORLD.size > 1 else None


def _case_runner_class():
    import openmdao.api as om

    class CaseRunnerComp(om.ExplicitComponent):
        """Runs one DOE case (a complete base-study run) per evaluation; no derivatives."""

        def initialize(self):
            self.options.declare("cases", types=dict, recordable=False, desc="case index -> lvmdo.study.doe_design.Case")
            self.options.declare("doe_dir", desc="the DOE run directory")
            self.options.declare("case_reports", types=bool)
            self.options.declare("on_case", default=None, allow_none=True, recordable=False, desc="callback(record)")
            self.options.declare("solve_hook", default=None, allow_none=True, recordable=False)
            self.options.declare("warm", default=None, allow_none=True, recordable=False,
                                 desc="lvmdo.trajectory.warm.WarmStarts, or None for the guess alone")
            self.options.declare("pending", default=None, allow_none=True, recordable=False,
                                 desc="list of the case reports left pending (lvmdo.doe.cases), or None")
            self.options.declare("report_errors", default=None, allow_none=True, recordable=False,
                                 desc="list receiving what is missing from the pending case reports")

        def setup(self):
            self.add_input("case_index", 0.0)
            self.add_output("status_code", 0.0, desc="index in lvmdo.result.STATUSES")
            self.add_output("wall_time", 0.0, units="s")
            for name in NUMERIC:
                self.add_output(name, 0.0)
            self.add_discrete_output("record", "", desc="the case's JSON record")

        def compute(self, inputs, outputs, discrete_inputs, discrete_outputs):
            case = self.options["cases"][int(round(float(inputs["case_index"][0])))]
            pending = self.options["pending"]
            before = len(pending) if pending is not None else 0
            rec = run_case(case, Path(self.options["doe_dir"]), self.options["case_reports"],
                           self.options["solve_hook"], self.options["warm"], pending=pending)
            if pending is not None:  # the earlier cases' plots were drawn during this solve
                finish_pending(pending, self.options["report_errors"], keep=len(pending) - before)
            outputs["status_code"] = STATUS_CODE[rec["status"]]
            outputs["wall_time"] = rec["wall_time"]
            for name in NUMERIC:
                v = rec.get(name)
                outputs[name] = math.nan if v is None else v
            discrete_outputs["record"] = json.dumps(rec, allow_nan=False)
            if self.options["on_case"] is not None:
                self.options["on_case"](rec)

    return CaseRunnerComp


def finish_pending(pending: list, errors: list | None, keep: int = 0) -> None:
    """Finish the pending case reports (oldest first) until ``keep`` remain; what is missing
    from each report goes to ``errors``."""
    while len(pending) > keep:
        error = finish_report(pending.pop(0))
        if error is not None and errors is not None:
            errors.append(error)


def _recorder(path: Path):
    """A SqliteRecorder whose database is in WAL mode with ``synchronous=NORMAL``: every case is
    still its own committed transaction (a killed process loses only the case in flight), but a
    commit no longer waits for an fsync (363 staging cases: 9.8 s -> see benchmarks/doe.py)."""
    import openmdao.api as om

    class CaseRecorder(om.SqliteRecorder):
        def _initialize_database(self, comm):
            super()._initialize_database(comm)
            if self.connection is not None:
                self.connection.execute("PRAGMA journal_mode=WAL")
                self.connection.execute("PRAGMA synchronous=NORMAL")

    return CaseRecorder(str(Path(path).resolve()))


def run_cases(cases: list, doe_dir: Path, db_path: Path, case_reports: bool, on_case=None,
              solve_hook=None, problem_name: str = "doe", warm=None, pending: list | None = None,
              report_errors: list | None = None) -> int:
    """Run ``cases`` in order through a DOEDriver recording into ``db_path``; returns the count.

    ``pending`` (a list, when plot workers run): each case's report is finished after the next
    case's solve (:mod:`lvmdo.doe.cases`), the last one's here; ``report_errors`` receives what
    is missing from them."""
    if not cases:
        return 0
    import openmdao.api as om

    with openmdao_workdir(doe_dir), warnings.catch_warnings():
        # the case index is not differentiated: no partials is intended, not a modelling slip
        warnings.filterwarnings("ignore", message=".*cannot be impacted by the design variables")
        prob = om.Problem(name=problem_name, reports=None)
        prob.model.add_subsystem("ivc", om.IndepVarComp("case_index", 0.0), promotes=["*"])
        runner = _case_runner_class()(cases={c.index: c for c in cases}, doe_dir=str(doe_dir),
                                      case_reports=case_reports, on_case=on_case, solve_hook=solve_hook,
                                      warm=warm, pending=pending, report_errors=report_errors)
        prob.model.add_subsystem("runner", runner, promotes=["*"])
        prob.model.add_design_var("case_index")
        prob.model.add_objective("objective")
        driver = prob.driver = om.DOEDriver(om.ListGenerator([[("case_index", float(c.index))] for c in cases]))
        driver.recording_options["includes"] = ["*"]
        driver.recording_options["record_inputs"] = False
        driver.add_recorder(_recorder(db_path))
        prob.setup(check=False)
        prob.set_val("case_index", np.array([float(cases[0].index)]))
        prob.run_driver()
        prob.cleanup()
        if pending is not None:
            finish_pending(pending, report_errors)
    return len(cases)
