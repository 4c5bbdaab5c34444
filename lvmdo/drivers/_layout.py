"""Vector and Jacobian layout of an OpenMDAO driver problem as IPOPT sees it.

IPOPT works on one flat x (all design variables, in driver order) and one flat g
(nonlinear constraints in the driver's ordered-response order, then linear constraints).
The nonlinear total Jacobian is computed by OpenMDAO as a dense ``(1 + m_nl) x n`` array
(row 0 is the objective); :class:`SparseTotals` pulls the fixed nonzero pattern out of it
with precomputed flat indices and applies driver scaling to the nonzeros only, so no
per-iteration m x n work is done here beyond what OpenMDAO itself does.
"""
import numpy as np
import scipy.sparse as sp

#: IPOPT treats bounds at or beyond +-1e19 (nlp_upper/lower_bound_inf) as infinite.
IPOPT_INF = 2.0e19
_IPOPT_INF_THRESHOLD = 1.0e19


def ipopt_bounds(lower, upper, size):
    """Driver-scaled lower/upper bounds (None, scalar or array) as IPOPT arrays."""
    lo = np.full(size, -IPOPT_INF) if lower is None else np.broadcast_to(
        np.asarray(lower, dtype=float), (size,)).copy()
    hi = np.full(size, IPOPT_INF) if upper is None else np.broadcast_to(
        np.asarray(upper, dtype=float), (size,)).copy()
    lo[~(lo > -_IPOPT_INF_THRESHOLD)] = -IPOPT_INF  # -inf, NaN and -1e30 style bounds
    hi[~(hi < _IPOPT_INF_THRESHOLD)] = IPOPT_INF
    return lo, hi


def _scaler_array(meta, size):
    """The driver 'total_scaler' of a design variable or response as a length-size array."""
    s = meta.get('total_scaler')
    if s is None:
        return np.ones(size)
    return np.broadcast_to(np.asarray(s, dtype=float), (size,)).copy()


def voi_size(meta):
    """Global size of a design variable or response."""
    return meta['global_size'] if meta.get('distributed') else meta['size']


class SparseTotals:
    """Fixed-pattern extraction of the objective gradient and the nonlinear constraint Jacobian.

    Parameters
    ----------
    obj_meta : dict
        Metadata of the (size-1) objective.
    con_metas : list of dict
        Metadata of the nonlinear constraints, in total-Jacobian row order.
    dv_metas : list of dict
        Metadata of the design variables, in total-Jacobian column order.
    coloring : Coloring or None
        Total coloring; its nonzero pattern becomes the IPOPT structure.
        Without one the constraint block is taken as dense.
    driver_scaled : bool
        If False, the totals passed to :meth:`extract` are in model units and the
        driver scalers (scaler_resp / scaler_dv) are applied to the nonzeros here.
    """

    def __init__(self, obj_meta, con_metas, dv_metas, coloring, driver_scaled=False):
        self.n = n = sum(voi_size(m) for m in dv_metas)
        self.m = m = sum(voi_size(c) for c in con_metas)
        shape = (1 + m, n)
        if coloring is not None:
            if tuple(coloring._shape) != shape:
                raise RuntimeError(f"Total coloring has shape {tuple(coloring._shape)} but the "
                                   f"IPOPT problem needs {shape} (objective + nonlinear "
                                   "constraints x design variables); recompute the coloring.")
            rows = np.asarray(coloring._nzrows, dtype=np.int64)
            cols = np.asarray(coloring._nzcols, dtype=np.int64)
            keep = rows >= 1
            rows, cols = rows[keep] - 1, cols[keep]
            order = np.lexsort((cols, rows))
            rows, cols = rows[order], cols[order]
        else:
            rows = np.repeat(np.arange(m, dtype=np.int64), n)
            cols = np.tile(np.arange(n, dtype=np.int64), m)
        self.rows, self.cols = rows, cols
        self.nnz = rows.size
        # flat indices into the C-contiguous (1 + m) x n totals array
        self._flat = (rows + 1) * n + cols

        if driver_scaled:
            self._jscale = None
            self._gscale = None
        else:
            col_s = np.concatenate([_scaler_array(d, voi_size(d)) for d in dv_metas]) \
                if dv_metas else np.ones(0)
            row_s = np.concatenate([_scaler_array(c, voi_size(c)) for c in con_metas]) \
                if con_metas else np.ones(0)
            obj_s = _scaler_array(obj_meta, 1)[0]
            self._gscale = obj_s / col_s
            self._jscale = row_s[rows] / col_s[cols]
            if np.all(self._gscale == 1.0) and np.all(self._jscale == 1.0):
                self._gscale = self._jscale = None
        self.grad = np.zeros(n)
        self.jac = np.zeros(self.nnz)

    def extract(self, totals):
        """Fill :attr:`grad` and :attr:`jac` from a dense ``(1 + m) x n`` totals array."""
        flat = totals.reshape(-1)
        np.take(flat, self._flat, out=self.jac)
        self.grad[:] = totals[0]
        if self._jscale is not None:
            self.jac *= self._jscale
            self.grad *= self._gscale
        return self.grad, self.jac


class LinearBlock:
    """Constant Jacobian of the linear constraints, kept as COO, and their values A x + b."""

    def __init__(self, dense_jac, con_values, x0, row_offset):
        rows, cols = np.nonzero(dense_jac)
        self.rows = rows.astype(np.int64)
        self.cols = cols.astype(np.int64)
        self.vals = dense_jac[rows, cols].copy()
        self.m = dense_jac.shape[0]
        self.row_offset = row_offset
        self._A = sp.csr_matrix((self.vals, (self.rows, self.cols)), shape=dense_jac.shape)
        self._b = con_values - self._A @ x0

    def values(self, x):
        """Linear-constraint values at x (driver-scaled)."""
        return self._A @ x + self._b
