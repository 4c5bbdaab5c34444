"""A user's small design model without a trajectory: two solid stages sized for a ΔV.

The user's problem holds lvmdo's :class:`~lvmdo.api.VehicleDesignGroup` (thrust shape → stage
mass → GLOM of two constant-thrust stages with structural ratios ε), one component of the
user's own (the ideal ΔV of the stack, Tsiolkovsky per stage) and lvmdo's
:class:`~lvmdo.api.StagingComp` (the minimum-GLOM staging by the Lagrange method, thesis Eqs
3.28–3.49, in closed form). SciPy's SLSQP sizes the stages (their thrusts at a fixed burn time)
for minimum GLOM at the mission ΔV; the StagingComp gives the same optimum analytically.

The numbers are thesis Table 3.2's first column: Isp [270, 305] s, ε [0.15, 0.14], payload 150 kg,
ΔV 8007.14 m/s → GLOM 11508.4 kg. Run it from anywhere::

    python examples/embed_staging_design.py

It prints both GLOMs; the exit code is 0 when SLSQP converged onto the Lagrange optimum and the
table's GLOM, 1 otherwise.
"""
import sys

import numpy as np
import openmdao.api as om

from lvmdo import api

G0 = 9.80665  # m/s**2, standard gravity (Isp → exhaust velocity)
ISP = [270.0, 305.0]  # s, thesis Table 3.2
EPS = [0.15, 0.14]  # structural ratios m_s / (m_s + m_p), thesis Table 3.2
PAYLOAD = 150.0  # kg, thesis Table 3.2
DELTA_V = 8007.14  # m/s, the ΔV that reproduces Table 3.2's printed digits
BURN_TIME = 100.0  # s, every stage's (fixed) burn: the thrust then sets the propellant mass
GLOM_TABLE_3_2 = 11508.4  # kg, thesis Table 3.2, first column


class IdealDeltaVComp(om.ExplicitComponent):
    """Ideal ΔV of a serial stack, ΔV = Σ_k g0 Isp_k ln(m0_k / mf_k) with m0_k = payload +
    Σ_{j≥k} m_stage_j and mf_k = m0_k − m_p_k (stage 1 first); analytic partials."""

    def initialize(self):
        self.options.declare("isp", types=list, desc="vacuum Isp per stage (s)")

    def setup(self):
        n = len(self.options["isp"])
        self.add_input("stage_mass", val=np.ones(n), units="kg")
        self.add_input("propellant_mass", val=np.ones(n), units="kg")
        self.add_input("payload_mass", val=1.0, units="kg")
        self.add_output("delta_v", val=0.0, units="m/s")
        self.declare_partials("delta_v", ["stage_mass", "propellant_mass", "payload_mass"])

    def _masses(self, inputs):
        ms, mp = inputs["stage_mass"], inputs["propellant_mass"]
        m0 = inputs["payload_mass"][0] + np.cumsum(ms[::-1])[::-1]
        return m0, m0 - mp

    def compute(self, inputs, outputs):
        m0, mf = self._masses(inputs)
        outputs["delta_v"] = np.sum(G0 * np.asarray(self.options["isp"]) * np.log(m0 / mf))

    def compute_partials(self, inputs, partials):
        m0, mf = self._masses(inputs)
        c = G0 * np.asarray(self.options["isp"])
        per_stage = c * (1.0 / m0 - 1.0 / mf)  # d/dm of term k when m0_k and mf_k both grow by dm
        # stage_mass_j is in m0_k and mf_k of every k <= j
        partials["delta_v", "stage_mass"] = np.cumsum(per_stage)
        partials["delta_v", "propellant_mass"] = c / mf
        partials["delta_v", "payload_mass"] = np.sum(per_stage)


def build_problem() -> om.Problem:
    stages = [api.DesignedStage(name=f"s{k + 1}", isp=isp, structure=api.StructuralRatio(eps))
              for k, (isp, eps) in enumerate(zip(ISP, EPS))]
    prob = om.Problem(name="embed_staging_design", reports=None)
    model = prob.model
    model.add_subsystem("vehicle", api.VehicleDesignGroup(stages=stages, items={"payload": PAYLOAD}))
    model.add_subsystem("dv", IdealDeltaVComp(isp=ISP))
    model.add_subsystem("lagrange", api.StagingComp(num_stages=len(stages)))
    model.connect("vehicle.stage_mass", "dv.stage_mass")
    model.connect("vehicle.mux.propellant_mass", "dv.propellant_mass")
    model.connect("vehicle.mass_payload", "dv.payload_mass")
    for st in stages:
        model.add_design_var(f"vehicle.{st.name}_thrust_initial", lower=1.0e3, upper=1.0e7, ref=1.0e5, units="N")
    model.add_constraint("dv.delta_v", equals=DELTA_V, ref=1.0e3, units="m/s")
    model.add_objective("vehicle.glom", ref=1.0e4)
    prob.driver = api.make_driver("slsqp", tol=1e-12, max_iter=200, print_level=0, coloring=False)
    prob.setup()
    for st in stages:
        prob.set_val(f"vehicle.{st.name}_burn_time", BURN_TIME, units="s")
        # start far from the optimum: 5 t of propellant in each stage
        prob.set_val(f"vehicle.{st.name}_thrust_initial", 5000.0 * st.isp * G0 / BURN_TIME, units="N")
    prob.set_val("lagrange.delta_v", DELTA_V, units="m/s")
    prob.set_val("lagrange.isp", ISP, units="s")
    prob.set_val("lagrange.structural_ratio", EPS)
    prob.set_val("lagrange.payload_mass", PAYLOAD, units="kg")
    return prob


def main() -> int:
    prob = build_problem()
    failed = prob.run_driver()
    glom = float(prob.get_val("vehicle.glom", units="kg")[0])
    glom_lagrange = float(prob.get_val("lagrange.glom", units="kg")[0])
    m_stage = prob.get_val("vehicle.stage_mass", units="kg")
    print(f"GLOM (SLSQP on VehicleDesignGroup): {glom:.2f} kg, stage masses {m_stage[0]:.1f} / {m_stage[1]:.1f} kg")
    print(f"GLOM (Lagrange, StagingComp): {glom_lagrange:.2f} kg")
    print(f"GLOM (thesis Table 3.2): {GLOM_TABLE_3_2:.1f} kg")
    # the table prints 0.1 kg; SLSQP to 1e-12 lands within 0.01 kg of the closed-form optimum
    ok = (not (failed if isinstance(failed, bool) else not failed.success)
          and abs(glom - glom_lagrange) < 0.01 and abs(glom - GLOM_TABLE_3_2) < 0.1)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
