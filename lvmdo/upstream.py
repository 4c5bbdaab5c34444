"""lvmdo's speed-ups of OpenMDAO and Dymos internals: contained, version-gated, restorable.

Three patches, none of which changes a number (each one's docstring says why, and tests compare
with OpenMDAO's and Dymos's own code); docs/upstream.md has each one as an upstream proposal with
its measured gain:

- ``dymos_kron``: Dymos's ``ControlInterpComp`` linearizes without rebuilding the Kronecker
  products of its constant matrices (:func:`memo_kron`);
- ``colored_scatter``: OpenMDAO scatters the solutions of one color into the total Jacobian in
  one assignment (:func:`fast_simul_coloring_jac_setter`);
- ``structural_sparsity``: the total sparsity behind the coloring comes from the declared
  partials and connections, without solves (:func:`structural_get_total_jac_sparsity`).

Nothing is patched when lvmdo is imported. :func:`speedups` puts the applicable patches in place
for the duration of a ``with`` block and restores OpenMDAO's and Dymos's originals on leaving the
outermost one (nesting is counted). lvmdo's problem builder makes a :class:`SpeedupsProblem`,
whose ``final_setup``, ``run_model``, ``run_driver`` and ``compute_totals`` run inside it; a
user who builds an ``om.Problem`` of their own from lvmdo's model opts in with
``with lvmdo.upstream.speedups(): prob.run_driver()``. While a block is open the patches are
process-wide (they replace module and class attributes), so other threads see them too.

A patch is applicable only if

1. the speed-ups are not switched off (environment ``LVMDO_NO_SPEEDUPS=1``: :func:`enabled`);
2. the version of the package it patches is in the range it was checked against
   (``Patch.checked``: OpenMDAO 3.45.x, Dymos 1.15.x, the versions lvmdo's tests ran with);
3. the source of what it replaces (or, for Dymos, of the whole module whose use of the
   products makes the memo exact) has the sha256 of the checked one, so that a patch release
   that changes the meaning of the replaced code keeps its own code.

Otherwise OpenMDAO's and Dymos's own code runs and the reason is logged once, at INFO, on the
``lvmdo.upstream`` logger; :func:`status` lists every patch with its state. Within an applicable
patch the runtime fallbacks stay (reverse mode or MPI for the scatter; a model that is not
explicit and run once for the structural sparsity).
"""
from __future__ import annotations

import hashlib
import importlib
import inspect
import logging
import os
import re
import threading
import time
import types
import weakref
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Callable, NamedTuple

import numpy as np
import openmdao.api as om
import scipy.sparse as sp
from openmdao.core.component import Component

log = logging.getLogger(__name__)

#: environment variable that switches every speed-up off (``1``)
ENV_OFF = "LVMDO_NO_SPEEDUPS"


def enabled() -> bool:
    """False when the environment says ``LVMDO_NO_SPEEDUPS=1`` (read at every :func:`speedups`)."""
    return os.environ.get(ENV_OFF, "").strip() in ("", "0")


def _release(version: str) -> tuple[int, ...]:
    """(major, minor, micro) of a version string such as ``3.45.1`` or ``1.16.0.dev0``."""
    m = re.match(r"(\d+)(?:\.(\d+))?(?:\.(\d+))?", version)
    if m is None:
        raise ValueError(f"unreadable version {version!r}")
    return tuple(int(g or 0) for g in m.groups())


