"""The solid motor of a ``thrust_model = "motor"`` design stage as an OpenMDAO component: grain,
throat and nozzle in, what the trajectory and the mass budget need out
(:func:`lvmdo.propulsion.motor_burnback.burnback`; analytic partials, dense — a few inputs).

Inputs: the grain's parameters (:data:`lvmdo.propulsion.grains.GRAIN_PARAMS`, m), ``throat_area``
(m**2), ``eps`` (expansion ratio), ``meop`` (Pa, the case's maximum expected operating pressure).
Outputs:

* ``knots`` (n+1,) N: vacuum thrust at τ_k = k/n of the burn (the phase's ``thrust_knots``),
  ``burn_time`` (s, web burnout), ``isp`` (s, knot-consistent: the phase burns m_p) and
  ``isp_delivered`` (s, η_F C_F,vac c*/g0), ``exit_area`` (m**2, ε A_t);
* ``propellant_mass`` (kg, ρ_p × grain volume), ``impulse`` (N*s, of the knots);
* ``pc_margin`` (n_check,) = p_c(w_j)/MEOP − 1 ≤ 0, ``mass_flux`` (n_check,) kg/m**2/s at the
  aft end (erosive burning), ``port_to_throat`` at ignition;
* ``web_margin`` (m): for BATES, L/2 − (R − r_p) ≥ 0 keeps the web radial (the smooth branch of
  :func:`lvmdo.propulsion.grains.web`); for a tube, R − r_p (the web itself, > 0);
* ``case_diameter`` (m, 2 r_case) and ``case_length`` (m, the grain's) for the case mass.
"""
from __future__ import annotations

import openmdao.api as om

from lvmdo.constants import G0
from lvmdo.propulsion import grains
from lvmdo.propulsion.motor_burnback import burnback

#: grain-parameter names as component inputs (the grain's own names)
_PARAM_UNITS = {"r_port": "m", "r_case": "m", "length": "m"}


