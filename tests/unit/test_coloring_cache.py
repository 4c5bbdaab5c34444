"""The coloring cache's key (lvmdo.drivers.coloring_cache.structure_key) sees the declared
sparsity: a cached total coloring is exact only for the partial patterns it was computed from."""
import numpy as np
import openmdao.api as om

from lvmdo.drivers import coloring_cache


class _Comp(om.ExplicitComponent):
    def initialize(self):
        self.options.declare("coupled", default=False)

    def setup(self):
        self.add_input("x", np.ones(3))
        self.add_output("y", np.ones(3))
        # the same variables, either a diagonal pattern or one more entry (y[0] also reads x[2])
        rows, cols = [0, 1, 2], [0, 1, 2]
        if self.options["coupled"]:
            rows, cols = rows + [0], cols + [2]
        self.declare_partials("y", "x", rows=rows, cols=cols)

    def compute(self, inputs, outputs):
        outputs["y"] = inputs["x"]


def _key(coupled: bool, value: float = 1.0) -> str:
    prob = om.Problem(reports=None)
    prob.model.add_subsystem("c", _Comp(coupled=coupled), promotes=["*"])
    prob.model.add_design_var("x", lower=-value, upper=value)
    prob.model.add_constraint("y", upper=value)
    prob.setup()
    prob.final_setup()
    return coloring_cache.structure_key(prob)


def test_key_changes_with_the_declared_pattern_not_with_values():
    # an entry more in the declared pattern (the fused ODE's dmach/dr_z with an exponential
    # atmosphere) gives another total sparsity: the key must differ, bounds and values must not
    assert _key(False) != _key(True)
    assert _key(False) == _key(False, value=2.0)
