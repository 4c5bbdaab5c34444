"""OpenMDAO component of a solid motor's tabulated vacuum thrust (:mod:`lvmdo.propulsion.thrust_table`)."""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from lvmdo.propulsion.thrust_table import ThrustTable

__all__ = ["ThrustTableComp"]


class ThrustTableComp(om.ExplicitComponent):
    """``thrust_vac`` (nn,) N of a tabulated motor at ``time - ignition_time``.

    Options: ``num_nodes``; ``table`` (:class:`ThrustTable`, or a pair ``(t, thrust_vac)``).
    Inputs: ``time`` (nn,) s; ``ignition_time`` (1,) s.  Partials are diagonal in ``time``
    and a column in ``ignition_time`` (d/d t_ign = -dT/dt).
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int)
        self.options.declare("table", desc="ThrustTable or (t, thrust_vac) arrays")

    def setup(self):
        nn = self.options["num_nodes"]
        tab = self.options["table"]
        self._table = tab if isinstance(tab, ThrustTable) else ThrustTable(*tab)
        ar = np.arange(nn)
        self.add_input("time", val=np.zeros(nn), units="s", desc="mission time")
        self.add_input("ignition_time", val=0.0, shape=(1,), units="s",
                       desc="mission time of the motor's ignition")
        self.add_output("thrust_vac", shape=(nn,), units="N", desc="vacuum thrust")
        self.declare_partials("thrust_vac", "time", rows=ar, cols=ar)
        self.declare_partials("thrust_vac", "ignition_time", rows=ar, cols=np.zeros(nn, int))

    def compute(self, inputs, outputs):
        outputs["thrust_vac"] = self._table(inputs["time"] - inputs["ignition_time"][0])

    def compute_partials(self, inputs, partials):
        der = self._table.evaluate(inputs["time"] - inputs["ignition_time"][0])[1]
        partials["thrust_vac", "time"] = der
        partials["thrust_vac", "ignition_time"] = -der
