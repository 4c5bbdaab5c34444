"""The coloring cache's key (lvmdo.drivers.coloring_cache.structure_key) sees the declared
sparsity: a cached total coloring is exact only for the partial patterns it was computed from."""
from pathlib import Path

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


class _Prob:
    """What coloring_cache.store reads of a Problem: its name and its own coloring directory."""

    def __init__(self, name: str, out: Path):
        self._name, self._out = name, out

    def get_coloring_dir(self, mode):
        return self._out / f"{self._name}_out" / "coloring_files"


def test_store_caches_the_problems_own_coloring_not_a_neighbours(tmp_path, monkeypatch):
    """A design solved constant-first leaves two colorings in one run directory: step 1's
    (step1_constant/<name>_constant_out/...) sorts before the design's own (<name>_out/...). The
    cache once took the first by path, so the design's key held step 1's coloring and the next
    architecture of the same structure failed with OpenMDAO's InvalidColoringError."""
    monkeypatch.setenv("LVMDO_CACHE", str(tmp_path / "cache"))
    monkeypatch.delenv("LVMDO_NO_COLORING_CACHE", raising=False)
    run = tmp_path / "case"
    step1 = run / "step1_constant" / "vega_motors_constant_out" / "coloring_files"
    own = run / "vega_motors_out" / "coloring_files"
    for d, text in ((step1, b"step 1"), (own, b"design")):
        d.mkdir(parents=True)
        (d / "total_coloring.pkl").write_bytes(text)
    stored = coloring_cache.store(_Prob("vega_motors", run), "k1", run)
    assert stored.read_bytes() == b"design"
    # a problem whose own directory has no coloring caches none of its neighbours'
    assert coloring_cache.store(_Prob("other", tmp_path / "elsewhere"), "k2", run) is None
