"""The total-Jacobian sparsity of an explicit model from its declared partials (no solves).

OpenMDAO computes the sparsity that its total coloring needs from full total Jacobians: it fills
every declared partial with random numbers in [1, 2) and solves once per design variable entry in
forward mode (1229 solves on Vega LETO, 0.7 of the 0.94 s of its coloring). In an explicit,
serial model each total derivative is then a sum of products of positive numbers along the
paths from the design variable entry to the response entry, so it is non-zero exactly where such
a path exists (``STUDY_COLORING`` relies on the same fact). This module finds those paths
directly: every declared non-zero of every component (its ``rows``/``cols``, or all entries of a
dense subjac) and every connection (with its ``src_indices``) is an edge between entries of the
model's flat output vector, and the pattern is the reachability from the design variable entries
to the response entries, by sparse boolean products until nothing new is reached. Same pattern
entry for entry (tests/test_drivers.py compares it with OpenMDAO's on Delta III, Vega LETO, the
coupled constant and shaped designs and small models); LETO's sparsity then costs milliseconds.

The model must be explicit, serial, without approximated partials and run once at every level
(LinearRunOnce / NonlinearRunOnce, lvmdo's trajectory and design models); anything else (or any
OpenMDAO whose internals this module does not find) keeps OpenMDAO's own computation. With a
DirectSolver, for example, OpenMDAO's sparsity also holds the round-off its LU leaves in entries
that are structurally zero (Dymos's water rocket: 4761 non-zeros against 4672 reachable ones).
A coloring of the reachable pattern is still exact there (its Jacobian equals the uncolored one
to 0.0; OpenMDAO's coloring to 7e-20), but that 7e-20 is enough to move the example's IPOPT path
from its published optimum to 1000 iterations without convergence, so such models keep
OpenMDAO's pattern.
"""
from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sp

_ORIGINAL = None


class NotStructural(Exception):
    """The model is not one whose sparsity follows from its declared partials alone."""


def _source_entries(idx, size: int, src_size: int) -> np.ndarray:
    """Flat, non-negative entries into a source of ``src_size`` entries of a variable of ``size``
    entries: ``idx`` its index array into the flattened source (None: all of it, in order); a
    negative index counts from the source's end, as numpy's."""
    if idx is None:
        return np.arange(size, dtype=np.int64)
    idx = np.asarray(idx, dtype=np.int64).ravel()
    return np.where(idx < 0, idx + src_size, idx)


def _subjac_entries(meta, shape):
    """(rows, cols) of the declared non-zeros of one subjac."""
    if meta.get("dependent") is False:
        return None
    rows, cols = meta.get("rows"), meta.get("cols")
    if rows is not None:
        return np.asarray(rows, dtype=np.int64), np.asarray(cols, dtype=np.int64)
    if meta.get("diagonal"):
        n = np.arange(shape[0], dtype=np.int64)
        return n, n
    sparsity = meta.get("sparsity")
    if sparsity is not None:
        coo = sp.coo_matrix(sparsity)
        return coo.row.astype(np.int64), coo.col.astype(np.int64)
    r, c = np.nonzero(np.ones(shape, dtype=bool))  # dense
    return r.astype(np.int64), c.astype(np.int64)


def _check_model(prob):
    from openmdao.core.component import Component
    from openmdao.core.explicitcomponent import ExplicitComponent
    from openmdao.core.group import Group
    from openmdao.solvers.linear.linear_runonce import LinearRunOnce
    from openmdao.solvers.nonlinear.nonlinear_runonce import NonlinearRunOnce

    model = prob.model
    if prob.comm.size > 1 or model._approx_schemes:
        raise NotStructural("parallel or approximated totals")
    for g in model.system_iter(recurse=True, include_self=True, typ=Group):
        if type(g.linear_solver) is not LinearRunOnce or type(g.nonlinear_solver) is not NonlinearRunOnce:
            # a DirectSolver's LU (or an iterative solver) leaves round-off in entries that are
            # structurally zero, and OpenMDAO's sparsity keeps them: only a pure chain rule is
            # reproduced entry for entry
            raise NotStructural(f"{g.pathname or 'model'}: not LinearRunOnce / NonlinearRunOnce")
    comps = list(model.system_iter(recurse=True, typ=Component))
    for c in comps:
        if not isinstance(c, ExplicitComponent) or c.matrix_free or c._approx_schemes:
            raise NotStructural(f"{c.pathname}: not an explicit component with declared partials")
    return comps


def _output_offsets(model):
    meta = model._var_allprocs_abs2meta["output"]
    offsets, n = {}, 0
    for name, m in meta.items():
        offsets[name] = n
        n += int(m["size"])
    return offsets, n


