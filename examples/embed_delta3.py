"""A user's own OpenMDAO problem with lvmdo's Delta III trajectory inside it.

The problem holds lvmdo's model of the shipped study ``delta3_gto`` (thesis Sec 4.2: Delta III
to GTO, max final mass) as the subsystem ``delta3`` and one component of the user's: the
launch's payload revenue, a price per kilogram times the mass lvmdo delivers to orbit. The user
drops lvmdo's objective and maximizes the revenue instead (the same optimum: the revenue grows
with the final mass), picks the driver (IPOPT with dynamic total coloring), applies lvmdo's
initial guess after ``setup()`` and solves.

Run it from anywhere (it reads only the study shipped with lvmdo)::

    python examples/embed_delta3.py

It prints the final mass (the thesis / GPOPS optimum: 7529.70 kg) and the revenue; the exit
code is 0 when IPOPT converged, 1 otherwise. OpenMDAO writes its coloring files under
``./embed_delta3_out/`` as for any problem of that name.
"""
import sys

import numpy as np
import openmdao.api as om

from lvmdo import api

#: $/kg to GTO the user's revenue model charges (an illustrative price, not a lvmdo number)
PRICE_PER_KG = 20_000.0


class RevenueComp(om.ExplicitComponent):
    """Payload revenue R = price × (mass delivered to orbit) ($), with its analytic partial."""

    def initialize(self):
        self.options.declare("price", types=float, desc="$/kg delivered")

    def setup(self):
        self.add_input("delivered_mass", val=1.0, units="kg")
        self.add_output("revenue", val=0.0, units="USD")
        self.declare_partials("revenue", "delivered_mass", rows=[0], cols=[0], val=self.options["price"])

    def compute(self, inputs, outputs):
        outputs["revenue"] = self.options["price"] * inputs["delivered_mass"]


def main() -> int:
    study = api.load_study("delta3_gto")
    model = api.build_model(study, objective=False)  # the revenue is this problem's objective

    prob = om.Problem(name="embed_delta3", reports=None)
    prob.model.add_subsystem("delta3", model.group)
    prob.model.add_subsystem("revenue", RevenueComp(price=PRICE_PER_KG))
    prob.model.connect("delta3." + model.outputs["final_mass"], "revenue.delivered_mass")
    # scaled like lvmdo's own objective (final mass / 1e4 kg, maximized): the revenue / (price 1e4 kg)
    prob.model.add_objective("revenue.revenue", ref=-PRICE_PER_KG * 1.0e4)

    prob.driver = api.make_driver("ipopt", tol=1e-6, max_iter=500, print_level=0,
                                  mu_strategy="adaptive", nlp_scaling_method="gradient-based",
                                  bound_mult_init_method="mu-based")
    prob.setup(mode="fwd")  # forward mode: a trajectory NLP has more constraints than variables
    model.apply_guess(prob, path="delta3")
    failed = prob.run_driver()

    final_mass = float(prob.get_val("delta3." + model.outputs["final_mass"], units="kg")[0])
    revenue = float(np.asarray(prob.get_val("revenue.revenue"))[0])
    print(f"final mass: {final_mass:.2f} kg")
    print(f"payload revenue: {revenue / 1e6:.2f} M$ at {PRICE_PER_KG:.0f} $/kg")
    return 1 if (failed if isinstance(failed, bool) else not failed.success) else 0


if __name__ == "__main__":
    sys.exit(main())
