"""Mesh refinement of a solved trajectory problem (``[solve] refine_iterations``, ``refine_tolerance``).

Solve, estimate the collocation error of every phase, refine the grid of the phases above
the tolerance, re-solve from the previous solution, and so on; every pass is recorded in
``tp.settings["refinement"]`` (JSON-serialisable) for the summary and the report.

Dymos pieces used (dymos 1.15.1, ``dymos.grid_refinement``):

* :func:`dymos.grid_refinement.error_estimation.check_error`: for each segment, the states are
  interpolated onto a grid one order higher, the ODE is evaluated there and integrated by
  quadrature from the segment's first node; the error estimate is
  ``max |x_quadrature - x_interpolated| / (1 + max |x|)`` over the segment's nodes and all
  states (Eq. 20-21 of Patterson, Hager & Rao 2015, the hp method's reference).
* :class:`dymos.grid_refinement.hp_adaptive.hp_adaptive.HPAdaptive` (what
  ``dm.run_problem(refine_method="hp")`` uses): the new segment ends and orders of the phases
  above the tolerance -- first pass: order + 3 in every segment above it; later passes: a
  higher order where the solution is smooth, else the segment split (Patterson et al. 2015).
  Merging segments and lowering orders are disabled (``min_order = max_order``): in dymos
  1.15.1 both fail for vector states such as r, v (shape (3,)) -- a broadcast error in the
  merge test, an ambiguous array truth value in the order reduction -- and a grid that only
  grows also keeps the thrust-table knots of :func:`lvmdo.trajectory.phases.segment_ends`.

What this does differently from ``dm.run_problem``'s loop (``_refine_iter``):

* The error of the *last* grid is estimated too (Dymos stops after the last solve without
  checking it), so "tolerance met" is known for the grid actually reported.
* One refinement object per phase, advanced only when that phase is refined: HPAdaptive's
  later iterations need the phase's history from an earlier one (``parent_seg_map``), which a
  shared object lacks for a phase first refined in its second pass.
* Every phase (not only the refined ones) and every other design variable (payload mass,
  phase times) is restored after ``prob.setup()``: a re-setup resets all values to their
  defaults, and a fixed phase duration would silently become 1 s.  States and controls are
  moved onto the new grid by evaluating the old segments' Lagrange polynomials at the new
  nodes (exact for the collocation solution; ``Phase.load_case`` interpolates linearly).
* Path constraints at the unique nodes (:func:`lvmdo.trajectory.phases.add_unique_path_constraint`)
  carry node indices of the grid they were built on; they are re-indexed for the new grid.
* Colorings: a total coloring belongs to one grid.  The coloring cache
  (:mod:`lvmdo.drivers.coloring_cache`) is consulted and filled for every grid; the
  caller must not store the run directory's coloring under the first grid's key afterwards
  (``tp.settings["refinement"]`` present means refine has done the storing).
"""
from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
from dymos.grid_refinement.error_estimation import check_error
from dymos.grid_refinement.hp_adaptive.hp_adaptive import HPAdaptive
from dymos.utils.lagrange import lagrange_matrices
from openmdao.api import Group

from lvmdo.drivers import coloring_cache
from lvmdo.drivers.study_driver import STUDY_COLORING
from lvmdo.trajectory.phases import node_value_indices, unique_path_nodes

__all__ = ["refine", "phase_errors", "METHODS"]

METHODS = ("hp",)


def _phases(tp) -> dict:
    """Dymos phase path -> phase, in flight order (the keys ``check_error`` returns)."""
    return {tp.phase(n).pathname: tp.phase(n) for n in tp.phase_names}


def _grid_info(phase) -> dict:
    gd = phase.options["transcription"].grid_data
    return {"segments": int(gd.num_segments),
            "orders": [int(o) for o in np.atleast_1d(gd.transcription_order)],
            "nodes": int(gd.num_nodes),
            "segment_ends": [float(e) for e in gd.segment_ends]}


