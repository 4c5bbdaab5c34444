"""Drag coefficient vs Mach number from a table, smooth (thesis Sec. 4.1.1.3).

The thesis interpolates Missile-Datcom C_D(M) tables "by cubic spline functions" per vehicle
configuration.  Those tables are figures only (Fig. 4.20); the tables shipped in
``components/aero/*.toml`` are generic launch-vehicle shapes from public sources
(OpenTsiolkovsky sample table, GELATO example), *not* the thesis's Datcom data; each file
says which.  Interpolation: monotone piecewise-cubic Hermite (PCHIP) in Mach -- C1, no
overshoot at the transonic rise; constant C_D (zero slope) outside the tabulated range.

``CdMachComp(num_nodes, table=...)``: input ``mach`` (nn,) -> output ``cd`` (nn,), diagonal
partials; feeds ``DragComp.cd``.  The reference area of a configuration is
``pi d**2 / 4`` of the diameter in its file (:attr:`CdTable.s_ref`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import openmdao.api as om
import tomllib

from lvmdo.catalog import AERO_DIR  # components/aero (installed as package data)
from lvmdo.numerics import PiecewiseCubic

__all__ = ["CdTable", "CdMachComp", "load_cd_table", "list_cd_tables", "AERO_DIR"]


@dataclass(frozen=True)
class CdTable:
    """C_D(Mach) table of one configuration; ``diameter`` (m) defines ``s_ref``."""

    mach: np.ndarray
    cd: np.ndarray
    name: str = ""
    diameter: float | None = None
    source: str = ""
    _pc: PiecewiseCubic = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        m = np.asarray(self.mach, float)
        c = np.asarray(self.cd, float)
        if m.ndim != 1 or m.shape != c.shape or len(m) < 2 or np.any(np.diff(m) <= 0):
            raise ValueError("C_D table needs strictly increasing Mach and equal-length C_D")
        object.__setattr__(self, "mach", m)
        object.__setattr__(self, "cd", c)
        object.__setattr__(self, "_pc", PiecewiseCubic.pchip(m, c, extrapolate="clamp"))

    @property
    def s_ref(self):
        """Reference area pi d**2 / 4 (m**2)."""
        if self.diameter is None:
            raise ValueError(f"C_D table {self.name!r} has no reference diameter")
        return math.pi * self.diameter**2 / 4.0

    def __call__(self, mach):
        return self._pc(mach)

    def evaluate(self, mach):
        """(C_D, dC_D/dM)."""
        return self._pc.evaluate(mach)


def list_cd_tables():
    return sorted(p.stem for p in AERO_DIR.glob("*.toml"))


def load_cd_table(name):
    """Load ``components/aero/<name>.toml`` (or a path)."""
    p = Path(name)
    if not (p.suffix == ".toml" and p.exists()):
        p = AERO_DIR / f"{name}.toml"
    with open(p, "rb") as f:
        d = tomllib.load(f)
    return CdTable(np.array(d["mach"], float), np.array(d["cd"], float), name=d["name"],
                   diameter=float(d["reference_diameter"]), source=d["source"])


class CdMachComp(om.ExplicitComponent):
    """``cd`` (nn,) from ``mach`` (nn,) through a :class:`CdTable` or ``(mach[], cd[])``."""

    def initialize(self):
        self.options.declare("num_nodes", types=int)
        self.options.declare("table", desc="CdTable or (mach, cd) arrays")

    def setup(self):
        nn = self.options["num_nodes"]
        tab = self.options["table"]
        self._table = tab if isinstance(tab, CdTable) else CdTable(*tab)
        ar = np.arange(nn)
        self.add_input("mach", val=np.zeros(nn), units=None, desc="Mach number")
        self.add_output("cd", val=np.zeros(nn), units=None, desc="drag coefficient")
        self.declare_partials("cd", "mach", rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        outputs["cd"] = self._table(inputs["mach"])

    def compute_partials(self, inputs, partials):
        partials["cd", "mach"] = self._table.evaluate(inputs["mach"])[1]
