"""A faster scatter of colored total derivatives into the total Jacobian (no number changes).

OpenMDAO's ``_TotalJacInfo.simul_coloring_jac_setter`` writes the solution of one color into the
dense total Jacobian column by column, a Python loop of fancy-indexed assignments (~90 columns
per color on Vega PEO): 38 of 215 ms of one total Jacobian (cProfile, load ~7). In forward mode
on one process every column ``i`` of the color receives ``reduced_derivs[rows_i]`` at rows
``rows_i``, so the whole color is one assignment ``J[rows, cols] = reduced_derivs[rows]`` with
the concatenated (rows, cols), computed once per color. Reverse mode, MPI and any OpenMDAO whose
setter this module does not know keep OpenMDAO's own code.
"""
from __future__ import annotations

import hashlib
import inspect

import numpy as np

#: sha256 of the source of the OpenMDAO setter this replacement was written against
#: (OpenMDAO 3.45): another version keeps its own setter
KNOWN_SETTER_SHA256 = {"8fa996479973963d6d5801f8b618410af01833695b2026491998fabce8aac3fc"}

_ORIGINAL = None


def _setter_hash(fn) -> str:
    return hashlib.sha256(inspect.getsource(fn).encode()).hexdigest()


def fast_simul_coloring_jac_setter(self, inds, mode, meta):
    """``simul_coloring_jac_setter`` with the forward, one-process case as one assignment."""
    if mode != "fwd" or self.comm.size > 1:
        return _ORIGINAL(self, inds, mode, meta)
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


def install() -> bool:
    """Replace OpenMDAO's setter if it is the one this module knows (idempotent); returns whether
    the fast setter is in place."""
    global _ORIGINAL
    from openmdao.core import total_jac

    cls = total_jac._TotalJacInfo
    current = cls.simul_coloring_jac_setter
    if current is fast_simul_coloring_jac_setter:
        return True
    try:
        known = _setter_hash(current) in KNOWN_SETTER_SHA256
    except (OSError, TypeError):
        known = False
    if not known:
        return False
    _ORIGINAL = current
    cls.simul_coloring_jac_setter = fast_simul_coloring_jac_setter
    return True
