"""What each study kind reads: a field it would accept and not use is an error (issue 18).

A study file is validated table by table by the schema, then by the cross-field checks of
:mod:`lvmdo.study.checks`; these checks reject, with a one-line :class:`StudyError` naming the
field, what the kind's pipeline would otherwise accept and silently leave unused:

* whole tables another kind reads (``[vehicle]`` in a staging study, ``[staging]`` in a
  trajectory study, anything but ``[study]`` / ``[doe]`` in a DOE file) — :func:`check_tables`;
* fields that act only together with another one (``staging.sweeps.points`` without a sweep
  range, a DOE's ``seed`` without the Latin hypercube, ...) — :func:`check_staging_fields`,
  :func:`check_doe_fields`, :func:`check_doe_design`.

A field that has a default counts as given only when the file (or ``--set``) sets it:
:func:`given` reads pydantic's ``model_fields_set``. Tables inherited through ``[study] base``
are given as well (the loader merges the files before validation).

"""
from __future__ import annotations

from lvmdo.errors import StudyError

#: the tables each study kind reads ([study] always; [sensitivity] is checked by check_sensitivity)
KIND_TABLES = {
    "staging": {"study", "staging"},
    "trajectory": {"study", "vehicle", "aero", "environment", "launch", "phases", "target", "objective",
                   "driver", "guess", "solve", "reference", "sensitivity"},
    "doe": {"study", "doe"},
}
KIND_TABLES["design"] = KIND_TABLES["trajectory"] | {"design"}
#: why a kind does not read a table (the 'allowed' part of the error)
_KIND_READS = {
    "staging": "[study] and [staging] (Ch. 3: payload, Isp, structural ratios and the ΔV)",
    "trajectory": "[study], [vehicle], [launch], [[phases]], [target] and [aero], [environment], [objective], "
                  "[driver], [guess], [solve], [reference], [sensitivity]",
    "design": "the tables of a trajectory study and [design]",
    "doe": "[study] and [doe] (every case is a run of the [doe] base study; settings go in [doe] set or "
           "the factors)",
}


def given(model, name: str) -> bool:
    """Whether the study file (or a ``--set`` override, or its ``[study] base``) sets ``name``."""
    return model is not None and name in model.model_fields_set


def check_tables(study) -> None:
    """No table the study's kind never reads."""
    kind = study.study.kind
    for name in sorted(study.model_fields_set - KIND_TABLES[kind]):
        if name == "sensitivity":
            continue  # check_sensitivity names the kinds that have sensitivities
        raise StudyError(name, f"a {kind} study does not read [{name}]", _KIND_READS[kind])


# --------------------------------------------------------------------------- staging
def check_staging_fields(spec) -> None:
    sw = spec.sweeps
    if sw is not None and given(sw, "points") and sw.delta_v_range is None and sw.payload_range is None:
        raise StudyError("staging.sweeps.points", "is the number of points of the delta_v_range / payload_range "
                         "sweeps (Figs 3.7-3.8), and neither is given",
                         "points with staging.sweeps.delta_v_range or payload_range")


# --------------------------------------------------------------------------- doe
_METHOD_FIELDS = {"factors": "full_factorial", "ranges": "lhs", "samples": "lhs", "seed": "lhs", "cases": "list"}


def check_doe_fields(spec) -> None:
    """Fields of ``[doe]`` that another method reads."""
    for name, method in _METHOD_FIELDS.items():
        if given(spec, name) and spec.method != method:
            raise StudyError(f"doe.{name}", f"is read by method {method}, and the method is {spec.method}",
                             f"method = \"{method}\" with it, or leave it out")
    plot = spec.plot
    for name in ("y", "panels"):
        if name in plot and "x" not in plot:
            raise StudyError(f"doe.plot.{name}", "is used with plot.x (without it the axes come from the factors)",
                             "x with it, or leave it out")


def check_doe_design(study, design) -> None:
    """Checks of ``[doe]`` against its expanded cases: warm starts, marks on the trade plot."""
    from lvmdo.doe.warm import usable
    from lvmdo.reports.doe_report import plot_spec

    spec = study.doe
    if spec.warm_start:
        bad = next((c for c in design.cases if not usable(c.study)), None)
        if bad is not None:
            raise StudyError("doe.warm_start", f"starts trajectory cases of strategy direct without refinement from "
                             f"a solved neighbour, and case {bad.index} is a {bad.study.study.kind} study"
                             + (f" with strategy {bad.study.solve.strategy}" if bad.study.study.kind == "trajectory"
                                else ""), "warm_start = false, or a base of such trajectory cases")
    if spec.marks:
        plot = plot_spec(design, dict(spec.plot), design.base_kind)
        if plot is None or plot["y"] is not None:
            raise StudyError("doe.marks", "are drawn on the z(x) curves, and this design's plot is "
                             + ("none" if plot is None else "a z(x, y) contour plot"),
                             "a design with one numeric axis (plot.x without plot.y), or leave marks out")