def phase_errors(tp) -> dict:
    """Dymos's error estimate of every phase on its current grid: phase path -> check_error
    result (``max_rel_error`` per segment, ``need_refinement`` per segment, ...)."""
    return check_error(_phases(tp))


def _nlp_info(driver, failed, wall: float) -> dict:
    res = getattr(driver, "result", None)
    status = getattr(res, "status", None)
    if status is None:  # drivers without IpoptDriver's result: the failure flag only
        ok = not (failed if isinstance(failed, bool) else not getattr(failed, "success", True))
        status = "optimal" if ok else "not_converged"
    try:
        obj = [float(np.asarray(v).ravel()[0]) for v in driver.get_objective_values(driver_scaling=False).values()]
    except Exception:  # a driver without objective values: the record stays without it
        obj = []
    return {"status": str(status), "iterations": int(getattr(res, "iter_count", 0) or 0),
            "wall_time": float(wall), "objective": obj[0] if obj else None}


def _failed(out) -> bool:
    return out if isinstance(out, bool) else not getattr(out, "success", True)


# ------------------------------------------------------------------ moving a solution to a new grid
def _snapshot(prob, phase) -> dict:
    """What is needed to put the phase's solution on another grid (read before refinement)."""
    path = phase.pathname
    t = np.asarray(prob.get_val(f"{path}.timeseries.time", units="s")).ravel()
    data = {"grid": phase.options["transcription"].grid_data, "t0": float(t[0]),
            "duration": float(t[-1] - t[0]), "states": {}, "controls": {}, "parameters": {}}
    for name, opt in phase.state_options.items():
        data["states"][name] = (np.asarray(prob.get_val(f"{path}.timeseries.{name}", units=opt["units"])),
                                opt["units"])
    for name, opt in phase.control_options.items():
        data["controls"][name] = (np.asarray(prob.get_val(f"{path}.timeseries.{name}", units=opt["units"])),
                                  opt["units"])
    for name, opt in phase.parameter_options.items():
        data["parameters"][name] = (np.asarray(prob.get_val(f"{path}.parameter_vals:{name}",
                                                            units=opt["units"]))[0, ...], opt["units"])
    return data


def transfer_matrix(old_grid, new_grid) -> np.ndarray:
    """(new nodes × old nodes) matrix evaluating the old grid's segment polynomials (Lagrange
    through each segment's nodes) at the new grid's nodes, both in phase time τ ∈ [-1, 1]."""
    ends = np.asarray(old_grid.segment_ends, dtype=float)
    seg_idx = old_grid.subset_segment_indices["all"]
    new_tau = np.asarray(new_grid.node_ptau, dtype=float)
    # the old segment of each new node: the one holding the new segment's midpoint (exact for
    # splits and order changes; for a merged segment, the one holding the node itself)
    new_seg_of_node = np.repeat(np.arange(new_grid.num_segments), new_grid.subset_num_nodes_per_segment["all"])
    new_ends = np.asarray(new_grid.segment_ends, dtype=float)
    mid = 0.5 * (new_ends[:-1] + new_ends[1:])[new_seg_of_node]
    k_mid = np.clip(np.searchsorted(ends, mid, side="right") - 1, 0, len(ends) - 2)
    k_node = np.clip(np.searchsorted(ends, new_tau, side="right") - 1, 0, len(ends) - 2)
    spans_old = (new_ends[1:] - new_ends[:-1])[new_seg_of_node] > (ends[k_mid + 1] - ends[k_mid]) * (1 + 1e-12)
    k_of = np.where(spans_old, k_node, k_mid)
    M = np.zeros((new_grid.num_nodes, old_grid.num_nodes))
    for k in np.unique(k_of):
        i0, i1 = seg_idx[k]
        rows = np.where(k_of == k)[0]
        stau = 2.0 * (new_tau[rows] - ends[k]) / (ends[k + 1] - ends[k]) - 1.0
        L, _ = lagrange_matrices(np.asarray(old_grid.node_stau[i0:i1]), stau)
        M[np.ix_(rows, np.arange(i0, i1))] = L
    return M