class MotorStageComp(om.ExplicitComponent):
    """A designed solid motor (see module docstring). Options: ``kind`` (grain kind), ``integers``
    (e.g. ``{"segments": 4}``), ``propellant`` (mapping rho_p, a, n, c_star, gamma), ``segments``
    (n: linear pieces of the thrust), ``eta_f``, ``n_check``, ``n_quad``."""

    def initialize(self):
        self.options.declare("kind", values=tuple(grains.GRAIN_PARAMS))
        self.options.declare("integers", default=None, types=dict, allow_none=True)
        self.options.declare("propellant", types=dict)
        self.options.declare("segments", types=int, lower=1)
        self.options.declare("eta_f", default=1.0, types=float)
        self.options.declare("n_check", default=21, types=int, lower=2)
        self.options.declare("n_quad", default=24, types=int, lower=4)

    def setup(self):
        kind = self.options["kind"]
        self._keys = grains.GRAIN_PARAMS[kind]
        n = self.options["segments"] + 1
        nc = self.options["n_check"]
        for k in self._keys:
            self.add_input(k, val=1.0, units=_PARAM_UNITS[k], desc=f"grain {k}")
        self.add_input("throat_area", val=0.1, units="m**2", desc="nozzle throat area")
        self.add_input("eps", val=10.0, units=None, desc="nozzle expansion ratio A_e/A_t")
        self.add_input("meop", val=1.0e7, units="Pa", desc="maximum expected operating pressure of the case")
        outs = [("knots", n, "N", "vacuum thrust at tau_k = k/n of the burn"),
                ("burn_time", 1, "s", "web burnout time"),
                ("isp", 1, "s", "knot-consistent Isp: the phase burns the grain's propellant"),
                ("isp_delivered", 1, "s", "delivered vacuum Isp eta_F C_F c*/g0"),
                ("exit_area", 1, "m**2", "nozzle exit area"),
                ("propellant_mass", 1, "kg", "grain propellant mass"),
                ("impulse", 1, "N*s", "vacuum total impulse of the knots (trapezoid)"),
                ("thrust_avg", 1, "N", "average vacuum thrust impulse / burn time"),
                ("pc_margin", nc, None, "p_c / MEOP - 1 over the burn (<= 0)"),
                ("mass_flux", nc, "kg/m**2/s", "aft-end port mass flux over the burn"),
                ("port_to_throat", 1, None, "port-to-throat area ratio at ignition"),
                ("web_margin", 1, "m", "BATES: L/2 - (R - r_p) >= 0; tube: the web"),
                ("case_diameter", 1, "m", "case diameter 2 r_case (the wall's thickness neglected)"),
                ("case_length", 1, "m", "cylindrical case length: the grain's (all BATES segments)")]
        for name, size, units, desc in outs:
            self.add_output(name, shape=(size,), units=units, desc=desc)
        geo = list(self._keys) + ["throat_area"]
        self.declare_partials(["knots", "burn_time", "impulse", "thrust_avg", "pc_margin", "mass_flux"], geo)
        self.declare_partials(["knots", "impulse", "thrust_avg", "isp", "isp_delivered"], "eps")
        self.declare_partials("isp", geo)
        self.declare_partials("exit_area", ["throat_area", "eps"])
        self.declare_partials("propellant_mass", [k for k in self._keys])
        self.declare_partials("port_to_throat", ["r_port", "throat_area"])
        self.declare_partials("web_margin", ["r_port", "r_case"] + (["length"] if kind == "bates" else []))
        self.declare_partials("pc_margin", "meop")
        self.declare_partials("case_diameter", "r_case", val=2.0)
        self.declare_partials("case_length", "length", val=float(self._segments()))

    def _segments(self) -> int:
        return int((self.options["integers"] or {}).get("segments", 1)) if self.options["kind"] == "bates" else 1

    def _run(self, inputs):
        p = {k: float(inputs[k][0]) for k in self._keys}
        p.update(self.options["integers"] or {})
        o = self.options
        return burnback(o["kind"], p, float(inputs["throat_area"][0]), float(inputs["eps"][0]), o["propellant"],
                        o["segments"], eta_f=o["eta_f"], n_quad=o["n_quad"], n_check=o["n_check"])

    def compute(self, inputs, outputs):
        b = self._run(inputs)
        meop = inputs["meop"][0]
        outputs["knots"] = b.thrust_vac
        outputs["burn_time"] = b.burn_time
        outputs["isp"] = b.isp
        outputs["isp_delivered"] = b.isp_delivered
        outputs["exit_area"] = inputs["eps"] * inputs["throat_area"]
        outputs["propellant_mass"] = b.propellant_mass
        outputs["impulse"] = b.impulse
        outputs["thrust_avg"] = b.impulse / b.burn_time
        outputs["pc_margin"] = b.p_check / meop - 1.0
        outputs["mass_flux"] = b.mass_flux
        outputs["port_to_throat"] = b.port_to_throat
        outputs["web_margin"] = self._web_margin(inputs)
        outputs["case_diameter"] = 2.0 * inputs["r_case"]
        outputs["case_length"] = self._segments() * inputs["length"]

    def _web_margin(self, inputs):
        radial = inputs["r_case"] - inputs["r_port"]
        return 0.5 * inputs["length"] - radial if self.options["kind"] == "bates" else radial

    def compute_partials(self, inputs, partials):
        b = self._run(inputs)
        meop = inputs["meop"][0]
        geo = list(self._keys) + ["throat_area"]
        g0m = b.propellant_mass * G0
        for i, k in enumerate(geo):
            partials["knots", k] = b.d_thrust_vac[:, i]
            partials["burn_time", k] = b.d_burn_time[i]
            partials["impulse", k] = b.d_impulse[i]
            partials["thrust_avg", k] = (b.d_impulse[i] - b.impulse * b.d_burn_time[i] / b.burn_time) / b.burn_time
            partials["pc_margin", k] = b.d_p_check[:, i] / meop
            partials["mass_flux", k] = b.d_mass_flux[:, i]
            partials["isp", k] = b.d_impulse[i] / g0m - b.isp * b.d_propellant_mass[i] / b.propellant_mass
        for i, k in enumerate(self._keys):
            partials["propellant_mass", k] = b.d_propellant_mass[i]
        partials["knots", "eps"] = b.d_thrust_vac_eps
        partials["impulse", "eps"] = b.d_impulse_eps
        partials["thrust_avg", "eps"] = b.d_impulse_eps / b.burn_time
        partials["isp", "eps"] = b.d_impulse_eps / g0m
        partials["isp_delivered", "eps"] = b.d_isp_delivered_eps
        partials["exit_area", "throat_area"] = inputs["eps"]
        partials["exit_area", "eps"] = inputs["throat_area"]
        partials["pc_margin", "meop"] = -b.p_check / meop ** 2
        i_rp = self._keys.index("r_port")
        partials["port_to_throat", "r_port"] = b.d_port_to_throat[i_rp]
        partials["port_to_throat", "throat_area"] = b.d_port_to_throat[-1]
        bates = self.options["kind"] == "bates"
        partials["web_margin", "r_port"] = 1.0 if bates else -1.0
        partials["web_margin", "r_case"] = -1.0 if bates else 1.0
        if bates:
            partials["web_margin", "length"] = 0.5
