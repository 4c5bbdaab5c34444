"""OpenMDAO component for minimum-GLOM serial staging (Eqs 3.28–3.49) with exact analytic partials.

Partials. With q = -1/p the multiplier equation (Eq 3.39) reads
G(q, ΔV, C, ε) = Σ_k C_k [ln(1 - q/C_k) - ln ε_k] - ΔV = 0 (sum over active stages), so by the
implicit-function theorem dq/dx = -G_x / G_q with
G_q = -Σ C_k/(C_k - q), G_ΔV = -1, G_C_k = ln Λ_k + q/(C_k - q), G_ε_k = -C_k/ε_k.
Then Λ_k = (1 - q/C_k)/ε_k (Eq 3.37), ΔV_k = C_k ln Λ_k (Eq 3.4),
r_k = 1/λ_k = (Λ_k - 1)/(1 - ε_kΛ_k) (Eq 3.45), m_0,k = m_pl Π_{j>=k} (1 + r_j) (Eq 3.46),
m_k = m_0,k - m_0,k+1, m_s,k = ε_k m_k (Eq 3.48), m_p,k = (1 - ε_k) m_k (Eq 3.49), and the chain rule
gives every partial. Stages fixed at Λ_k = 1 (ΔV too small to use them, see
:mod:`lvmdo.staging.lagrange`) have zero mass and zero local sensitivity.

A failed staging solve (infeasible ΔV or non-physical inputs) raises ``om.AnalysisError`` carrying
the :class:`~lvmdo.staging.errors.StagingInputError` message, so drivers can back off.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from lvmdo.constants import G0
from lvmdo.staging.errors import StagingInputError
from lvmdo.staging.lagrange import optimal_staging

__all__ = ["StagingComp", "staging_sensitivities"]


def staging_sensitivities(res):
    """Jacobians of a :class:`~lvmdo.staging.lagrange.StagingResult` w.r.t. x = [ΔV, C (N), ε (N), m_pl].

    Returns a dict of arrays with 2N + 2 columns: 'q' (2N+2,), 'mass_ratio', 'delta_v_split',
    'stage_mass', 'structural_mass', 'propellant_mass', 'initial_mass' (N, 2N+2), 'glom' (2N+2,).
    """
    n = res.num_stages
    c, eps, lam, act = res.exhaust_velocity, res.structural_ratio, res.mass_ratio, res.active
    q = -1.0 / res.multiplier
    nx = 2 * n + 2
    i_dv, i_c, i_e, i_pl = 0, slice(1, n + 1), slice(n + 1, 2 * n + 1), 2 * n + 1
    ar = np.arange(n)

    # Implicit function theorem on Eq 3.39 (in q).
    g_q = -np.sum(np.where(act, c / (c - q), 0.0))
    g_x = np.zeros(nx)
    g_x[i_dv] = -1.0
    g_x[i_c] = np.where(act, np.log(lam) + q / (c - q), 0.0)
    g_x[i_e] = np.where(act, -c / eps, 0.0)
    dq = -g_x / g_q

    # Eq 3.37: Λ_k = (1 - q/C_k)/ε_k
    d_lam = np.zeros((n, nx))
    d_lam += np.outer(-1.0 / (c * eps), dq)
    d_lam[ar, 1 + ar] += q / (c**2 * eps)
    d_lam[ar, n + 1 + ar] += -lam / eps
    d_lam[~act] = 0.0

    # Eq 3.4: ΔV_k = C_k ln Λ_k
    d_dvk = (c / lam)[:, None] * d_lam
    d_dvk[ar, 1 + ar] += np.log(lam)

    # Eq 3.45: r_k = (Λ_k - 1)/(1 - ε_kΛ_k)
    den = 1.0 - eps * lam
    r = np.where(act, (lam - 1.0) / den, 0.0)
    d_r = ((1.0 - eps) / den**2)[:, None] * d_lam
    d_r[ar, n + 1 + ar] += (lam - 1.0) * lam / den**2
    d_r[~act] = 0.0

    # Eq 3.46: m_0,k = m_pl Π_{j>=k}(1 + r_j); index n is the payload alone.
    m0 = np.append(res.initial_mass, res.payload_mass)
    d_log = d_r / (1.0 + r)[:, None]
    cum = np.vstack([np.cumsum(d_log[::-1], axis=0)[::-1], np.zeros((1, nx))])  # Σ_{j>=k}
    d_m0 = m0[:, None] * cum
    d_m0[:, i_pl] += m0 / res.payload_mass

    d_m = d_m0[:-1] - d_m0[1:]  # m_k = m_0,k - m_0,k+1
    d_ms = eps[:, None] * d_m
    d_ms[ar, n + 1 + ar] += res.stage_mass
    d_mp = d_m - d_ms
    return {"q": dq, "mass_ratio": d_lam, "delta_v_split": d_dvk, "stage_mass": d_m,
            "structural_mass": d_ms, "propellant_mass": d_mp, "initial_mass": d_m0[:-1], "glom": d_m0[0]}


class StagingComp(om.ExplicitComponent):
    """Minimum-GLOM serial staging of ``num_stages`` stages (thesis Eqs 3.28–3.49).

    Inputs: ``delta_v`` (m/s), ``isp`` (N,) s, ``structural_ratio`` (N,), ``payload_mass`` kg.
    Outputs: ``glom`` kg, ``stage_mass``, ``structural_mass``, ``propellant_mass`` (N,) kg,
    ``delta_v_split`` (N,) m/s, ``mass_ratio`` (N,). Stage 1 first.
    """

    def initialize(self):
        self.options.declare("num_stages", types=int, desc="number of serial stages N >= 1")
        self.options.declare("g0", default=G0, types=float, desc="g0 in C = g0 Isp (Eq 3.2), m/s**2")

    def setup(self):
        n = self.options["num_stages"]
        if n < 1:
            raise StagingInputError("num_stages", f"must be >= 1, got {n}", "N >= 1")
        self.add_input("delta_v", val=8000.0, units="m/s", desc="ΔV_mission (Eq 3.24)")
        self.add_input("isp", val=np.full(n, 300.0), units="s", desc="vacuum specific impulse per stage")
        self.add_input("structural_ratio", val=np.full(n, 0.1), desc="ε_k = m_s/(m_s+m_p) (Eq 3.12)")
        self.add_input("payload_mass", val=1000.0, units="kg", desc="payload mass m_pl")
        self.add_output("glom", val=1.0e4, units="kg", desc="gross lift-off mass (Eq 3.47)")
        for name, desc in (("stage_mass", "m_s + m_p per stage (Eq 3.46)"),
                           ("structural_mass", "structural mass (Eq 3.48)"),
                           ("propellant_mass", "propellant mass (Eq 3.49)")):
            self.add_output(name, val=np.ones(n), units="kg", desc=desc)
        self.add_output("delta_v_split", val=np.ones(n), units="m/s", desc="ΔV_k = C_k ln Λ_k")
        self.add_output("mass_ratio", val=np.full(n, 2.0), desc="Λ_k (Eq 3.37)")
        self.declare_partials(["glom", "stage_mass", "structural_mass", "propellant_mass"], "*", method="exact")
        # Λ_k and ΔV_k do not depend on the payload mass (Eqs 3.37, 3.39).
        self.declare_partials(["delta_v_split", "mass_ratio"], ["delta_v", "isp", "structural_ratio"], method="exact")

    def _solve(self, inputs):
        key = np.concatenate([inputs["delta_v"], inputs["isp"], inputs["structural_ratio"],
                              inputs["payload_mass"]]).tobytes()
        cached = getattr(self, "_cache", None)
        if cached is not None and cached[0] == key:
            return cached[1]
        try:
            res = optimal_staging(inputs["isp"], inputs["structural_ratio"], inputs["payload_mass"][0],
                                  inputs["delta_v"][0], g0=self.options["g0"])
        except StagingInputError as err:
            raise om.AnalysisError(f"{self.pathname}: {err}") from err
        self._cache = (key, res)
        return res

    def compute(self, inputs, outputs):
        res = self._solve(inputs)
        outputs["glom"] = res.glom
        for name in ("stage_mass", "structural_mass", "propellant_mass", "delta_v_split", "mass_ratio"):
            outputs[name] = getattr(res, name)

    def compute_partials(self, inputs, partials):
        n = self.options["num_stages"]
        g0 = self.options["g0"]
        sens = staging_sensitivities(self._solve(inputs))
        for out in ("glom", "stage_mass", "structural_mass", "propellant_mass", "delta_v_split", "mass_ratio"):
            jac = np.atleast_2d(sens[out])
            partials[out, "delta_v"] = jac[:, 0:1]
            partials[out, "isp"] = jac[:, 1:n + 1] * g0  # dC/dIsp = g0
            partials[out, "structural_ratio"] = jac[:, n + 1:2 * n + 1]
            if out not in ("delta_v_split", "mass_ratio"):
                partials[out, "payload_mass"] = jac[:, 2 * n + 1:2 * n + 2]