def _edge_matrix(model, comps, offsets, n):
    """A[i, j] = 1 if flat output entry i depends directly on flat output entry j."""
    from openmdao.utils.indexer import idx_list_to_index_array

    conns = model._conn_global_abs_in2out
    sizes = {k: int(m["size"]) for k, m in model._var_allprocs_abs2meta["output"].items()}
    in_meta = model._var_abs2meta["input"]
    src_entries = {}

    def source_of(wrt):
        hit = src_entries.get(wrt)
        if hit is None:
            src = conns[wrt]
            lst = in_meta[wrt]["src_inds_list"]
            local = _source_entries(idx_list_to_index_array(lst) if lst else None, int(in_meta[wrt]["size"]),
                                    sizes[src])
            hit = src_entries[wrt] = offsets[src] + local
        return hit

    rows, cols = [], []
    for c in comps:
        c_inputs = c._var_abs2meta["input"]
        for (of, wrt), meta in c._subjacs_info.items():
            if wrt not in c_inputs or of not in offsets:
                continue  # d(output)/d(output) of an explicit component: the identity
            e = _subjac_entries(meta, meta["shape"])
            if e is None or e[0].size == 0:
                continue
            r, k = e
            rows.append(offsets[of] + r)
            cols.append(source_of(wrt)[k])
    r = np.concatenate(rows) if rows else np.zeros(0, np.int64)
    k = np.concatenate(cols) if cols else np.zeros(0, np.int64)
    A = sp.csr_matrix((np.ones(r.size, dtype=np.float64), (r, k)), shape=(n, n))
    A.sum_duplicates()
    A.data[:] = 1.0
    return A


def _entries(model, metas, offsets):
    """Flat output entries of each response / design variable, in order."""
    out_meta = model._var_allprocs_abs2meta["output"]
    out = []
    for m in metas.values():
        src, indexer = m["source"], m.get("indices")
        idx = None if indexer is None else indexer.as_array(flat=True)
        out.append(offsets[src] + _source_entries(idx, int(m["size"]), int(out_meta[src]["size"])))
    return np.concatenate(out) if out else np.zeros(0, np.int64)


def total_sparsity(prob, of: dict, wrt: dict) -> sp.coo_matrix:
    """Boolean (len(of entries), len(wrt entries)) pattern of the total Jacobian."""
    comps = _check_model(prob)
    model = prob.model
    offsets, n = _output_offsets(model)
    A = _edge_matrix(model, comps, offsets, n)
    cols = _entries(model, wrt, offsets)
    rows = _entries(model, of, offsets)
    X0 = sp.csr_matrix((np.ones(cols.size), (cols, np.arange(cols.size))), shape=(n, cols.size))
    X = X0
    for _ in range(n + 1):  # a path has at most n edges; it ends long before (the model's depth)
        Y = (A @ X + X0).tocsr()
        Y.data[:] = 1.0
        if Y.nnz == X.nnz:  # X ⊆ Y by construction, so equal counts mean equal patterns
            break
        X = Y
    J = X[rows, :].tocoo()
    return sp.coo_matrix((np.ones(J.nnz, dtype=bool), (J.row, J.col)), shape=J.shape)


def structural_get_total_jac_sparsity(prob, num_full_jacs=3, tol=1e-25, orders=None, setup=False,
                                      run_model=False, of=None, wrt=None, driver=None):
    """``openmdao.utils.coloring._get_total_jac_sparsity`` from the declared partials when the
    model allows it (same return values), else OpenMDAO's own."""
    args = dict(num_full_jacs=num_full_jacs, tol=tol, orders=orders, setup=setup,
                run_model=run_model, of=of, wrt=wrt, driver=driver)
    if setup or not isinstance(of, dict) or not isinstance(wrt, dict) or driver is False:
        return _ORIGINAL(prob, **args)
    t0 = time.perf_counter()
    try:
        J = total_sparsity(prob, of, wrt)
    except (NotStructural, KeyError, AttributeError, TypeError, ValueError):
        return _ORIGINAL(prob, **args)
    if driver is None:
        driver = prob.driver
        driver._con_subjacs = {}
    if run_model and not prob._computing_coloring:
        prob.run_model(reset_iter_counts=False)
    if driver:
        driver._total_jac = None
    spmeta = {"tol": tol, "orders": orders, "good_tol": None, "nz_matches": 1, "n_tested": 1,
              "J_shape": J.shape, "class": type(prob).__name__,
              "pathname": prob._metadata["pathname"], "nz_entries": int(J.nnz),
              "num_full_jacs": 0, "sparsity_time": time.perf_counter() - t0, "type": "total",
              "method": "lvmdo structural (declared partials)"}
    return J, spmeta


def install() -> bool:
    """Route OpenMDAO's total sparsity through :func:`structural_get_total_jac_sparsity`
    (idempotent); returns whether it is in place."""
    global _ORIGINAL
    from openmdao.utils import coloring

    current = getattr(coloring, "_get_total_jac_sparsity", None)
    if current is structural_get_total_jac_sparsity:
        return True
    if current is None:
        return False
    _ORIGINAL = current
    coloring._get_total_jac_sparsity = structural_get_total_jac_sparsity
    return True
