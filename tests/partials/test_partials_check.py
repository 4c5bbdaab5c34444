"""tests/partials_check.py itself: assert_partials passes a vectorized component with sparse
rows/cols and fails the declarations the project standard rules out (a dense block between two
per-node arrays, a partial approximated by complex step), and wrong analytic partials."""
import numpy as np
import openmdao.api as om
import pytest
from partials_check import assert_partials

N = 4


class SquareComp(om.ExplicitComponent):
    """y_i = p x_i^2 (per node), s = sum x_i (one value): dy/dx is diagonal, dy/dp a column,
    ds/dx a row, declared as ``declare`` says; ``wrong`` puts 3 p x_i on the diagonal."""

    def initialize(self):
        self.options.declare("num_nodes", default=N)
        self.options.declare("declare", default="sparse", values=("sparse", "dense", "cs"))
        self.options.declare("wrong", default=False)

    def setup(self):
        n = self.options["num_nodes"]
        self.add_input("x", np.ones(n), units="m")
        self.add_input("p", 2.0, units="1/m")
        self.add_output("y", np.ones(n), units="m")
        self.add_output("s", 0.0, units="m")
        kind = self.options["declare"]
        if kind == "sparse":
            ar = np.arange(n)
            self.declare_partials("y", "x", rows=ar, cols=ar)
        else:
            self.declare_partials("y", "x", **({"method": "cs"} if kind == "cs" else {}))
        self.declare_partials("y", "p")  # n x 1: a column, dense by nature
        self.declare_partials("s", "x", val=1.0)  # 1 x n: a row, dense by nature

    def compute(self, inputs, outputs):
        outputs["y"] = inputs["p"] * inputs["x"] ** 2
        outputs["s"] = inputs["x"].sum()

    def compute_partials(self, inputs, partials):
        d = (3.0 if self.options["wrong"] else 2.0) * inputs["p"] * inputs["x"]
        kind = self.options["declare"]
        if kind == "sparse":
            partials["y", "x"] = d
        elif kind == "dense":
            partials["y", "x"] = np.diag(d)
        partials["y", "p"] = inputs["x"] ** 2


def _problem(**opts):
    prob = om.Problem(reports=None)
    prob.model.add_subsystem("c", SquareComp(**opts))
    prob.setup(force_alloc_complex=True)
    prob.set_val("c.x", np.linspace(0.5, 2.0, opts.get("num_nodes", N)))
    prob.run_model()
    return prob


def test_sparse_vectorized_component_passes():
    # complex step is exact to rounding here: y = p x^2 is analytic
    data = assert_partials(_problem(), method="cs", atol=1e-14, rtol=1e-14, packages=(__name__,))
    assert set(data["c"]) == {("y", "x"), ("y", "p"), ("s", "x")}


def test_wrong_partials_fail():
    # 3 p x against 2 p x: off by p x >= 1 at every node (assert_check_partials raises ValueError)
    with pytest.raises(ValueError, match="y wrt x"):
        assert_partials(_problem(wrong=True), method="cs", atol=1e-6, rtol=1e-6, packages=(__name__,))


def test_dense_per_node_block_is_reported_unless_allowed():
    with pytest.raises(AssertionError, match=r"SquareComp \(c\): d y \(4,\) / d x \(4,\) declared dense over "
                                             r"num_nodes=4"):
        assert_partials(_problem(declare="dense"), method="cs", atol=1e-14, rtol=1e-14, packages=(__name__,))
    assert_partials(_problem(declare="dense"), method="cs", atol=1e-14, rtol=1e-14, packages=(__name__,),
                    allow_dense=[("SquareComp", "y", "x")])
    # one node: a dense 1 x 1 block is all there is
    assert_partials(_problem(declare="dense", num_nodes=1), method="cs", atol=1e-14, rtol=1e-14,
                    packages=(__name__,))


def test_approximated_partial_is_reported():
    # checked by central FD (complex step would be the declared method itself): |error| ~ h^2 p = 2e-12
    with pytest.raises(AssertionError, match=r"d y / d x approximated by cs, not analytic"):
        assert_partials(_problem(declare="cs"), method="fd", form="central", step=1e-6, atol=1e-8, rtol=1e-8,
                        packages=(__name__,))


def test_declarations_of_other_packages_are_not_checked():
    # the harness's components (IndepVarComp, ExecComp) and anything outside ``packages``
    assert_partials(_problem(declare="dense"), method="cs", atol=1e-14, rtol=1e-14)
