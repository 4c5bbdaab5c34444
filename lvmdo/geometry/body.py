"""OpenMDAO components of the stack (issue 22): each phase's drag body and the stage lengths
(:class:`StackBodyComp`, on the layout of :mod:`lvmdo.geometry.stack`), the nozzle's protrusion
(:class:`NozzleProtrusionComp`) and the structure beyond the motor (:class:`StageStructureComp`)."""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from lvmdo.geometry import shapes as gs
from lvmdo.geometry import structure as st
from lvmdo.geometry.stack import FAIRING_INPUTS, STAGE_INPUTS, StackLayout

__all__ = ["StackLayout", "StackBodyComp", "NozzleProtrusionComp", "StageStructureComp", "STAGE_INPUTS",
           "FAIRING_INPUTS"]


class StackBodyComp(om.ExplicitComponent):
    """Each phase's body parameters (``body_<phase>``, m, the ODE's ``body_geometry``), the stages'
    lengths ``stage_length`` (m: nozzle exit to the top of its interstage, p + d/4 + L_c + L_is) and
    the vehicle's ``total_length`` (m) from the stack's geometry (module docstring). Constant,
    sparse Jacobian.

    Options: ``layout`` (:class:`StackLayout`), ``bodies`` (phase name → the lowest attached stage),
    ``reference`` (the values that fix the layout: STAGE_INPUTS arrays, FAIRING_INPUTS floats).
    """

    def initialize(self):
        self.options.declare("layout", types=StackLayout)
        self.options.declare("bodies", types=dict)
        self.options.declare("reference", types=dict)

    def setup(self):
        lay, ref = self.options["layout"], self.options["reference"]
        n = lay.n
        for name in STAGE_INPUTS:
            self.add_input(name, val=np.asarray(ref[name], float), units="m",
                           desc=f"per stage (bottom first): {name.replace('_', ' ')}")
        for name in FAIRING_INPUTS:
            self.add_input(name, val=float(ref[name]), units="m", desc=name.replace("_", " "))
        self._maps = {}
        for phase, bottom in self.options["bodies"].items():
            _, A, c = lay.body(bottom, ref)
            self._maps[f"body_{phase}"] = (A, c)
        # stage lengths and the total length, as maps from x
        size = lay.size
        S = np.zeros((n, size))
        for j in range(n):
            for name, coef in (("protrusion", 1.0), ("diameter", 0.25), ("case_length", 1.0),
                               ("interstage_length", 1.0)):
                S[j, lay._col(name, j)] = coef
        self._maps["stage_length"] = (S, np.zeros(n))
        # the total length: the full vehicle's body, its section lengths summed
        _, A0, c0 = lay.body(0, ref)
        is_len = np.array([k == "length" for k in self._param_kinds(0)])
        self._maps["total_length"] = (A0[is_len].sum(axis=0, keepdims=True), np.array([c0[is_len].sum()]))
        for out, (A, c) in self._maps.items():
            self.add_output(out, val=np.zeros(A.shape[0]), units="m",
                            desc={"stage_length": "stage length, nozzle exit to the top of its interstage",
                                  "total_length": "vehicle length"}.get(out, "phase body: section lengths and "
                                                                            "diameters (lvmdo.aero.buildup)"))
            for name in STAGE_INPUTS + FAIRING_INPUTS:
                cols = np.arange(n) if name in STAGE_INPUTS else np.zeros(1, int)
                block = A[:, [lay._col(name, j) for j in cols]] if name in STAGE_INPUTS else \
                    A[:, [lay._col(name)]]
                r, cc = np.nonzero(block)
                if len(r):
                    self.declare_partials(out, name, rows=r, cols=cc, val=block[r, cc])

    def _param_kinds(self, bottom):
        lay, ref = self.options["layout"], self.options["reference"]
        kinds = []
        for _, kind, *_ in lay.sections(bottom, ref):
            kinds += ["length"] if kind == "cylinder" else ["length", "diameter"]
        return kinds

    def _x(self, inputs):
        return np.concatenate([inputs[k] for k in STAGE_INPUTS] + [inputs[k] for k in FAIRING_INPUTS])

    def compute(self, inputs, outputs):
        x = self._x(inputs)
        for out, (A, c) in self._maps.items():
            outputs[out] = A @ x + c


class NozzleProtrusionComp(om.ExplicitComponent):
    """Per stage: the nozzle's protrusion past the aft dome (m) from its exit area and expansion
    ratio: ``p = f (R_e − R_e/√ε) / tan 15°``, R_e = √(A_e/π) (:func:`shapes.nozzle_protrusion`,
    the 80 % bell), the exit diameter (m) and ``exit_fraction`` = exit diameter / stage diameter
    (≤ 1: the nozzle fits inside the skirt or interstage below the stage)."""

    def initialize(self):
        self.options.declare("vec_size", default=1, types=int, lower=1)

    def setup(self):
        n = self.options["vec_size"]
        self.add_input("exit_area", val=np.ones(n), units="m**2")
        self.add_input("eps", val=16.0 * np.ones(n))
        self.add_input("diameter", val=3.0 * np.ones(n), units="m", desc="stage (case) diameter")
        self.add_output("protrusion", val=np.ones(n), units="m")
        self.add_output("exit_diameter", val=np.ones(n), units="m")
        self.add_output("exit_fraction", val=np.ones(n), desc="nozzle exit diameter / stage diameter")
        ar = np.arange(n)
        self.declare_partials("exit_fraction", ["exit_area", "diameter"], rows=ar, cols=ar)
        self.declare_partials("protrusion", ["exit_area", "eps"], rows=ar, cols=ar)
        self.declare_partials("exit_diameter", "exit_area", rows=ar, cols=ar)

    def _eval(self, inputs):
        de = np.sqrt(4.0 * inputs["exit_area"] / np.pi)
        p, dp = gs.nozzle_protrusion(de, inputs["eps"])
        return de, p, dp, 2.0 / (np.pi * de)  # d de / d A_e

    def compute(self, inputs, outputs):
        de, p, _, _ = self._eval(inputs)
        outputs["exit_diameter"], outputs["protrusion"] = de, p
        outputs["exit_fraction"] = de / inputs["diameter"]

    def compute_partials(self, inputs, partials):
        de, _, dp, dde = self._eval(inputs)
        partials["exit_diameter", "exit_area"] = dde
        partials["exit_fraction", "exit_area"] = dde / inputs["diameter"]
        partials["exit_fraction", "diameter"] = -de / inputs["diameter"] ** 2
        partials["protrusion", "exit_area"] = dp["exit_diameter"] * dde
        partials["protrusion", "eps"] = dp["eps"]


