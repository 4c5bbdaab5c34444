"""Speed-ups of Dymos internals that change no number; :func:`install` puts them in place.

``ControlInterpComp.compute_partials`` (Dymos 1.12-1.15) rebuilds ``sp.kron(D, sp.eye(size))``
of its constant differentiation matrices at every linearization, twice per control, to scale
it by 1/(dt/dτ). After the fused ODE that rebuild was the largest single cost of a linearization:
Vega PEO, eight ControlInterpComps, 15.7 of 24.2 ms per total Jacobian (load ~6), 70 % of it in
``scipy.sparse.kron`` (cProfile). :func:`memo_kron` computes the Kronecker product of a matrix
with an identity once per matrix and returns the same (never mutated: Dymos only reads it, via
``.multiply`` and ``.dot``) result afterwards; any other product goes to ``scipy.sparse.kron``.
Dymos's module sees it through its ``sp`` name only; the rest of SciPy is untouched.
"""
from __future__ import annotations

import types
import weakref

import numpy as np
import scipy.sparse as sp

_CACHE: dict = {}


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
    ``b`` is an identity and ``a`` a sparse or numpy matrix (kept by weak reference: the entry goes with
    ``a``)."""
    k = _identity_size(b)
    if k is None or not (sp.issparse(a) or isinstance(a, np.ndarray)):
        return sp.kron(a, b, format=format)
    key = (id(a), k, format)
    hit = _CACHE.get(key)
    if hit is not None and hit[0]() is a:
        return hit[1]
    out = sp.kron(a, b, format=format)
    _CACHE[key] = (weakref.ref(a, lambda _ref, key=key: _CACHE.pop(key, None)), out)
    return out


def install() -> bool:
    """Give Dymos's ControlInterpComp module a ``scipy.sparse`` whose ``kron`` is :func:`memo_kron`
    (idempotent); False if that module is not where this Dymos keeps it."""
    try:
        from dymos.transcriptions.common import control_comp
    except ImportError:
        return False
    current = getattr(control_comp, "sp", None)
    if current is None:
        return False
    if getattr(current, "kron", None) is memo_kron:
        return True
    proxy = types.ModuleType("scipy.sparse (lvmdo.trajectory.dymos_speedups)")
    proxy.__dict__.update(sp.__dict__)
    proxy.kron = memo_kron
    control_comp.sp = proxy
    return True
