"""Mass bookkeeping between the trajectory's phases and a designed vehicle (thesis Ch. 5).

In a trajectory study the mass dropped at a separation is a constant of the flight plan
(Eqs 4.70–4.72). In a design the dry mass of a designed stage is a function of its propellant
(m_s = ε/(1−ε) m_p, Eq 3.12, or an MER), so the linkage becomes

    c_k = m_f,k − m_0,k+1 − (D_k + Σ_{j ∈ S_k} m_s,j) = 0,

with D_k the constant part (fairing, undesigned stages) and S_k the designed stages jettisoned at
the end of phase k; and the first phase starts at the gross lift-off mass, m_0,1 − GLOM = 0.
Both are linear: :class:`SeparationMassComp` has constant partials.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om


class SeparationMassComp(om.ExplicitComponent):
    """Residuals c_k (kg) of the designed separations and of the lift-off mass.

    Options: ``separations`` — a list of (name, constant_drop_kg, [designed stage names]) for each
    designed separation; ``stages`` — the designed stage names (inputs ``m_s:<stage>``);
    ``liftoff`` — add ``liftoff`` = m_0 − GLOM.
    Inputs: ``m_final:<name>``, ``m_initial:<name>`` (kg) per separation, ``m_s:<stage>`` (kg),
    ``m_liftoff`` and ``glom`` (kg) with ``liftoff``.
    Outputs: ``c:<name>`` (kg) per separation, ``liftoff`` (kg).
    """

    def initialize(self):
        self.options.declare("separations", types=list)
        self.options.declare("stages", types=list)
        self.options.declare("liftoff", default=True, types=bool)

    def setup(self):
        for st in self.options["stages"]:
            self.add_input(f"m_s:{st}", val=1.0e3, units="kg", desc=f"structural mass of designed stage {st}")
        for name, _, dropped in self.options["separations"]:
            self.add_input(f"m_final:{name}", val=1.0, units="kg", desc=f"mass at the end of phase {name}")
            self.add_input(f"m_initial:{name}", val=1.0, units="kg", desc="mass at the start of the next phase")
            self.add_output(f"c:{name}", val=0.0, units="kg", desc="m_f - m_0,next - dropped mass (= 0)")
            self.declare_partials(f"c:{name}", f"m_final:{name}", val=1.0)
            self.declare_partials(f"c:{name}", f"m_initial:{name}", val=-1.0)
            for st in dropped:
                self.declare_partials(f"c:{name}", f"m_s:{st}", val=-1.0)
        if self.options["liftoff"]:
            self.add_input("m_liftoff", val=1.0, units="kg", desc="initial mass of the first phase")
            self.add_input("glom", val=1.0, units="kg", desc="gross lift-off mass of the design")
            self.add_output("liftoff", val=0.0, units="kg", desc="m_0 - GLOM (= 0)")
            self.declare_partials("liftoff", "m_liftoff", val=1.0)
            self.declare_partials("liftoff", "glom", val=-1.0)

    def compute(self, inputs, outputs):
        for name, const, dropped in self.options["separations"]:
            outputs[f"c:{name}"] = (inputs[f"m_final:{name}"] - inputs[f"m_initial:{name}"] - const
                                    - sum((inputs[f"m_s:{st}"] for st in dropped), np.zeros(1)))
        if self.options["liftoff"]:
            outputs["liftoff"] = inputs["m_liftoff"] - inputs["glom"]
