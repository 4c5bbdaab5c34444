"""The headline masses of a trajectory model as scalar outputs, for a user's own components.

:func:`lvmdo.api.build_model` adds one :class:`HeadlineMassesComp` ``results`` to the group it
builds, so that a component of the user's problem connects to ``<group>.results.final_mass``
instead of slicing the last node of a Dymos timeseries. It is passive: not a design variable,
constraint or objective, so the NLP is the one :func:`lvmdo.trajectory.builder.build_trajectory_problem`
solves.

Inputs (each (1,) kg): ``m_liftoff`` (the first node's mass, or a design's GLOM), ``m_final`` (the
last node's mass, Eq 4.73's objective), ``m_payload`` (the payload: the design variable of a
``max_payload`` study, else the study's value). Outputs (each (1,) kg): ``glom``, ``final_mass``,
``payload_mass``, each equal to its input (partials: the identity).
"""
from __future__ import annotations

import openmdao.api as om

#: output -> input of :class:`HeadlineMassesComp`
HEADLINE_MASSES = {"glom": "m_liftoff", "final_mass": "m_final", "payload_mass": "m_payload"}


class HeadlineMassesComp(om.ExplicitComponent):
    """GLOM, final mass and payload mass as scalar outputs (see module docstring)."""

    def setup(self):
        for out, inp in HEADLINE_MASSES.items():
            self.add_input(inp, val=1.0, units="kg")
            self.add_output(out, val=1.0, units="kg")
            self.declare_partials(out, inp, rows=[0], cols=[0], val=1.0)

    def compute(self, inputs, outputs):
        for out, inp in HEADLINE_MASSES.items():
            outputs[out] = inputs[inp]
