"""Impact points of the separated stages after a solve (thesis Sec 4.1.4.2.3, Tables 4.10/4.14/4.18).

Each stage jettisoned at the end of a phase descends from the phase's final state (collocated
r, v) with the mass dropped there (structural + unburnt propellant) — ballistic with drag on a
rotating Earth (:func:`lvmdo.post.impact.impact_point`), C_D(Mach) from the stage's
``descent_cd_table`` (vacuum without one), the study's atmosphere.  Each impact carries its
downsampled descent track (``track``, :func:`lvmdo.post.impact.descent_track`) for the plots.
"""
from __future__ import annotations

import math

import numpy as np

from lvmdo.aero.cd_table import AERO_DIR, load_cd_table
from lvmdo.post.impact import descent_track, impact_point
from lvmdo.propulsion.motor_catalog import resolve_component
from lvmdo.trajectory.dynamics import density_function, sos_function, wind_function


def stage_impacts(study, tp, solution) -> list[dict]:
    density = density_function(study.environment, study.launch)
    sos = sos_function(study.environment, study.launch)
    wind = wind_function(study.environment)
    stages = {s.name: s for s in study.vehicle.stages}
    lat0, lon0 = study.launch.latitude, study.launch.longitude
    out = []
    for spec, plan, ph in zip(study.phases, tp.plan.phases, solution.phases):
        for name, n in spec.jettison.items():
            st = stages[name]
            mass = plan.drop_mass - (study.vehicle.fairing_mass if spec.jettison_fairing else 0.0)
            cd, s_ref = 0.0, 0.0
            if st.descent_cd_table is not None:
                table = load_cd_table(str(resolve_component(st.descent_cd_table, AERO_DIR)))
                cd, s_ref = table, table.s_ref
            try:
                ip = impact_point(ph["r"][-1], ph["v"][-1], mass / n, cd=cd, s_ref=s_ref,
                                  density=density if s_ref > 0 else None, speed_of_sound=sos,
                                  t_sep=float(ph["time"][-1]), launch_lat=lat0, launch_lon=lon0,
                                  keep_history=True, wind=wind)
            except (RuntimeError, ValueError) as exc:
                # reaches orbit, no impact within the time limit, or (an unconverged solution)
                # a separation state below the surface: reported, not raised
                out.append({"stage": name, "phase": spec.name, "t_sep": float(ph["time"][-1]), "mass": mass,
                            "impact": False, "message": str(exc)})
                continue
            out.append({"stage": name, "phase": spec.name, "t_sep": float(ph["time"][-1]), "mass": mass,
                        "impact": True, "t_impact": ip.t, "lat": math.degrees(ip.lat),
                        "lon": math.degrees(ip.lon), "downrange": (ip.downrange or float("nan")) / 1e3,
                        "drag": s_ref > 0, "track": _track(ip, lon0)})
    return out


def _track(ip, launch_lon) -> dict:
    """Downsampled descent ground track for the plots: t (s), lat / lon (deg, geodetic /
    geographic, as the impact point), h (m above R_e, the ascent's altitude), alt_geodetic (m)."""
    tr = descent_track(ip, launch_lon=launch_lon)
    scale = {"lat": 180.0 / math.pi, "lon": 180.0 / math.pi}
    return {k: [float(x) * scale.get(k, 1.0) for x in v] for k, v in tr.items()}


def budget_summary(tp) -> dict | None:
    """The AVUM propellant budget of the solved problem (Tables 4.9, 4.13, 4.17), kg."""
    prob = tp.prob
    try:
        vals = {k: float(np.asarray(prob.get_val(f"budget.{k}", units="kg")).ravel()[0])
                for k in ("m_corrections", "m_deorbit", "m_unusable", "m_available", "margin")}
        vals["m_ascent"] = float(np.asarray(prob.get_val("budget.m_ascent", units="kg")).ravel()[0])
        vals["m_load"] = float(np.asarray(prob.get_val("budget.m_load", units="kg")).ravel()[0])
        vals["dv_lower"] = float(np.asarray(prob.get_val("mass_terms.dv_lower", units="m/s")).ravel()[0])
    except (KeyError, RuntimeError):
        return None
    return vals
