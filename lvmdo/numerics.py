"""Sparsity patterns for per-node partials between (nn,) and (nn, 3) variables.

OpenMDAO flattens an (nn, 3) variable row-major, so component ``a`` of node ``i``
sits at flat index ``3*i + a``. The value arrays that go with each pattern are
laid out in the same order:

- :func:`vec_to_scalar`: (nn,) output wrt (nn, 3) input; values shaped (nn, 3).
- :func:`scalar_to_vec`: (nn, 3) output wrt (nn,) input; values shaped (nn, 3).
- :func:`vec_diag`: (nn, 3) wrt (nn, 3), element-wise; values shaped (nn, 3).
- :func:`vec_block`: (nn, 3) wrt (nn, 3), a dense 3x3 block per node;
  values shaped (nn, 3, 3) with ``[i, a, b] = d out[i, a] / d in[i, b]``.

All values are passed to OpenMDAO as ``values.ravel()``.
"""
import numpy as np


def vec_to_scalar(nn):
    """rows, cols of d(out[i]) / d(in[i, a])."""
    return np.repeat(np.arange(nn), 3), np.arange(3 * nn)


def scalar_to_vec(nn):
    """rows, cols of d(out[i, a]) / d(in[i])."""
    return np.arange(3 * nn), np.repeat(np.arange(nn), 3)


def vec_diag(nn):
    """rows, cols of d(out[i, a]) / d(in[i, a])."""
    ar = np.arange(3 * nn)
    return ar, ar


def vec_block(nn):
    """rows, cols of d(out[i, a]) / d(in[i, b]) for all a, b."""
    rows = np.repeat(np.arange(3 * nn), 3)
    cols = np.tile(np.arange(3), 3 * nn) + 3 * np.repeat(np.arange(nn), 9)
    return rows, cols