class StageStructureComp(om.ExplicitComponent):
    """Per stage (``vec_size``, bottom first): the structure beyond the motor and the dry mass.
    ``skirt_mass`` = interstage (+ the first stage's aft skirt), ``tvc_mass`` = 237.8 (T/p_c)^0.9375
    at the average thrust and the MEOP, ``wiring_mass`` = 1.058 √M_0 L^0.25 with M_0 = m_p + motor
    inert and L the stage length (lvmdo.geometry.structure: Akin's MERs), ``nonmotor_mass`` their
    sum, ``dry_mass`` = motor inert + nonmotor (kg), ``eps`` = dry / (dry + m_p)."""

    def initialize(self):
        self.options.declare("vec_size", default=1, types=int, lower=1)

    def setup(self):
        n = self.options["vec_size"]
        for name, val, units in (("inert_mass", 5000.0, "kg"), ("propellant_mass", 5.0e4, "kg"),
                                 ("interstage_mass", 300.0, "kg"), ("thrust", 1.0e6, "N"),
                                 ("chamber_pressure", 8.0e6, "Pa"), ("stage_length", 10.0, "m")):
            self.add_input(name, val=val * np.ones(n), units=units)
        self.add_input("aft_skirt_mass", val=100.0, units="kg", desc="the first stage's aft skirt")
        for name in ("skirt_mass", "tvc_mass", "wiring_mass", "nonmotor_mass", "dry_mass"):
            self.add_output(name, val=np.ones(n), units="kg")
        self.add_output("eps", val=0.1 * np.ones(n), desc="structural ratio dry / (dry + m_p)")
        ar = np.arange(n)
        self.declare_partials("skirt_mass", "interstage_mass", rows=ar, cols=ar, val=1.0)
        self.declare_partials("skirt_mass", "aft_skirt_mass", rows=[0], cols=[0], val=1.0)
        self.declare_partials("tvc_mass", ["thrust", "chamber_pressure"], rows=ar, cols=ar)
        self.declare_partials("wiring_mass", ["inert_mass", "propellant_mass", "stage_length"], rows=ar, cols=ar)
        every = ["inert_mass", "propellant_mass", "interstage_mass", "thrust", "chamber_pressure", "stage_length"]
        for out in ("nonmotor_mass", "dry_mass", "eps"):
            self.declare_partials(out, every, rows=ar, cols=ar)
            self.declare_partials(out, "aft_skirt_mass", rows=[0], cols=[0])

    def _eval(self, i):
        skirt = i["interstage_mass"] + 0.0  # a copy, complex under complex step
        skirt[0] += i["aft_skirt_mass"][0]
        tvc, dt = st.tvc_mass(i["thrust"], i["chamber_pressure"])
        wire, dw = st.wiring_mass(i["propellant_mass"] + i["inert_mass"], i["stage_length"])
        nonmotor = skirt + tvc + wire
        dry = i["inert_mass"] + nonmotor
        return skirt, tvc, dt, wire, dw, nonmotor, dry

    def compute(self, inputs, outputs):
        skirt, tvc, _, wire, _, nonmotor, dry = self._eval(inputs)
        outputs["skirt_mass"], outputs["tvc_mass"], outputs["wiring_mass"] = skirt, tvc, wire
        outputs["nonmotor_mass"], outputs["dry_mass"] = nonmotor, dry
        outputs["eps"] = dry / (dry + inputs["propellant_mass"])

    def compute_partials(self, inputs, partials):
        _, _, dt, _, dw, _, dry = self._eval(inputs)
        mp = inputs["propellant_mass"]
        tot2 = (dry + mp) ** 2
        one = np.ones_like(mp)
        d_nonmotor = {"inert_mass": dw["gross_mass"], "propellant_mass": dw["gross_mass"], "interstage_mass": one,
                      "thrust": dt["thrust"], "chamber_pressure": dt["chamber_pressure"], "stage_length": dw["length"]}
        partials["tvc_mass", "thrust"], partials["tvc_mass", "chamber_pressure"] = dt["thrust"], dt["chamber_pressure"]
        partials["wiring_mass", "inert_mass"] = partials["wiring_mass", "propellant_mass"] = dw["gross_mass"]
        partials["wiring_mass", "stage_length"] = dw["length"]
        for k, v in d_nonmotor.items():
            d_dry = v + (1.0 if k == "inert_mass" else 0.0)
            partials["nonmotor_mass", k] = v
            partials["dry_mass", k] = d_dry
            partials["eps", k] = (d_dry * mp - dry * (1.0 if k == "propellant_mass" else 0.0)) / tot2
        partials["nonmotor_mass", "aft_skirt_mass"] = partials["dry_mass", "aft_skirt_mass"] = 1.0
        partials["eps", "aft_skirt_mass"] = mp[0] / tot2[0]
