"""Forward chain rule over per-node quantities (the fused ascent ODE's bookkeeping).

A :class:`Jet` is a per-node quantity ``val`` of shape (n, k) with its Jacobians ``d`` w.r.t.
the component's inputs: ``d[name]`` of shape (n, k, m_name), where m_name is the width of the
input per node (3 for r, 1 for m, n+1 for the static thrust knots, …). Only inputs a quantity
depends on appear in ``d``: the keys are the block structure of the fused component's Jacobian
(the entries inside each block: ``jac=PATTERN`` below).

:func:`lin` composes y = f(x_1, x_2, …) from the local derivatives ∂f/∂x_i; a local
derivative is given by its ndim:

- 1 (n,): a scalar per node times the identity (scalar → scalar, or s I for 3-vectors),
- 2 (n, k): element-wise (a diagonal), or a column (n, k) of dy/dx for a scalar x,
- 3 (n, k, k_in) or (1, k, k_in): a full per-node matrix;

any of them may be wrapped in a :class:`Constant` (a constant of the model).

With ``jac=False`` the Jets carry no derivatives and :func:`lin` only wraps the value (the
numpy right-hand side of the guess and the re-simulation).

With ``jac=PATTERN`` the same composition gives the *structural* sparsity: ``d[name]`` is a
boolean (1, k, m_name) block pattern, the same for every node, and each local derivative
contributes its structural pattern instead of its values (:func:`_structure`): full for its shape
(a data-dependent local may vanish at one input and not at another: a thrust table's slope after
burnout, dC_D/dM beyond the table) except a :class:`Constant` of the model, whose zeros are exact.
The boolean products of :func:`_apply` (``*`` = and, ``+`` and ``@`` = or of ands) then give the
union over every input of where a Jacobian can be non-zero.
"""
from __future__ import annotations

import numpy as np

#: ``jac`` of :func:`independent` and :func:`static` (and the physics functions, for which it is a
#: true ``jac``): the Jets carry the structural block patterns of their Jacobians
PATTERN = "pattern"


class Constant:
    """A local derivative that is a constant of the model, not a function of the inputs (the
    Earth-rotation matrix): the structural pattern keeps its zeros."""

    __slots__ = ("a",)

    def __init__(self, a):
        self.a = np.asarray(a)


class Jet:
    __slots__ = ("val", "d")

    def __init__(self, val, d=None):
        self.val = val
        self.d = d


def independent(name: str, val, jac: bool) -> Jet:
    """An input of the component: (n,) or (n, k) values, identity Jacobian w.r.t. itself."""
    v = val if val.ndim == 2 else val.reshape(-1, 1)
    if not jac:
        return Jet(v)
    k = v.shape[1]
    if jac is PATTERN:
        return Jet(v, {name: np.eye(k, dtype=bool)[None]})
    return Jet(v, {name: np.broadcast_to(np.eye(k), (v.shape[0], k, k))})


def static(name: str, val, n: int, jac: bool) -> Jet:
    """A node-independent input (shape (m,)) seen by each of ``n`` nodes."""
    v = np.broadcast_to(val, (n, val.shape[0]))
    if not jac:
        return Jet(v)
    if jac is PATTERN:
        return Jet(v, {name: np.eye(val.shape[0], dtype=bool)[None]})
    return Jet(v, {name: np.broadcast_to(np.eye(val.shape[0]), (n, val.shape[0], val.shape[0]))})


def _structure(local):
    """The structural pattern of a local derivative, with its ndim and (1, …) for the node axis:
    a :class:`Constant`'s non-zeros, else full for its shape (a scalar per node: s I, a diagonal)."""
    if isinstance(local, Constant):
        return np.any(local.a != 0, axis=0, keepdims=True)
    return np.ones((1,) + local.shape[1:], dtype=bool)


def _apply(local, dj):
    if local.ndim == 1:
        return local[:, None, None] * dj
    if local.ndim == 2:
        return local[:, :, None] * dj
    return local @ dj


def lin(val, *terms) -> Jet:
    """The Jet of ``val`` (n,) or (n, k) given ``(local derivative, Jet)`` pairs (chain rule)."""
    v = val if val.ndim == 2 else val.reshape(val.shape[0], -1)
    if terms[0][1].d is None:  # values only (the numpy right-hand side)
        return Jet(v)
    d = {}
    for local, jet in terms:
        for name, dj in jet.d.items():
            if dj.dtype == bool:  # jac=PATTERN
                c = _apply(_structure(local), dj)
            else:
                c = _apply(local.a if isinstance(local, Constant) else local, dj)
            if c.shape[1] != v.shape[1]:  # scalar input spread over a vector output
                c = np.broadcast_to(c, (c.shape[0], v.shape[1], c.shape[2]))
            d[name] = d[name] + c if name in d else c
    return Jet(v, d)
