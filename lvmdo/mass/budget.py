"""Upper-stage propellant budget of a restartable liquid stage (thesis Sec. 4.1.1.2, Eq. 4.91).

The loaded propellant ``m_load`` of the last stage is split into (Sec. 4.1.1.2):

* **trajectory corrections**, 0.5 % of the lower stages' ideal delta-V (Eqs. 4.10-4.11):
  ``m_corr = m0 (1 - exp(-0.005 dV_1..N-1 / (Isp g0)))`` with ``m0`` the mass at the
  upper-stage ignition, ``m_payload + m_dry + m_load``;
* **deorbit** from the final orbit to an entry at ``h_e = 100 km`` with flight-path angle
  ``gamma_e = -3 deg`` (Sec. 4.3.1): delta-V from Eq. 4.13 (elliptical orbit, retro-burn at
  apogee; Eq. 4.12 is its ``r_p = r_a`` special case) and propellant by the rocket equation
  Eq. 4.14 applied to the stage after payload separation, whose mass *after* the burn is
  ``m_dry + m_unusable``:  ``m_deorbit = (m_dry + f_u m_load) (exp(dV / (Isp g0)) - 1)``
  (Eq. 4.14 with ``m0 = m_dry + f_u m_load + m_deorbit``);
* **unusable**, ``f_u = 5 %`` of the load;
* what is left, ``m_avail = (1 - f_u) m_load - m_corr - m_deorbit``, may be burnt for orbit
  insertion: Eq. 4.91, ``m_ascent <= m_avail`` (``margin = m_avail - m_ascent >= 0``).

With these two choices of ``m0`` the thesis's Vega budgets close exactly: Table 4.9 (LETO)
deorbit 13.3289 kg and Table 4.13 (PEO, deorbit from the 700 km target circle) 55.2907 kg
are reproduced to 1e-4 kg, and ``m0 = m_payload + 688 + 577`` equals the AVUM-ignition mass
implied by the tables (e.g. 3351 kg for LETO).  See tests/unit/test_budget.py for what is not
reproduced (SSO deorbit, the lower-stage delta-V behind the corrections).
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from lvmdo.constants import DEG, G0, MU_EARTH, R_EQUATOR

__all__ = ["lower_stage_dv", "corrections_propellant", "deorbit_dv_circular",
           "deorbit_dv_elliptical", "deorbit_propellant", "upper_stage_budget",
           "UpperStageBudgetComp", "H_ENTRY", "GAMMA_ENTRY", "F_CORRECTIONS", "F_UNUSABLE"]

#: Entry interface of the deorbit (thesis Sec. 4.3.1): 100 km altitude, -3 deg flight path.
H_ENTRY = 100.0e3
GAMMA_ENTRY = -3.0 * DEG
#: Fraction of the lower-stage delta-V reserved for trajectory corrections (Sec. 4.1.1.2).
F_CORRECTIONS = 0.005
#: Unusable fraction of the loaded upper-stage propellant (Sec. 4.1.1.2).
F_UNUSABLE = 0.05


def lower_stage_dv(isp, mass_ratio):
    """Eq. 4.10: ``sum_k Isp_k g0 ln Lambda_k`` (m/s) over the lower stages."""
    return float(np.sum(np.asarray(isp, float) * G0 * np.log(np.asarray(mass_ratio, float))))


def corrections_propellant(m0, dv_lower, isp, fraction=F_CORRECTIONS):
    """Eq. 4.11: propellant (kg) for ``fraction`` of ``dv_lower`` from mass ``m0``."""
    return m0 * (1.0 - np.exp(-fraction * dv_lower / (isp * G0)))


def deorbit_dv_circular(r_i, r_e=R_EQUATOR + H_ENTRY, gamma_e=GAMMA_ENTRY, mu=MU_EARTH):
    """Eq. 4.12: deboost delta-V (m/s) from a circular orbit of radius ``r_i``."""
    rt = r_i / r_e
    return np.sqrt(mu / r_i) * (1.0 - np.sqrt(2.0 * (rt - 1.0) / ((rt / np.cos(gamma_e))**2 - 1.0)))


def _dv_ell_terms(r_p, r_a, r_e, gamma_e, mu):
    p, a = r_p / r_e, r_a / r_e
    cg = np.cos(gamma_e)
    big_a = 2.0 * p / (a * (a + p))
    den = a**3 - a * cg**2
    big_b = 2.0 * (a - 1.0) / den
    k = np.sqrt(mu / r_e)
    return p, a, cg, big_a, big_b, den, k


def deorbit_dv_elliptical(r_p, r_a, r_e=R_EQUATOR + H_ENTRY, gamma_e=GAMMA_ENTRY, mu=MU_EARTH):
    """Eq. 4.13: deboost delta-V (m/s) at apogee of an orbit with radii ``r_p``, ``r_a``."""
    _, _, cg, big_a, big_b, _, k = _dv_ell_terms(r_p, r_a, r_e, gamma_e, mu)
    return k * (np.sqrt(big_a) - cg * np.sqrt(big_b))


def _dv_ell_partials(r_p, r_a, r_e, gamma_e, mu):
    p, a, cg, big_a, big_b, den, k = _dv_ell_terms(r_p, r_a, r_e, gamma_e, mu)
    da_dp = 2.0 / (a + p)**2
    da_da = -2.0 * p * (2.0 * a + p) / (a**2 * (a + p)**2)
    db_da = (2.0 * den - 2.0 * (a - 1.0) * (3.0 * a**2 - cg**2)) / den**2
    sa, sb = np.sqrt(big_a), np.sqrt(big_b)
    d_rp = k * da_dp / (2.0 * sa) / r_e
    d_ra = k * (da_da / (2.0 * sa) - cg * db_da / (2.0 * sb)) / r_e
    return d_rp, d_ra


def deorbit_propellant(m_end, dv, isp):
    """Eq. 4.14 with the burn ending at mass ``m_end``: ``m_end (exp(dv / (Isp g0)) - 1)``."""
    return m_end * np.expm1(dv / (isp * G0))


def upper_stage_budget(r_p, r_a, m_payload, dv_lower, m_dry, m_load, isp, m_ascent=0.0,
                       f_unusable=F_UNUSABLE, f_corrections=F_CORRECTIONS,
                       r_e=R_EQUATOR + H_ENTRY, gamma_e=GAMMA_ENTRY, mu=MU_EARTH):
    """The budget terms (kg, m/s) as a dict; ``margin`` >= 0 is Eq. 4.91."""
    dv_d = deorbit_dv_elliptical(r_p, r_a, r_e, gamma_e, mu)
    m_unus = f_unusable * m_load
    m_corr = corrections_propellant(m_payload + m_dry + m_load, dv_lower, isp, f_corrections)
    m_deo = deorbit_propellant(m_dry + m_unus, dv_d, isp)
    avail = m_load - m_unus - m_corr - m_deo
    return dict(dv_deorbit=dv_d, m_corrections=m_corr, m_deorbit=m_deo, m_unusable=m_unus,
                m_available=avail, margin=avail - m_ascent)


class UpperStageBudgetComp(om.ExplicitComponent):
    """Upper-stage propellant budget (module docstring); all inputs/outputs scalar (1,).

    Inputs: ``r_p``, ``r_a`` (m, final orbit), ``m_payload``, ``m_dry``, ``m_load``,
    ``m_ascent`` (kg, propellant burnt for orbit insertion), ``dv_lower`` (m/s, Eq. 4.10),
    ``isp`` (s).  Outputs: ``dv_deorbit`` (m/s), ``m_corrections``, ``m_deorbit``,
    ``m_unusable``, ``m_available``, ``margin`` (kg); constrain ``margin >= 0`` (Eq. 4.91).
    Options: ``f_unusable``, ``f_corrections``, ``h_entry`` (m), ``gamma_entry`` (rad).
    """

    def initialize(self):
        self.options.declare("f_unusable", default=F_UNUSABLE, types=float)
        self.options.declare("f_corrections", default=F_CORRECTIONS, types=float)
        self.options.declare("h_entry", default=H_ENTRY, types=float)
        self.options.declare("gamma_entry", default=GAMMA_ENTRY, types=float)

    def setup(self):
        # defaults: Vega AVUM, thesis Table 4.5; 700 km circle
        for name, val, units in (("r_p", R_EQUATOR + 700e3, "m"), ("r_a", R_EQUATOR + 700e3, "m"),
                                 ("m_payload", 1000.0, "kg"), ("m_dry", 688.0, "kg"),
                                 ("m_load", 577.0, "kg"), ("m_ascent", 0.0, "kg"),
                                 ("dv_lower", 0.0, "m/s"), ("isp", 314.6, "s")):
            self.add_input(name, val=val, units=units)
        self.add_output("dv_deorbit", units="m/s", desc="deorbit delta-V, Eq. 4.13")
        for name in ("m_corrections", "m_deorbit", "m_unusable", "m_available", "margin"):
            self.add_output(name, units="kg")
        self.declare_partials("dv_deorbit", ["r_p", "r_a"])
        self.declare_partials("m_corrections", ["m_payload", "m_dry", "m_load", "dv_lower", "isp"])
        self.declare_partials("m_deorbit", ["r_p", "r_a", "m_dry", "m_load", "isp"])
        self.declare_partials("m_unusable", "m_load", val=self.options["f_unusable"])
        for out in ("m_available", "margin"):
            self.declare_partials(out, ["r_p", "r_a", "m_payload", "m_dry", "m_load",
                                        "dv_lower", "isp"])
        self.declare_partials("margin", "m_ascent", val=-1.0)

    def _geo(self):
        return R_EQUATOR + self.options["h_entry"], self.options["gamma_entry"]

    def compute(self, inputs, outputs):
        r_e, g_e = self._geo()
        b = upper_stage_budget(inputs["r_p"], inputs["r_a"], inputs["m_payload"],
                               inputs["dv_lower"], inputs["m_dry"], inputs["m_load"],
                               inputs["isp"], inputs["m_ascent"], self.options["f_unusable"],
                               self.options["f_corrections"], r_e, g_e)
        for k, v in b.items():
            outputs[k] = v

    def compute_partials(self, inputs, J):
        r_e, g_e = self._geo()
        fu, fc = self.options["f_unusable"], self.options["f_corrections"]
        isp, dvl = inputs["isp"], inputs["dv_lower"]
        m_dry, m_load = inputs["m_dry"], inputs["m_load"]
        c = isp * G0
        dv_d = deorbit_dv_elliptical(inputs["r_p"], inputs["r_a"], r_e, g_e)
        d_rp, d_ra = _dv_ell_partials(inputs["r_p"], inputs["r_a"], r_e, g_e, MU_EARTH)
        J["dv_deorbit", "r_p"], J["dv_deorbit", "r_a"] = d_rp, d_ra
        # corrections
        m0 = inputs["m_payload"] + m_dry + m_load
        e1 = np.exp(-fc * dvl / c)
        dc_dm0 = 1.0 - e1
        dc = {"m_payload": dc_dm0, "m_dry": dc_dm0, "m_load": dc_dm0,
              "dv_lower": m0 * e1 * fc / c, "isp": -m0 * e1 * fc * dvl * G0 / c**2}
        # deorbit
        m_end = m_dry + fu * m_load
        e2 = np.exp(dv_d / c)
        dd = {"r_p": m_end * e2 / c * d_rp, "r_a": m_end * e2 / c * d_ra,
              "m_dry": e2 - 1.0, "m_load": fu * (e2 - 1.0), "isp": -m_end * e2 * dv_d * G0 / c**2}
        for k, v in dc.items():
            J["m_corrections", k] = v
        for k, v in dd.items():
            J["m_deorbit", k] = v
        for wrt in ("r_p", "r_a", "m_payload", "m_dry", "m_load", "dv_lower", "isp"):
            val = -dc.get(wrt, 0.0) - dd.get(wrt, 0.0) + (1.0 - fu if wrt == "m_load" else 0.0)
            J["m_available", wrt] = val
            J["margin", wrt] = val
