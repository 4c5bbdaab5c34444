"""Mass bookkeeping between phases for the payload objective and the propellant budget.

``PhaseMassTermsComp`` takes the initial and final mass of selected phases and returns

* ``m_ascent`` = Σ (m_0 − m_f) over the upper-stage phases: propellant burnt for orbit
  insertion (left side of Eq 4.91);
* ``dv_lower`` = Σ Isp_k g0 ln(m_0,k / m_f,k) over the lower-stage powered phases: their ideal
  ΔV (Eq 4.10), which sizes the trajectory-correction reserve (Eq 4.11).
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from lvmdo.constants import G0


class PhaseMassTermsComp(om.ExplicitComponent):
    """Inputs ``m0_<phase>``, ``mf_<phase>`` (kg) of every phase in ``upper`` and ``lower``."""

    def initialize(self):
        self.options.declare("upper", types=list, desc="phase names burning the upper stage")
        self.options.declare("lower", types=list, desc="[(phase name, Isp s)] of the lower powered phases")

    def setup(self):
        names = list(self.options["upper"]) + [n for n, _ in self.options["lower"]]
        for n in dict.fromkeys(names):
            self.add_input(f"m0_{n}", val=1.0, units="kg")
            self.add_input(f"mf_{n}", val=1.0, units="kg")
        self.add_output("m_ascent", val=0.0, units="kg", desc="upper-stage propellant burnt (Eq 4.91)")
        self.add_output("dv_lower", val=0.0, units="m/s", desc="ideal ΔV of the lower stages (Eq 4.10)")
        for n in self.options["upper"]:
            self.declare_partials("m_ascent", f"m0_{n}", val=1.0)
            self.declare_partials("m_ascent", f"mf_{n}", val=-1.0)
        for n, _ in self.options["lower"]:
            self.declare_partials("dv_lower", [f"m0_{n}", f"mf_{n}"])

    def compute(self, inputs, outputs):
        outputs["m_ascent"] = sum(inputs[f"m0_{n}"] - inputs[f"mf_{n}"] for n in self.options["upper"])
        outputs["dv_lower"] = sum(isp * G0 * np.log(inputs[f"m0_{n}"] / inputs[f"mf_{n}"])
                                  for n, isp in self.options["lower"])

    def compute_partials(self, inputs, partials):
        for n, isp in self.options["lower"]:
            partials["dv_lower", f"m0_{n}"] = isp * G0 / inputs[f"m0_{n}"]
            partials["dv_lower", f"mf_{n}"] = -isp * G0 / inputs[f"mf_{n}"]
