"""Piecewise-linear vacuum thrust at the trajectory's nodes from designed knots (Sec 5.2.1, Fig 5.13).

The ODE-side counterpart of :class:`~lvmdo.design.thrust_shape.ThrustShapeComp`: the knots
K_0..K_n sit at the fractions m/n of the burn time t_b; at a node with time since ignition
t = time − ignition_time, τ = t/t_b, segment i = ⌊nτ⌋ (clipped to 0..n−1), w = nτ − i, and

    T_vac = (1 − w) K_i + w K_{i+1}.

It drops in where :class:`lvmdo.propulsion.thrust_table.ThrustTableComp` serves a tabulated motor
(same ``time`` / ``ignition_time`` inputs, same ``thrust_vac`` output feeding ``PropulsionComp``,
which gives ṁ = −T_vac/(Isp g0) so the phase burns exactly ``ThrustShapeComp.propellant_mass`` over
t_b). τ is clamped to [0, 1]: the phase that burns the motor lasts t_b, and at its ends the end
knots hold (zero time derivative outside, never the tail-off jump to 0 that would make the
Jacobian discontinuous at the last node).

Partials: dT/dtime = n (K_{i+1} − K_i)/t_b (diagonal), dT/d ignition_time = −dT/dtime (column),
dT/dt_b = −τ n (K_{i+1} − K_i)/t_b (column), dT/dK = hat-function weights. The segment of a node moves
with t/t_b, so the (nn, n+1) knot block is declared dense; with the phase duration equal to t_b
(the thesis's formulation) each row has only two non-zeros, which the coloring finds.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

__all__ = ["KnotThrustComp"]


class KnotThrustComp(om.ExplicitComponent):
    """``thrust_vac`` (nn,) N from ``knots`` (n_knots,) N over ``burn_time`` s; see the module docstring.

    Options: ``num_nodes``; ``n_knots`` (≥ 2: n segments + 1, ThrustShapeComp's ``knots`` size).
    Inputs: ``time`` (nn,) s; ``ignition_time`` (1,) s; ``knots`` (n_knots,) N; ``burn_time`` (1,) s.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int)
        self.options.declare("n_knots", types=int, lower=2)

    def setup(self):
        nn, nk = self.options["num_nodes"], self.options["n_knots"]
        ar = np.arange(nn)
        zeros = np.zeros(nn, int)
        self.add_input("time", val=np.zeros(nn), units="s", desc="mission time")
        self.add_input("ignition_time", val=0.0, shape=(1,), units="s", desc="mission time of the motor's ignition")
        self.add_input("knots", val=np.full(nk, 1.0e6), units="N", desc="vacuum thrust at fractions m/n of t_b")
        self.add_input("burn_time", val=90.0, shape=(1,), units="s", desc="burn time t_b")
        self.add_output("thrust_vac", shape=(nn,), units="N", desc="vacuum thrust")
        self.declare_partials("thrust_vac", "time", rows=ar, cols=ar)
        self.declare_partials("thrust_vac", ["ignition_time", "burn_time"], rows=ar, cols=zeros)
        self.declare_partials("thrust_vac", "knots")

    def _locate(self, inputs):
        n = self.options["n_knots"] - 1
        tb = inputs["burn_time"][0]
        tau = (inputs["time"] - inputs["ignition_time"][0]) / tb
        tau_r = np.real(tau)
        inside = (tau_r > 0.0) & (tau_r < 1.0)
        tau = np.where(tau_r <= 0.0, 0.0, np.where(tau_r >= 1.0, 1.0, tau))
        i = np.clip(np.floor(np.real(tau) * n).astype(int), 0, n - 1)
        w = tau * n - i
        return n, tb, tau, i, w, inside

    def compute(self, inputs, outputs):
        _, _, _, i, w, _ = self._locate(inputs)
        k = inputs["knots"]
        outputs["thrust_vac"] = (1.0 - w) * k[i] + w * k[i + 1]

    def compute_partials(self, inputs, partials):
        n, tb, tau, i, w, inside = self._locate(inputs)
        k = inputs["knots"]
        slope = np.where(inside, n * (k[i + 1] - k[i]) / tb, 0.0)  # dT/dt (N/s)
        partials["thrust_vac", "time"] = slope
        partials["thrust_vac", "ignition_time"] = -slope
        partials["thrust_vac", "burn_time"] = -tau * slope
        nn = self.options["num_nodes"]
        jk = np.zeros((nn, n + 1), dtype=w.dtype)
        ar = np.arange(nn)
        jk[ar, i] += 1.0 - w
        jk[ar, i + 1] += w
        partials["thrust_vac", "knots"] = jk
