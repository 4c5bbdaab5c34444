"""The tests' one way to check the partials of OpenMDAO components (tests/README.md).

``assert_partials(prob, method=..., atol=..., rtol=...)`` runs ``prob.check_partials`` (the
caller's method / step / form / step_calc, nothing printed) and OpenMDAO's
``assert_check_partials`` on the result (elementwise |J - J_ref| <= atol + rtol |J_ref|), and then
checks what the project standard asks of the declarations of every lvmdo component that was
checked ("analytic partials, sparse rows/cols, vectorized over num_nodes"):

* no partial is declared with an approximation (``declare_partials(..., method="fd" | "cs")``);
* no dense sub-Jacobian (``declare_partials`` without rows/cols, not diagonal) between an output
  and an input that are both arrays over the nodes (first dimension ``num_nodes`` > 1): node i's
  output depends on node i's input only, so such a block is block-diagonal and a dense declaration
  is a missed vectorization (a dense (n,) x (n,) block stores n^2 entries for n nonzeros). Dense
  blocks against an input that is not per node (a parameter: an n x k column block) or into an
  output that is not per node (a scalar integral: a row) are genuinely dense and are not flagged;
  components without a ``num_nodes`` option are not node-vectorized and not checked. A pair that
  genuinely couples nodes is listed in ``allow_dense`` as ``(component class name, of, wrt)``.

The declarations are read from the components' ``_subjacs_info`` (OpenMDAO 3.45: the declared
sub-Jacobian of each (output, input) pair after setup, with ``rows`` / ``cols`` / ``diagonal`` /
``method`` as given to ``declare_partials``). Components outside lvmdo (the IndepVarComps and
ExecComps of a test harness) are checked numerically but not for their declarations
(``packages``).
"""
import numpy as np
from openmdao.core.component import Component
from openmdao.utils.assert_utils import assert_check_partials


def assert_partials(prob, *, method, atol, rtol, includes=None, excludes=None, keep=None, allow_dense=(),
                    declarations=True, packages=("lvmdo",), **check_options):
    """check_partials + assert_check_partials (+ the declarations, see the module docstring).

    ``method``, ``atol`` and ``rtol`` are required (every test states its reference and its
    tolerances); ``check_options`` go to ``prob.check_partials`` as they are (step, form,
    step_calc, compact_print, ...). ``keep(of, wrt) -> bool`` restricts the asserted pairs (the
    returned data is the whole check); ``packages``: the modules whose components' declarations
    are checked. Returns the check_partials data."""
    data = prob.check_partials(out_stream=None, method=method, includes=includes, excludes=excludes,
                               **check_options)
    checked = data if keep is None else {c: {k: v for k, v in d.items() if keep(*k)} for c, d in data.items()}
    assert_check_partials(checked, atol=atol, rtol=rtol)
    if declarations:
        bad = declaration_problems(prob, data, allow_dense, packages)
        assert not bad, "partials declarations against the standard:\n  " + "\n  ".join(bad)
    return data


def declaration_problems(prob, data, allow_dense=(), packages=("lvmdo",)):
    """One line per approximated or dense-per-node declaration of the components in ``data``
    (check_partials's result, keyed by component pathname) defined in ``packages``, except the
    ``allow_dense`` pairs."""
    allowed = set(allow_dense)
    problems = []
    for comp in prob.model.system_iter(include_self=True, recurse=True, typ=Component):
        if comp.pathname not in data or not type(comp).__module__.startswith(tuple(packages)):
            continue
        cls = type(comp).__name__
        nn = comp.options["num_nodes"] if "num_nodes" in comp.options else None
        meta_of = {**comp._var_abs2meta["input"], **comp._var_abs2meta["output"]}
        for (of, wrt), sub in comp._subjacs_info.items():
            rel_of, rel_wrt = of.rsplit(".", 1)[-1], wrt.rsplit(".", 1)[-1]
            if sub.get("method") in ("fd", "cs"):
                problems.append(f"{cls} ({comp.pathname}): d {rel_of} / d {rel_wrt} approximated by "
                                f"{sub['method']}, not analytic")
            dense = sub.get("rows") is None and not sub.get("diagonal") and not _is_sparse(sub.get("val"))
            if not dense or nn is None or nn <= 1 or (cls, rel_of, rel_wrt) in allowed:
                continue
            if _per_node(meta_of[of]["shape"], nn) and _per_node(meta_of[wrt]["shape"], nn):
                problems.append(f"{cls} ({comp.pathname}): d {rel_of} {meta_of[of]['shape']} / d {rel_wrt} "
                                f"{meta_of[wrt]['shape']} declared dense over num_nodes={nn}")
    return problems


def _per_node(shape, nn):
    return len(shape) >= 1 and shape[0] == nn and int(np.prod(shape)) > 1


def _is_sparse(val):
    return hasattr(val, "tocoo")
