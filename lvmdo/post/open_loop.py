"""The nominal open-loop controls flown through a dispersed model (issue 24, analysis (b)).

A dispersion sample's problem ``tp`` carries the dispersed vehicle, atmosphere and wind; the
nominal optimum's steering u(t) and phase times are integrated through it with the nominal
payload (:func:`lvmdo.post.resimulate.fly`, the re-simulation's integrator), without any guidance:
what the vehicle does if nothing corrects the dispersion. Returned: the final orbit and its errors
against the nominal's and the target's, the extremes of q, q α and the axial acceleration along the
flight (the ODE's own :func:`lvmdo.ode.fused.evaluate` at the integrator's points), the final mass
against the nominal's (the liquid stage's propellant the flight used more or less), and each spent
stage's impact point from its separation state on this flight (:func:`lvmdo.post.stage_impacts.
stage_impacts`, the same descents as a trajectory's).
"""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from lvmdo.constants import R_EQUATOR
from lvmdo.ode.fused import rates_nodes
from lvmdo.orbits.elements import rv_to_elements
from lvmdo.post.resimulate import fly
from lvmdo.post.stage_impacts import stage_impacts


def _elements(r, v) -> dict:
    el = rv_to_elements(r, v)
    return {"a": float(el.a), "e": float(el.e), "inc": float(np.degrees(el.inc)),
            "perigee_altitude": float(el.a * (1 - el.e) - R_EQUATOR),
            "apogee_altitude": float(el.a * (1 + el.e) - R_EQUATOR)}


def _extremes(histories) -> dict:
    q_max = qa_max = ax_max = 0.0
    for _, t, y, u_of, forces in histories:
        if len(t) == 0:
            continue
        t0 = t[0]
        u = np.array([u_of(tt) for tt in t])
        out = rates_nodes(forces.model, y[:, :3], y[:, 3:6], y[:, 6], u, t_phase=t - t0, rates_only=False,
                          **forces.node_inputs(len(t)))
        if "q" in out:
            q_max = max(q_max, float(np.max(out["q"].val)))
            qa_max = max(qa_max, float(np.max(np.abs(out["q_alpha"].val))))
        ax_max = max(ax_max, float(np.max(out["axial_accel"].val)))
    return {"max_q": q_max, "max_q_alpha": qa_max, "max_axial_accel": ax_max}


def open_loop(study, tp, nominal_solution, nominal_payload: float, nominal_orbit: dict | None = None) -> dict:
    """Fly ``nominal_solution``'s controls through ``tp`` (a dispersed problem of ``study``) with
    ``nominal_payload`` (kg); see the module docstring."""
    m0 = tp.plan.vehicle_mass + nominal_payload
    flown = fly(study, tp, nominal_solution, m0, rtol=1e-9, atol=1e-6)
    if not flown["success"]:
        return {"success": False, "message": flown["message"]}
    y = flown["final"]
    orbit = _elements(y[:3], y[3:6])
    nominal_final = float(nominal_solution.phases[-1]["m"][-1])
    out = {"success": True, "orbit": orbit, "final_mass": float(y[6]), "final_mass_error": float(y[6]) - nominal_final,
           **_extremes(flown["histories"])}
    t = study.target
    target = {}
    if t.a is not None:
        target["a"] = t.a
    if t.inc is not None:
        target["inc"] = math.degrees(t.inc)
    if t.perigee_altitude is not None:
        target["perigee_altitude"] = t.perigee_altitude
    out["errors"] = {k: orbit[k] - v for k, v in target.items()}
    if nominal_orbit:
        out["errors_vs_nominal"] = {k: orbit[k] - nominal_orbit[k] for k in ("a", "e", "inc") if k in nominal_orbit}
    if any(ph.jettison for ph in study.phases):
        phases = [{"time": tt, "r": yy[:, :3], "v": yy[:, 3:6], "m": yy[:, 6]} for _, tt, yy, _, _ in flown["histories"]]
        impacts = stage_impacts(study, tp, SimpleNamespace(phases=phases))
        out["impact_points"] = [{k: v for k, v in ip.items() if k != "track"} for ip in impacts]
    return out
