"""OpenMDAO component for minimum-GLOM serial staging (Eqs 3.28–3.49) with exact analytic partials.

Partials. The staging, with or without fixed drop masses f_k, is the backward pass of
:mod:`lvmdo.staging.drops`: from the top stage's s = s_N (= q without drops) it gives
s_k = C_k(1 - ε_kΛ_k), Λ_k = (1 - s_k/C_k)/ε_k (Eq 3.37 with C_k/a_k), m_0,k = (m_0,k+1 + f_k)
Λ_k(1-ε_k)/(1-ε_kΛ_k) (Eqs 3.9, 3.46) and s_{k-1} = s_k (m_0,k + f_{k-1})/m_0,k, with
forward-mode derivatives w.r.t. x = [ΔV, C, ε, m_pl, f] and s. The root of
G(s, x) = Σ C_k ln Λ_k - ΔV = 0 (Eq 3.39) then gives, by the implicit-function theorem,
ds/dx = -G_x/G_s, and every output's total derivative is Q_x + Q_s ds/dx; m_k = m_0,k - m_0,k+1 - f_k,
m_s,k = ε_k m_k (Eq 3.48), m_p,k = (1 - ε_k) m_k (Eq 3.49), ΔV_k = C_k ln Λ_k (Eq 3.4). Without
drops this is the implicit-function theorem on Eq 3.39 in q. Stages fixed at Λ_k = 1 (ΔV too small
to use them, see :mod:`lvmdo.staging.lagrange`) have zero mass and zero local sensitivity.

A failed staging solve (infeasible ΔV or non-physical inputs) raises ``om.AnalysisError`` carrying
the :class:`~lvmdo.staging.errors.StagingInputError` message, so drivers can back off.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from lvmdo.constants import G0
from lvmdo.staging.drops import backward_pass, columns
from lvmdo.staging.errors import StagingInputError
from lvmdo.staging.lagrange import optimal_staging

__all__ = ["StagingComp", "staging_sensitivities"]


def staging_sensitivities(res):
    """Jacobians of a :class:`~lvmdo.staging.lagrange.StagingResult` w.r.t. x = [ΔV, C (N), ε (N), m_pl, f (N)].

    Returns a dict of arrays with 3N + 2 columns: 'q' (3N+2,), 'mass_ratio', 'delta_v_split',
    'stage_mass', 'structural_mass', 'propellant_mass', 'initial_mass' (N, 3N+2), 'glom' (3N+2,).
    """
    n = res.num_stages
    c, eps, f = res.exhaust_velocity, res.structural_ratio, res.drop_mass
    q = -1.0 / res.multiplier
    col = columns(n)
    nx, i_s = col["size"] - 1, col["s"]
    ar = np.arange(n)
    bp = backward_pass(res.drop_factor[-1] * q, c, eps, res.payload_mass, f, active=res.active, derivatives=True)

    # implicit function theorem on G(s, x) = Σ C_k ln Λ_k - ΔV = 0 (Eq 3.39)
    g_x = bp["d_dv"][:nx].copy()
    g_x[col["dv"]] -= 1.0
    ds = -g_x / bp["d_dv"][i_s]

    def total(d):  # Q_x + Q_s ds/dx
        return d[..., :nx] + d[..., i_s:i_s + 1] * ds

    d_lam = total(bp["d_lam"])
    d_lam[~res.active] = 0.0
    d_dvk = (c / res.mass_ratio)[:, None] * d_lam  # Eq 3.4: ΔV_k = C_k ln Λ_k
    d_dvk[ar, 1 + ar] += np.log(res.mass_ratio)
    d_m0 = total(bp["d_initial_mass"])  # m_0,1..m_0,N, m_pl
    d_m = d_m0[:-1] - d_m0[1:]  # m_k = m_0,k - m_0,k+1 - f_k
    d_m[ar, col["f"].start + ar] -= 1.0
    d_ms = eps[:, None] * d_m  # Eq 3.48
    d_ms[ar, n + 1 + ar] += res.stage_mass
    d_mp = d_m - d_ms  # Eq 3.49
    return {"q": total(bp["d_s_k"])[0], "mass_ratio": d_lam, "delta_v_split": d_dvk, "stage_mass": d_m,
            "structural_mass": d_ms, "propellant_mass": d_mp, "initial_mass": d_m0[:-1], "glom": d_m0[0]}


class StagingComp(om.ExplicitComponent):
    """Minimum-GLOM serial staging of ``num_stages`` stages (thesis Eqs 3.28–3.49).

    Inputs: ``delta_v`` (m/s), ``isp`` (N,) s, ``structural_ratio`` (N,), ``payload_mass`` kg,
    ``drop_mass`` (N,) kg (fixed masses leaving with each stage's structure, default 0:
    :mod:`lvmdo.staging.drops`). Outputs: ``glom`` kg, ``stage_mass``, ``structural_mass``,
    ``propellant_mass`` (N,) kg, ``delta_v_split`` (N,) m/s, ``mass_ratio`` (N,). Stage 1 first.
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
        self.add_input("drop_mass", val=np.zeros(n), units="kg",
                       desc="fixed mass f_k leaving with stage k's structure (fairing, interstage)")
        self.add_output("glom", val=1.0e4, units="kg", desc="gross lift-off mass (Eq 3.47)")
        for name, desc in (("stage_mass", "m_s + m_p per stage (Eq 3.46)"),
                           ("structural_mass", "structural mass (Eq 3.48)"),
                           ("propellant_mass", "propellant mass (Eq 3.49)")):
            self.add_output(name, val=np.ones(n), units="kg", desc=desc)
        self.add_output("delta_v_split", val=np.ones(n), units="m/s", desc="ΔV_k = C_k ln Λ_k")
        self.add_output("mass_ratio", val=np.full(n, 2.0), desc="Λ_k (Eq 3.37)")
        # every output depends on every input (Λ_k and ΔV_k on m_pl and f only through the drops:
        # the a_k of Eq 3.37 with drops are mass ratios; without drops those partials are 0)
        self.declare_partials("*", "*", method="exact")

    def _solve(self, inputs):
        key = np.concatenate([inputs["delta_v"], inputs["isp"], inputs["structural_ratio"],
                              inputs["payload_mass"], inputs["drop_mass"]]).tobytes()
        cached = getattr(self, "_cache", None)
        if cached is not None and cached[0] == key:
            return cached[1]
        try:
            res = optimal_staging(inputs["isp"], inputs["structural_ratio"], inputs["payload_mass"][0],
                                  inputs["delta_v"][0], g0=self.options["g0"], drop_mass=inputs["drop_mass"])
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
            partials[out, "payload_mass"] = jac[:, 2 * n + 1:2 * n + 2]
            partials[out, "drop_mass"] = jac[:, 2 * n + 2:3 * n + 2]
