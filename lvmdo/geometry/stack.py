"""The layout of each flight phase's aerodynamic body from the stack's geometry (numpy; its
OpenMDAO component is :class:`lvmdo.geometry.body.StackBodyComp`).

A stack of ``n`` designed stages (bottom first) under an upper module of fixed diameter (Vega:
the AVUM, inside the fairing) and a fairing. Per stage j the geometry gives its diameter d_j,
its case cylinder length L_c,j, its nozzle protrusion p_j past the aft dome and the length
L_is,j of the interstage above it (which travels with stage j, lvmdo.geometry.vehicle). The
stack is, from the nose down (the conventions of :func:`lvmdo.geometry.vehicle.solid_vehicle`
and docs/geometry.md, so that the body of the full vehicle is as long as ``shapes.stack_length``):

    fairing nose (cone, L_n, D_f) · fairing cylinder (L_c,f − L_bt) · boattail (L_bt, to d_top)
    · per stage j from the top: its interstage (a transition to d_j, or part of the cylinder when
      d_j is the diameter above it) and its case cylinder L_c,j
    · the lowest attached stage b: its aft dome d_b/4 and, for the first stage, its aft skirt down to
      the nozzle exit (+ p_0); an upper stage's nozzle sticks out of its base.

The boattail is the fairing's lower cone (it takes ``boattail_length`` of the fairing's
cylinder); without a boattail (the fairing as wide as the module under it) the fairing cylinder
runs on. Which interstages are transitions is decided once from the reference diameters
(``tolerance``: relative difference); the layout is then fixed, the lengths and diameters are
linear functions of the inputs (``A x + c``), so :class:`StackBodyComp`'s Jacobian is constant.
A stage whose diameter is within the tolerance of the one above it flies as that diameter (the
small step is not modelled).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvmdo.aero.buildup import DEFAULT_ROUGHNESS, BodyGeometry, Section

__all__ = ["StackLayout", "STAGE_INPUTS", "FAIRING_INPUTS", "DIAMETER_TOLERANCE", "diameters_differ"]

#: relative difference above which two stacked diameters are joined by a cone (an interstage, the
#: fairing's boattail), below which they form one cylinder
DIAMETER_TOLERANCE = 0.02


def diameters_differ(a: float, b: float, tolerance: float = DIAMETER_TOLERANCE) -> bool:
    """Whether diameters ``a`` and ``b`` are joined by a cone rather than one cylinder."""
    return abs(a - b) > tolerance * max(a, b)

#: per-stage inputs (n,) of :class:`StackBodyComp`, in the order of the input vector x
STAGE_INPUTS = ("diameter", "case_length", "protrusion", "interstage_length")
#: the fairing's scalar inputs, after the stage inputs in x
FAIRING_INPUTS = ("fairing_diameter", "fairing_cylinder_length", "fairing_nose_length")


@dataclass(frozen=True)
class StackLayout:
    """``n`` stages (bottom first) under a module of ``top_diameter`` (m); the fairing's base cone
    ``boattail_length`` (m); the nose ``nose_shape``; surface ``roughness`` (m); ``tolerance`` the
    relative diameter difference below which two stages form one cylinder."""

    n: int
    top_diameter: float
    boattail_length: float = 0.8
    nose_shape: str = "cone"
    roughness: float = DEFAULT_ROUGHNESS
    tolerance: float = DIAMETER_TOLERANCE

    @property
    def size(self) -> int:
        """Length of the input vector x (the stage inputs, then the fairing's)."""
        return 4 * self.n + 3

    def _col(self, name, j=None):
        if name in STAGE_INPUTS:
            return STAGE_INPUTS.index(name) * self.n + j
        return 4 * self.n + FAIRING_INPUTS.index(name)

    def _differ(self, a, b):
        return diameters_differ(a, b, self.tolerance)

    def sections(self, bottom: int, ref: dict):
        """The body of the stack from the fairing down to stage ``bottom`` at the reference values
        ``ref`` (STAGE_INPUTS arrays, FAIRING_INPUTS floats): a list of (name, kind, length row,
        length constant, diameter row or None, diameter constant), rows over x."""
        n, size = self.n, self.size
        out = []

        def row(*terms):
            r = np.zeros(size)
            for coef, name, j in terms:
                r[self._col(name, j)] += coef
            return r

        fd = float(ref["fairing_diameter"])
        out.append(("fairing", "nose", row((1.0, "fairing_nose_length", None)), 0.0,
                    row((1.0, "fairing_diameter", None)), 0.0))
        boattail = self._differ(self.top_diameter, fd)
        out.append(("fairing_cyl", "cylinder", row((1.0, "fairing_cylinder_length", None)),
                    -self.boattail_length if boattail else 0.0, None, 0.0))
        d_cur = fd
        if boattail:
            out.append(("boattail", "transition", np.zeros(size), self.boattail_length, np.zeros(size),
                        self.top_diameter))
            d_cur = self.top_diameter
        cyl = None  # the open cylinder: [name, length row, constant]
        for j in range(n - 1, bottom - 1, -1):
            dj = float(ref["diameter"][j])
            if self._differ(dj, d_cur):
                if cyl is not None:
                    out.append((cyl[0], "cylinder", cyl[1], cyl[2], None, 0.0))
                    cyl = None
                out.append((f"interstage_{j}", "transition", row((1.0, "interstage_length", j)), 0.0,
                            row((1.0, "diameter", j)), 0.0))
                d_cur = dj
                terms = []
            else:
                terms = [(1.0, "interstage_length", j)]
            terms.append((1.0, "case_length", j))
            if j == bottom:
                terms.append((0.25, "diameter", j))  # aft dome
                if bottom == 0:
                    terms.append((1.0, "protrusion", j))  # aft skirt to the nozzle exit
            if cyl is None:
                cyl = [f"stage_{j}", np.zeros(size), 0.0]
            cyl[1] = cyl[1] + row(*terms)
        if cyl is not None:
            out.append((cyl[0], "cylinder", cyl[1], cyl[2], None, 0.0))
        return out

    def body(self, bottom: int, ref: dict, values=None):
        """``(BodyGeometry, A, c)``: the body (its values A x + c at the reference, or at ``values``,
        an x vector) and the map from x to its parameters (BodyGeometry.parameter_names() without
        the nozzle exit area)."""
        secs = self.sections(bottom, ref)
        rows, consts = [], []
        for name, kind, lrow, lc, drow, dc in secs:
            rows.append(lrow)
            consts.append(lc)
            if kind != "cylinder":
                rows.append(drow)
                consts.append(dc)
        A, c = np.array(rows), np.array(consts)
        x = self.vector(ref) if values is None else np.asarray(values, float)
        v = A @ x + c
        built, i = [], 0
        for name, kind, *_ in secs:
            if kind == "cylinder":
                built.append(Section(name, kind, float(v[i])))
                i += 1
            else:
                built.append(Section(name, kind, float(v[i]), float(v[i + 1]),
                                     self.nose_shape if kind == "nose" else "ogive"))
                i += 2
        return BodyGeometry(tuple(built), roughness=self.roughness), A, c

    def vector(self, values: dict) -> np.ndarray:
        """x from a dict of STAGE_INPUTS arrays and FAIRING_INPUTS floats."""
        return np.concatenate([np.asarray(values[k], float).reshape(self.n) for k in STAGE_INPUTS]
                              + [np.atleast_1d(float(values[k])) for k in FAIRING_INPUTS])