def _restore_phase(phase, snap):
    """Set the phase (after setup on its new grid) from a :func:`_snapshot` of the old grid."""
    gd = phase.options["transcription"].grid_data
    M = transfer_matrix(snap["grid"], gd)
    phase.set_time_val(initial=snap["t0"], duration=snap["duration"], units="s")
    sidx = gd.subset_node_indices["state_input"]
    for name, (vals, units) in snap["states"].items():
        new = np.einsum("ij,j...->i...", M, vals)
        phase.set_val(f"states:{name}", new[sidx], units=units)
    cidx = gd.subset_node_indices["control_input"]
    for name, (vals, units) in snap["controls"].items():
        new = np.einsum("ij,j...->i...", M, vals)
        phase.set_val(f"controls:{name}", new[cidx], units=units)
    for name, (val, units) in snap["parameters"].items():
        phase.set_parameter_val(name, val, units=units)


def _reindex_unique_path_constraints(phase, old_grid):
    """Re-index the phase's unique-node path constraints (``timeseries.*`` with node indices)
    for the phase's new grid; an indexed timeseries constraint that is not a unique-node one
    is an error (its meaning on the new grid is unknown)."""
    tx = phase.options["transcription"]
    ends_old = old_grid.subset_node_indices["segment_ends"]
    old_unique = np.setdiff1d(np.arange(old_grid.num_nodes), ends_old[1:-1:2])
    new_unique = unique_path_nodes(tx)
    for name, meta in list(phase._static_responses.items()):
        if not name.startswith("timeseries.") or meta.get("indices") is None or meta["type"] != "con":
            continue
        idx = np.asarray(meta["indices"].as_array()).ravel()
        width = max(len(idx) // len(old_unique), 1)  # values per node (a polygon's projections)
        if not np.array_equal(idx, node_value_indices(old_unique, width)):
            raise RuntimeError(f"{phase.pathname}: constraint {name} has node indices that are not the "
                               "unique nodes of its grid; cannot re-index it for grid refinement")
        del phase._static_responses[name]
        phase._responses.pop(name, None)  # the previous setup's copy; rebuilt from the static ones
        kw = {k: meta[k] for k in ("lower", "upper", "equals", "ref", "ref0", "adder", "scaler",
                                   "linear", "units") if meta.get(k) is not None}
        phase.add_constraint(name, indices=node_value_indices(new_unique, width), flat_indices=True, **kw)



def _reset_src_indices(model):
    """Forget the source shapes that connections' ``src_indices`` were resolved against.

    A connection such as ``src_indices=om.slicer[-1:, :]`` from a phase timeseries is resolved
    to node indices of the grid at the first setup, and OpenMDAO 3.45 keeps the resolved
    sub-indexers of a multi-dimensional index across a re-setup: after refinement the orbit
    elements would read an interior node (measured: Delta III's orbit input became node 11 of
    18).  Clearing the cached shapes makes the next setup resolve them on the new grid."""
    def clear(idx):
        if idx is None:
            return
        for attr in ("_src_shape", "_dist_shape", "_shaped_inst"):
            if hasattr(idx, attr):
                setattr(idx, attr, None)
        for sub in getattr(idx, "_idx_list", None) or ():
            clear(sub)

    for group in model.system_iter(include_self=True, recurse=True, typ=Group):
        for _src, idx in group._static_manual_connections.values():
            clear(idx)


def _design_values(prob) -> dict:
    """Value of every design variable's source that is not a phase's state or control."""
    out = {}
    for name, meta in prob.driver._designvars.items():
        src = meta.get("source", name)
        if ".states:" in src or ".controls:" in src:
            continue
        out[src] = np.array(prob.get_val(src), copy=True)
    return out


# ------------------------------------------------------------------ coloring
def _use_dynamic_coloring(driver):
    """After a grid change the previous (fixed) coloring no longer fits: compute a new one."""
    info = getattr(driver, "_coloring_info", None)
    if info is not None and (info.static is not None or info.dynamic):
        info.static = None

        driver.declare_coloring(**STUDY_COLORING)  # dynamic, and forgets the previous grid's coloring


def _computed_coloring(driver) -> bool:
    """True if the last solve computed its coloring (dynamic), False if it used a fixed one."""
    info = getattr(driver, "_coloring_info", None)
    return info is not None and info.static is None and bool(info.dynamic)


def _coloring_root(prob, workdir: Path) -> Path:
    """Where the coloring of the current grid was written (the problem's coloring_files)."""
    d = Path(prob.get_outputs_dir()) / "coloring_files"
    return d if d.is_dir() else workdir


# ------------------------------------------------------------------ the loop
def refine(study, tp, method: str = "hp", initial=None):
    """Solve ``tp`` (set up, with its guess), then refine its grid up to
    ``study.solve.refine_iterations`` times with tolerance ``study.solve.refine_tolerance``.

    ``initial``: the return value of an initial solve already run on ``tp.prob`` (e.g. by a
    strategy); None runs ``prob.run_driver()`` first.  Returns what the last
    ``prob.run_driver()`` returned.  Records ``tp.settings["refinement"]``: one dict per
    solved grid (pass 0 = the study's grid) with the NLP status/iterations/wall time of the
    solve and, per phase, the segments, orders, nodes, segment ends, Dymos's error estimate
    per segment and its maximum, and whether the tolerance is met.
    """
    if method not in METHODS:
        raise ValueError(f"refinement method must be one of {METHODS}")

    prob = tp.prob
    tol = float(study.solve.refine_tolerance)
    n_max = int(study.solve.refine_iterations)
    phases = _phases(tp)
    for ph in phases.values():
        ph.set_refine_options(refine=True, tol=tol)
        ph.set_refine_options(min_order=ph.refine_options["max_order"])  # no merging / order reduction
    refiners = {p: HPAdaptive({p: ph}) for p, ph in phases.items()}
    n_refined = {p: 0 for p in phases}
    passes = []
    tp.settings["refinement"] = passes
    workdir = Path(os.environ.get("OPENMDAO_WORKDIR", "."))

    t0 = time.perf_counter()
    out = prob.run_driver() if initial is None else initial
    wall = time.perf_counter() - t0
    for i in range(n_max + 1):
        nlp = _nlp_info(prob.driver, out, wall)
        errors = phase_errors(tp)
        rows = []
        for path, ph in phases.items():
            err = np.asarray(errors[path]["max_rel_error"], dtype=float)
            rows.append(dict(phase=ph.name, **_grid_info(ph), max_error=float(err.max()),
                             segment_errors=[float(e) for e in err], tolerance=tol,
                             tolerance_met=bool(err.max() <= tol)))
        passes.append({"pass": i, "method": method, "nlp": nlp, "phases": rows,
                       "tolerance_met": all(r["tolerance_met"] for r in rows)})
        need = [p for p in phases if np.any(errors[p]["need_refinement"])]
        if not need or i == n_max:
            break
        # new grids for the phases above the tolerance
        snaps = {p: _snapshot(prob, ph) for p, ph in phases.items()}
        design = _design_values(prob)
        if i == 0 and _computed_coloring(prob.driver):  # the study grid's coloring, for later runs
            coloring_cache.store(prob, coloring_cache.structure_key(prob), _coloring_root(prob, workdir))
        for p in need:
            n_refined[p] += 1
            refiners[p].refine({p: errors[p]}, n_refined[p])
            _reindex_unique_path_constraints(phases[p], snaps[p]["grid"])
        _reset_src_indices(prob.model)
        _use_dynamic_coloring(prob.driver)
        prob.setup(force_alloc_complex=False)
        prob.final_setup()
        for p, ph in phases.items():
            _restore_phase(ph, snaps[p])
        for src, val in design.items():
            if np.size(prob.get_val(src)) == np.size(val):
                prob.set_val(src, val)
        key, hit = coloring_cache.use_cached(prob)
        t0 = time.perf_counter()
        out = prob.run_driver(case_prefix=f"refine_{i + 1}_")
        wall = time.perf_counter() - t0
        if not hit:
            coloring_cache.store(prob, key, _coloring_root(prob, workdir))
    return out