def _sha256(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


@dataclass(eq=False)
class Patch:
    """One replacement of an attribute of OpenMDAO or Dymos.

    ``owner`` is ``"module"`` or ``"module:Class"``; its ``attribute`` is replaced by
    ``make(original)`` while installed. ``checked`` is the [low, high) range of
    ``package.__version__`` (major, minor) it was checked against, ``sha256`` the hashes of
    ``source(owner, original)`` it knows.
    """

    name: str
    package: str
    checked: tuple[tuple[int, int], tuple[int, int]]
    owner: str
    attribute: str
    sha256: frozenset
    source: Callable[[Any, Any], str]
    make: Callable[[Any], Any]
    summary: str = ""
    original: Any = None  # the replaced attribute (kept after uninstall: the replacement's fallback)
    _installed: Any = None
    _source_checked: Any = None  # (object, known hashes, reason): hashing a source costs ~ms

    def checked_range(self) -> str:
        (a, b), (c, d) = self.checked
        if (c, d) == (a, b + 1):
            return f"{self.package} {a}.{b}.x"
        return f"{self.package} >={a}.{b},<{c}.{d}"

    def _owner_object(self):
        # imported here, after the version gate: the owners are private modules of OpenMDAO and
        # Dymos that another version may not have
        module, _, cls = self.owner.partition(":")
        obj = importlib.import_module(module)
        return getattr(obj, cls) if cls else obj

    def check(self) -> str | None:
        """Why this patch cannot be installed now (None: it can, or it is in place)."""
        version = importlib.import_module(self.package).__version__
        low, high = self.checked
        if not (low <= _release(version)[:2] < high):
            return f"{self.package} {version} is outside the checked range ({self.checked_range()})"
        try:
            owner = self._owner_object()
            current = getattr(owner, self.attribute)
        except (ImportError, AttributeError) as exc:
            return f"{self.owner}.{self.attribute} not found ({exc})"
        if current is self._installed and current is not None:
            return None
        memo = self._source_checked
        if memo is not None and memo[0] is current and memo[1] == self.sha256:
            return memo[2]  # the same object as last time: its source has not changed
        try:
            digest = _sha256(self.source(owner, current))
        except (OSError, TypeError) as exc:
            reason = f"source of {self.owner}.{self.attribute} unavailable ({exc})"
        else:
            reason = None if digest in self.sha256 else \
                f"source of {self.owner}.{self.attribute} differs from the checked one (sha256 {digest[:12]})"
        self._source_checked = (current, self.sha256, reason)
        return reason

    @property
    def active(self) -> bool:
        if self._installed is None:
            return False
        try:
            return getattr(self._owner_object(), self.attribute) is self._installed
        except (ImportError, AttributeError):
            return False

    def install(self) -> bool:
        """Put the replacement in place if :meth:`check` allows it; returns whether it is."""
        if self.active:
            return True
        reason = self.check()
        if reason is not None:
            _log_once(self.name, f"skipped: {reason}; {self.package}'s own code runs")
            return False
        owner = self._owner_object()
        self.original = getattr(owner, self.attribute)
        self._installed = self.make(self.original)
        setattr(owner, self.attribute, self._installed)
        return True

    def uninstall(self) -> None:
        """Put the original back (if what is there is still this patch's replacement)."""
        if self._installed is None:
            return
        owner = self._owner_object()
        if getattr(owner, self.attribute) is self._installed:
            setattr(owner, self.attribute, self.original)
        else:
            log.warning("lvmdo.upstream %s: %s.%s was replaced by someone else meanwhile; left as it is",
                        self.name, self.owner, self.attribute)
        self._installed = None


_LOGGED: set = set()


def _log_once(name: str, message: str) -> None:
    if (name, message) not in _LOGGED:
        _LOGGED.add((name, message))
        log.info("lvmdo.upstream %s %s", name, message)


# ---------------------------------------------------------------------------------------------
# dymos_kron
# ---------------------------------------------------------------------------------------------
#
# ``ControlInterpComp.compute_partials`` (Dymos 1.15) rebuilds ``sp.kron(D, sp.eye(size))`` of
# its constant differentiation matrices at every linearization, twice per control, to scale it
# by 1/(dt/dτ). After the fused ODE that rebuild was the largest single cost of a linearization:
# Vega PEO, eight ControlInterpComps, 15.7 of 24.2 ms per total Jacobian (load ~6), 70 % of it in
# ``scipy.sparse.kron`` (cProfile). :func:`memo_kron` computes the Kronecker product of a matrix
# with an identity once per matrix and returns the same (never mutated: the module only reads it,
# via ``.multiply``, ``.dot``, ``sp.find`` and ``.nonzero``, which the sha256 of its source pins)
# result afterwards; any other product goes to ``scipy.sparse.kron``. Dymos's module sees it
# through its ``sp`` name only; the rest of SciPy is untouched. Measured: PEO's eight
# ControlInterpComps 15.7 -> 5.5 ms per total Jacobian, the linearization 24.2 -> 17.5 ms (load ~7).

_KRON_CACHE: dict = {}


def _identity_size(b) -> int | None:
    """k if ``b`` is a k×k sparse identity as ``sp.eye(k)`` makes it (DIA, one unit diagonal)."""
    if not sp.issparse(b) or b.format != "dia" or b.shape[0] != b.shape[1]:
        return None
    offsets = np.asarray(b.offsets)
    if offsets.shape != (1,) or offsets[0] != 0 or not np.all(b.data == 1.0):
        return None
    return b.shape[0]


def memo_kron(a, b, format=None):
    """``scipy.sparse.kron(a, b, format)``, computed once per (a, identity size, format) when
    ``b`` is an identity and ``a`` a sparse or numpy matrix (kept by weak reference: the entry goes
    with ``a``)."""
    k = _identity_size(b)
    if k is None or not (sp.issparse(a) or isinstance(a, np.ndarray)):
        return sp.kron(a, b, format=format)
    key = (id(a), k, format)
    hit = _KRON_CACHE.get(key)
    if hit is not None and hit[0]() is a:
        return hit[1]
    out = sp.kron(a, b, format=format)
    _KRON_CACHE[key] = (weakref.ref(a, lambda _ref, key=key: _KRON_CACHE.pop(key, None)), out)
    return out


def _kron_proxy(original):
    """A ``scipy.sparse`` for Dymos's module whose ``kron`` is :func:`memo_kron`."""
    if original is not sp:
        raise TypeError("control_comp.sp is not scipy.sparse")
    proxy = types.ModuleType("scipy.sparse (lvmdo.upstream dymos_kron)")
    proxy.__dict__.update(sp.__dict__)
    proxy.kron = memo_kron
    return proxy


def _module_source(owner, current) -> str:
    if current is not sp:  # someone else's scipy.sparse: not the module this patch was checked with
        raise TypeError("control_comp.sp is not scipy.sparse")
    return inspect.getsource(owner)


DYMOS_KRON = Patch(
    name="dymos_kron", package="dymos", checked=((1, 15), (1, 16)),
    owner="dymos.transcriptions.common.control_comp", attribute="sp",
    # sha256 of dymos/transcriptions/common/control_comp.py of Dymos 1.15.1
    sha256=frozenset({"b6a803e70da4682491ff34b807e6e3a8d7181574c9b2e9d46eaaef39bc53f59a"}),
    source=_module_source, make=_kron_proxy,
    summary="ControlInterpComp's Kronecker products with an identity computed once per matrix")


# ---------------------------------------------------------------------------------------------
# colored_scatter
# ---------------------------------------------------------------------------------------------
#
# OpenMDAO's ``_TotalJacInfo.simul_coloring_jac_setter`` writes the solution of one color into
# the dense total Jacobian column by column, a Python loop of fancy-indexed assignments (~90
# columns per color on Vega PEO): 38 of 215 ms of one total Jacobian (cProfile, load ~7). In
# forward mode on one process every column ``i`` of the color receives ``reduced_derivs[rows_i]``
# at rows ``rows_i``, so the whole color is one assignment ``J[rows, cols] = reduced_derivs[rows]``
# with the concatenated (rows, cols), computed once per color. Reverse mode and MPI keep
# OpenMDAO's own code.


def fast_simul_coloring_jac_setter(self, inds, mode, meta):
    """``simul_coloring_jac_setter`` with the forward, one-process case as one assignment."""
    if mode != "fwd" or self.comm.size > 1:
        return COLORED_SCATTER.original(self, inds, mode, meta)
    deriv_idxs, jac_idxs, _ = self.sol2jac_map[mode]
    deriv_val = self.output_vec[mode].asarray()
    if self.jac_scratch is None:
        reduced_derivs = deriv_val[deriv_idxs]
    else:
        reduced_derivs = self.jac_scratch[mode][-1]
        reduced_derivs[:] = 0.0
        reduced_derivs[jac_idxs] = deriv_val[deriv_idxs]
    cache = self.__dict__.setdefault("_lvmdo_color_scatter", {})
    key = tuple(inds)
    hit = cache.get(key)
    if hit is None:
        row_col_map = self.simul_coloring.get_row_col_map(mode)
        rows = [np.asarray(row_col_map[i], dtype=np.intp) for i in inds]
        cols = [np.full(len(r), i, dtype=np.intp) for r, i in zip(rows, inds)]
        hit = cache[key] = (np.concatenate(rows) if rows else np.zeros(0, np.intp),
                            np.concatenate(cols) if cols else np.zeros(0, np.intp))
    rows, cols = hit
    self.J[rows, cols] = reduced_derivs[rows]


def _function_source(owner, current) -> str:
    return inspect.getsource(current)


COLORED_SCATTER = Patch(
    name="colored_scatter", package="openmdao", checked=((3, 45), (3, 46)),
    owner="openmdao.core.total_jac:_TotalJacInfo", attribute="simul_coloring_jac_setter",
    # sha256 of the setter's source in OpenMDAO 3.45.1
    sha256=frozenset({"8fa996479973963d6d5801f8b618410af01833695b2026491998fabce8aac3fc"}),
    source=_function_source, make=lambda original: fast_simul_coloring_jac_setter,
    summary="colored total derivatives scattered into the total Jacobian one assignment per color")


# ---------------------------------------------------------------------------------------------
# structural_sparsity
# ---------------------------------------------------------------------------------------------
#
# OpenMDAO computes the sparsity that its total coloring needs from full total Jacobians: it
# fills every declared partial with random numbers in [1, 2) and solves once per design variable
# entry in forward mode (1229 solves on Vega LETO, 0.7 of the 0.94 s of its coloring). In an
# explicit, serial model each total derivative is then a sum of products of positive numbers
# along the paths from the design variable entry to the response entry, so it is non-zero exactly
# where such a path exists (``STUDY_COLORING`` relies on the same fact). :func:`total_sparsity`
# finds those paths directly: every declared non-zero of every component (its ``rows``/``cols``,
# or all entries of a dense subjac) and every connection (with its ``src_indices``) is an edge
# between entries of the model's flat output vector, and the pattern is the reachability from the
# design variable entries to the response entries, by sparse boolean products until nothing new
# is reached. Same pattern entry for entry (tests/integration/test_drivers.py compares it with OpenMDAO's on
# Delta III, Vega LETO, the coupled constant and shaped designs and small models); its cost
# 0.55-1.35 s -> 8-16 ms (Delta III ... PEO).
#
# The model must be explicit, serial, without approximated partials and run once at every level
# (LinearRunOnce / NonlinearRunOnce, lvmdo's trajectory and design models); anything else (or a
# model whose OpenMDAO internals it does not find) keeps OpenMDAO's own computation. With a
# DirectSolver, for example, OpenMDAO's sparsity also holds the round-off its LU leaves in entries
# that are structurally zero (Dymos's water rocket: 4761 non-zeros against 4672 reachable ones).
# A coloring of the reachable pattern is still exact there (its Jacobian equals the uncolored one
# to 0.0; OpenMDAO's coloring to 7e-20), but that 7e-20 is enough to move the example's IPOPT
# path from its published optimum to 1000 iterations without convergence, so such models keep
# OpenMDAO's pattern.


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
    model = prob.model
    if prob.comm.size > 1 or model._approx_schemes:
        raise NotStructural("parallel or approximated totals")
    for g in model.system_iter(recurse=True, include_self=True, typ=om.Group):
        if type(g.linear_solver) is not om.LinearRunOnce or type(g.nonlinear_solver) is not om.NonlinearRunOnce:
            # a DirectSolver's LU (or an iterative solver) leaves round-off in entries that are
            # structurally zero, and OpenMDAO's sparsity keeps them: only a pure chain rule is
            # reproduced entry for entry
            raise NotStructural(f"{g.pathname or 'model'}: not LinearRunOnce / NonlinearRunOnce")
    comps = list(model.system_iter(recurse=True, typ=Component))
    for c in comps:
        if not isinstance(c, om.ExplicitComponent) or c.matrix_free or c._approx_schemes:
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
    # openmdao.utils.indexer is a module this patch reads only once the version gate passed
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
    """Boolean (len(of entries), len(wrt entries)) pattern of the total Jacobian from the declared
    partials (raises :class:`NotStructural` for a model it does not cover)."""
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
    model allows it (same return values, same side effects on the driver), else OpenMDAO's own."""
    args = dict(num_full_jacs=num_full_jacs, tol=tol, orders=orders, setup=setup,
                run_model=run_model, of=of, wrt=wrt, driver=driver)
    original = STRUCTURAL_SPARSITY.original
    if setup or not isinstance(of, dict) or not isinstance(wrt, dict) or driver is False:
        return original(prob, **args)
    t0 = time.perf_counter()
    try:
        J = total_sparsity(prob, of, wrt)
    except (NotStructural, KeyError, AttributeError, TypeError, ValueError):
        return original(prob, **args)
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


STRUCTURAL_SPARSITY = Patch(
    name="structural_sparsity", package="openmdao", checked=((3, 45), (3, 46)),
    owner="openmdao.utils.coloring", attribute="_get_total_jac_sparsity",
    # sha256 of _get_total_jac_sparsity's source in OpenMDAO 3.45.1 (the replacement reproduces
    # its side effects on the driver and its return values)
    sha256=frozenset({"9b77dfec054376f1da912070915cad61a5740d5981d7678ee2fe7fc9c81b96f9"}),
    source=_function_source, make=lambda original: structural_get_total_jac_sparsity,
    summary="total sparsity of the coloring from the declared partials, without solves")

#: every patch, in installation order
PATCHES = (DYMOS_KRON, COLORED_SCATTER, STRUCTURAL_SPARSITY)


# ---------------------------------------------------------------------------------------------
# scope
# ---------------------------------------------------------------------------------------------

_LOCK = threading.RLock()
_DEPTH = 0
_IN_PLACE: list = []


@contextmanager
def speedups():
    """Install the applicable patches for the ``with`` block; the outermost block restores the
    originals on exit (an inner one only counts). With ``LVMDO_NO_SPEEDUPS=1`` at the outermost
    entry nothing is installed."""
    global _DEPTH
    with _LOCK:
        if _DEPTH == 0:
            if enabled():
                _IN_PLACE[:] = [p for p in PATCHES if p.install()]
            else:
                _log_once("(all patches)", f"switched off ({ENV_OFF}=1); OpenMDAO's and Dymos's own code runs")
        _DEPTH += 1
    try:
        yield
    finally:
        with _LOCK:
            _DEPTH -= 1
            if _DEPTH == 0:
                for p in reversed(_IN_PLACE):
                    p.uninstall()
                _IN_PLACE.clear()


class PatchStatus(NamedTuple):
    name: str
    active: bool
    reason: str


def status() -> tuple[PatchStatus, ...]:
    """Each patch: in place now or not, and why (``active``; ``switched off``; ``skipped: ...``
    the version or source check that keeps OpenMDAO's or Dymos's code; ``available``: it would
    be installed by :func:`speedups`)."""
    out = []
    for p in PATCHES:
        if p.active:
            out.append(PatchStatus(p.name, True, "active"))
        elif not enabled():
            out.append(PatchStatus(p.name, False, f"switched off ({ENV_OFF}=1)"))
        else:
            reason = p.check()
            out.append(PatchStatus(p.name, False, f"skipped: {reason}" if reason else
                                   "available (installed inside lvmdo.upstream.speedups())"))
    return tuple(out)


def applicable() -> tuple[str, ...]:
    """Names of the patches :func:`speedups` would have in place now (or has)."""
    if not enabled() or _DEPTH > 0:  # switched off, or a speedups() block decided already
        return tuple(p.name for p in PATCHES if p.active)
    return tuple(p.name for p in PATCHES if p.check() is None)


class SpeedupsProblem(om.Problem):
    """An ``om.Problem`` whose ``final_setup``, ``run_model``, ``run_driver`` and
    ``compute_totals`` run inside :func:`speedups` (lvmdo's problem builder makes these: the
    coloring is computed in ``run_driver``, the linearizations and total Jacobians happen there
    and in ``compute_totals``)."""

    def final_setup(self, *args, **kwargs):
        with speedups():
            return super().final_setup(*args, **kwargs)

    def run_model(self, *args, **kwargs):
        with speedups():
            return super().run_model(*args, **kwargs)

    def run_driver(self, *args, **kwargs):
        with speedups():
            return super().run_driver(*args, **kwargs)

    def compute_totals(self, *args, **kwargs):
        with speedups():
            return super().compute_totals(*args, **kwargs)
