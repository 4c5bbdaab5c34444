"""The sections of a trajectory study's report.md, built from the summary, the derived
histories and the study (:mod:`lvmdo.reports.trajectory_report` writes them), and the console
tables (:func:`summary_tables`, :func:`orbit_rows`)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from lvmdo.constants import G0
from lvmdo.reports.trajectory_figures import PLOT_NAMES
from lvmdo.writers import finite_number, md_table

__all__ = ["write_markdown", "summary_tables", "orbit_rows", "target_orbit", "ORBIT_ELEMENTS"]

_DEG = 180.0 / math.pi
_DASH = "—"

#: (summary key, label, unit) of the orbit table, thesis Table 4.4
ORBIT_ELEMENTS = [
    ("a", "semi-major axis a", "m"),
    ("e", "eccentricity e", "-"),
    ("i", "inclination i", "deg"),
    ("raan", "RAAN Ω", "deg"),
    ("argp", "argument of perigee ω", "deg"),
    ("ta", "true anomaly θ*", "deg"),
]


# ------------------------------------------------------------------ small helpers
_num = finite_number  # float(x) if x is a finite real number, else None


def _fmt(x, fmt=".6g", unit=""):
    v = _num(x)
    if v is None:
        return _DASH if x is None else str(x)
    return format(v, fmt) + (f" {unit}" if unit else "")


def _lookup(summary: dict, key: str):
    """``summary[key]``, dotted paths (``orbit.a``; a list item by its index, ``design.stages.0.m_p``),
    or a bare orbit element name."""
    obj = summary
    for part in key.split("."):
        if isinstance(obj, dict) and part in obj:
            obj = obj[part]
        elif isinstance(obj, list) and part.isdigit() and int(part) < len(obj):
            obj = obj[int(part)]
        else:
            obj = None
            break
    if obj is None and isinstance(summary.get("orbit"), dict):
        obj = summary["orbit"].get(key)
    return obj


def target_orbit(summary: dict, study) -> dict:
    """Target elements in summary units (m, deg): summary['target'] first, else the study."""
    tgt = dict(summary.get("target") or {})
    spec = getattr(study, "target", None) if study is not None else None
    if spec is not None:
        for key, attr, scale in (("a", "a", 1.0), ("e", "e", 1.0), ("i", "inc", _DEG),
                                 ("raan", "raan", _DEG), ("argp", "argp", _DEG)):
            v = getattr(spec, attr, None)
            if key not in tgt and v is not None:
                tgt[key] = float(v) * scale
    return tgt


def orbit_rows(summary: dict, study=None) -> list[list]:
    """Rows (element, unit, target, achieved, achieved - target) like thesis Table 4.4."""
    orbit = summary.get("orbit") or {}
    tgt = target_orbit(summary, study)
    rows = []
    for key, label, unit in ORBIT_ELEMENTS:
        got, want = _num(orbit.get(key)), _num(tgt.get(key))
        diff = got - want if (got is not None and want is not None) else None
        if diff is not None and unit == "deg":
            diff = (diff + 180.0) % 360.0 - 180.0
        rows.append([label, unit, _target_cell(key, want, tgt),
                     got if got is not None else _DASH, diff if diff is not None else _DASH])
    return rows


def _target_cell(key: str, want, tgt: dict):
    """The target of one element with its tolerance (Eqs 4.101-4.102): a ± tol, e ≤ e_max."""
    if key == "a" and want is not None and _num(tgt.get("a_tolerance")):
        return f"{want:.10g} ± {tgt['a_tolerance']:.6g}"
    if key == "e" and want is None and _num(tgt.get("e_max")) is not None:
        return f"≤ {tgt['e_max']:.6g}"
    return want if want is not None else "free"


def _final_dry_mass(result):
    s = result.summary
    if _num(s.get("final_dry_mass")) is not None:
        return float(s["final_dry_mass"])
    sol = result.data.get("solution")
    return float(sol.final_dry_mass) if sol is not None else None


def _remaining_propellant(result):
    s = result.summary
    if _num(s.get("remaining_propellant")) is not None:
        return float(s["remaining_propellant"])
    mf, mpl, mdry = _num(s.get("final_mass")), _num(s.get("payload_mass")), _final_dry_mass(result)
    if None in (mf, mpl, mdry):
        return None
    return mf - mpl - mdry


def summary_tables(result, study=None) -> list[tuple[str, list[str], list[list]]]:
    """The console tables: key results, and the orbit achieved vs target."""
    s = result.summary
    rows = [
        ["final mass", _num(s.get("final_mass")), "kg"],
        ["final time t_f", _num(s.get("final_time")), "s"],
        ["payload mass", _num(s.get("payload_mass")), "kg"],
        ["remaining propellant", _remaining_propellant(result), "kg"],
        ["lift-off mass", _num(s.get("glom")), "kg"],
    ]
    rows = [[n, v if v is not None else _DASH, u] for n, v, u in rows]
    orbit = [[r[0], r[1], *(_fmt(x, ".9g") if _num(x) is not None else x for x in r[2:4])]
             for r in orbit_rows(s, study)]
    return [("Trajectory result", ["quantity", "value", "unit"], rows),
            ("Target orbit (thesis Table 4.4)", ["element", "unit", "target", "achieved"], orbit)]


# ------------------------------------------------------------------ report.md sections
def _inputs_section(study) -> list[str]:
    if study is None:
        return []
    lines = ["## Inputs", ""]
    veh = getattr(study, "vehicle", None)
    if veh is not None:
        rows = [[st.name, st.count, st.propellant_mass, st.structural_mass,
                 _fmt(st.isp), _fmt(st.thrust), _fmt(st.burn_time)] for st in veh.stages]
        lines += ["### Vehicle", "", f"- payload mass: {_fmt(veh.payload_mass)} kg", "",
                  md_table(["stage", "units", "propellant [kg]", "structure [kg]", "Isp [s]",
                            "thrust/unit [N]", "burn time [s]"], rows), ""]
    aero, env = getattr(study, "aero", None), getattr(study, "environment", None)
    if aero is not None:
        area = aero.reference_area if aero.reference_area is not None else (
            math.pi * aero.diameter**2 / 4.0 if aero.diameter is not None else None)
        lines += [f"- aerodynamics: C_D = {_fmt(aero.cd)}, reference area {_fmt(area, '.6g', 'm^2')}"]
    if env is not None:
        atm = env.atmosphere + (f" (rho0 {_fmt(env.rho0)} kg/m^3, H {_fmt(env.scale_height)} m)"
                                if env.atmosphere == "exponential" else "")
        lines += [f"- atmosphere: {atm}; gravity: {env.gravity}"]
    launch = getattr(study, "launch", None)
    if launch is not None:
        lines += [f"- launch site: latitude {_fmt(launch.latitude * _DEG, '.6g', 'deg')}, longitude "
                  f"{_fmt(launch.longitude * _DEG, '.6g', 'deg')}, altitude {_fmt(launch.altitude, '.6g', 'm')}"
                  f" ({launch.site_definition}); ECI launch-aligned (inertial longitude 0 at lift-off)"]
    lines += [""]
    phases = getattr(study, "phases", None)
    if phases:
        rows = []
        for ph in phases:
            burn = ", ".join(f"{k}×{v}" for k, v in ph.burn.items()) or "coast"
            jet = ", ".join(f"{k}×{v}" for k, v in ph.jettison.items()) or _DASH
            if ph.duration is not None:
                dur = _fmt(ph.duration)
            elif ph.duration_bounds is not None:
                dur = "[" + ", ".join(_fmt(b) for b in ph.duration_bounds) + "]"
            else:
                dur = "free"
            rows.append([ph.name, burn, dur, jet, "yes" if ph.aero else "no"])
        lines += ["### Phases", "", md_table(["phase", "burning", "duration [s]", "jettison at end",
                                              "aero"], rows), ""]
    tgt = getattr(study, "target", None)
    if tgt is not None:
        rows = []
        for key, unit, scale in (("a", "m", 1.0), ("e", "-", 1.0), ("inc", "deg", _DEG),
                                 ("raan", "deg", _DEG), ("argp", "deg", _DEG),
                                 ("perigee_altitude", "m", 1.0), ("apogee_altitude", "m", 1.0)):
            v = getattr(tgt, key, None)
            if v is not None:
                rows.append([key, float(v) * scale, unit])
        lines += ["### Target orbit", "", md_table(["element", "value", "unit"], rows, fmt=".10g"), ""]
    return lines


def _method_section(result, study) -> list[str]:
    nlp = result.summary.get("nlp") or {}
    lines = ["## Method", ""]
    lines += ["Direct collocation: each flight phase is a Dymos phase with the Radau pseudospectral "
              "transcription (Legendre-Gauss-Radau nodes, thesis Sec 2.3 / GPOPS-II); phases are "
              "linked in time, position, velocity and in mass through the jettisoned dry masses; "
              "the terminal orbit is imposed as boundary constraints on the orbit elements.", ""]
    phases = getattr(study, "phases", None) if study is not None else None
    if phases:
        rows = [[ph.name, ph.segments, ph.order, ph.segments * (ph.order + 1)] for ph in phases]
        lines += [md_table(["phase", "segments", "transcription order", "nodes"], rows), ""]
    drv = getattr(study, "driver", None) if study is not None else None
    name = nlp.get("driver") or (drv.name if drv is not None else _DASH)
    extra = f", tol {_fmt(drv.tol)}, max_iter {drv.max_iter}" if drv is not None else ""
    objective = result.summary.get("objective_kind") or (
        study.objective.kind if study is not None and getattr(study, "objective", None) else _DASH)
    guess = result.summary.get("guess") or (study.guess.kind if study is not None and
                                            getattr(study, "guess", None) else _DASH)
    lines += [f"- NLP driver: {name}{extra}", f"- objective: {objective}",
              f"- initial guess: {guess}", ""]
    return lines


def _key_results(result) -> list[str]:
    s = result.summary
    rows = [
        ["final mass", _num(s.get("final_mass")), "kg"],
        ["payload mass", _num(s.get("payload_mass")), "kg"],
        ["final dry mass (upper stage structure)", _final_dry_mass(result), "kg"],
        ["remaining propellant = final − payload − dry", _remaining_propellant(result), "kg"],
        ["final time t_f", _num(s.get("final_time")), "s"],
        ["lift-off mass (GLOM)", _num(s.get("glom")), "kg"],
        ["objective", _num(s.get("objective")), ""],
    ]
    heat = s.get("heat_load") or {}
    if _num(heat.get("Q")) is not None:  # Eq 4.40 over the aero phases
        rows.append(["total heat load Q = ∫ q̇ dt (Eq 4.40)", _num(heat["Q"]) * 1e-6, "MJ/m^2"])
        if _num(heat.get("limit")) is not None:
            rows.append(["heat load limit Q_max", _num(heat["limit"]) * 1e-6, "MJ/m^2"])
    rows = [[n, _DASH if v is None else v, u] for n, v, u in rows]
    return ["### Key results", "", md_table(["quantity", "value", "unit"], rows), ""]


def _phase_section(result, derived) -> list[str]:
    sol = result.data.get("solution")
    rows = []
    if sol is not None:
        for p in sol.phases:
            t, m = p["time"], p["m"]
            rows.append([p.name, float(t[0]), float(t[-1]), float(t[-1] - t[0]), float(m[0]),
                         float(m[-1]), float(m[0] - m[-1])])
    else:
        for p in result.summary.get("phases") or []:
            t0, tf = _num(p.get("t0")), _num(p.get("tf"))
            rows.append([p.get("name", "?"), _fmt(t0), _fmt(tf),
                         _fmt(tf - t0 if None not in (t0, tf) else None),
                         _fmt(p.get("m0")), _fmt(p.get("mf")), _DASH])
    if not rows:
        return []
    lines = ["### Phases", "", md_table(["phase", "t0 [s]", "tf [s]", "duration [s]", "mass start [kg]",
                                         "mass end [kg]", "mass burnt [kg]"], rows), ""]
    if derived is not None:
        trows = []
        for name in derived.phase_names:
            k = derived.slices[name].stop - 1
            trows.append([name, derived["h"][k] * 1e-3, derived["downrange"][k] * 1e-3,
                          derived["v_inertial"][k], derived["v_rel"][k], derived["fpa"][k] * _DEG,
                          derived["heading"][k] * _DEG, derived["lat"][k] * _DEG,
                          derived["lon"][k] * _DEG])
        lines += ["### State at the end of each phase", "",
                  md_table(["phase", "altitude [km]", "downrange [km]", "inertial speed [m/s]",
                            "relative speed [m/s]", "fpa [deg]", "heading [deg]",
                            "geodetic lat [deg]", "longitude [deg]"], trows), "",
                  "Altitude is above the sphere of radius R_e (the model's altitude); the geodetic "
                  "altitude above WGS-84 is in trajectory.csv.", ""]
    return lines


def _extremes_section(derived) -> list[str]:
    if derived is None:
        return []
    t = np.asarray(derived["time"])
    rows = []
    for key, label, scale, unit in (("q", "max dynamic pressure", 1e-3, "kPa"),
                                    ("q_alpha", "max q·alpha", _DEG, "Pa·deg"),
                                    ("heat_flux", "max heat flux", 1e-6, "MW/m^2"),
                                    ("axial_accel", "max axial acceleration", 1.0 / G0, "g"),
                                    ("alpha", "max angle of attack", _DEG, "deg"),
                                    ("h", "max altitude", 1e-3, "km")):
        if key not in derived:
            continue
        y = np.asarray(derived[key], dtype=float)
        if not np.isfinite(y).any():
            continue
        k = int(np.nanargmax(y))
        rows.append([label, y[k] * scale, unit, t[k], str(derived.phase[k])])
    return ["### Path extremes", "", md_table(["quantity", "value", "unit", "time [s]", "phase"], rows), "",
            "The angle of attack is ill-conditioned while the relative speed is small (first "
            "seconds after lift-off); q·alpha is the meaningful load indicator there.", ""]


def _orbit_section(result, study, derived) -> list[str]:
    lines = ["### Target orbit vs achieved (thesis Table 4.4)", "",
             md_table(["element", "unit", "target", "achieved", "achieved − target"],
                      orbit_rows(result.summary, study), fmt=".9g"), ""]
    if derived is not None:
        hp, ha = derived["perigee_alt"][-1], derived["apogee_alt"][-1]
        lines += [f"- injection: perigee altitude {hp * 1e-3:.6g} km, apogee altitude "
                  f"{ha * 1e-3:.6g} km (above R_e), altitude {derived['h'][-1] * 1e-3:.6g} km, "
                  f"inertial speed {derived['v_inertial'][-1]:.6g} m/s", ""]
    return lines


def _nlp_section(result) -> list[str]:
    nlp = result.summary.get("nlp") or {}
    if not nlp:
        return []
    rows = []
    for key, label in (("driver", "driver"), ("iterations", "iterations"), ("n_vars", "variables"),
                       ("n_cons", "constraints"), ("max_violation", "max constraint violation"),
                       ("wall_time", "solve wall time [s]"), ("message", "message")):
        if key in nlp:
            rows.append([label, nlp[key] if nlp[key] is not None else _DASH])
    timing = nlp.get("timing")
    if isinstance(timing, dict):
        rows += [[f"time: {k} [s]", v] for k, v in timing.items()]
    return ["### NLP", "", md_table(["item", "value"], rows), ""]


def _value_cell(v):
    if isinstance(v, np.ndarray):
        return f"array {v.shape}" if v.size > 6 else np.array2string(v, precision=6)
    if isinstance(v, (list, tuple)):
        flat = np.asarray(v, dtype=object).ravel()
        if len(flat) <= 6 and all(_num(x) is not None for x in flat):
            return "[" + ", ".join(_fmt(x) for x in flat) + "]"
        return f"{type(v).__name__} of {len(v)}"
    if isinstance(v, dict):
        return f"dict of {len(v)} ({', '.join(map(str, list(v)[:5]))}{', ...' if len(v) > 5 else ''})"
    if _num(v) is not None and not isinstance(v, (int, np.integer)):
        return float(v)
    return str(v)


def _flat_rows(d: dict, prefix="", depth=0) -> list[list]:
    rows = []
    for k, v in d.items():
        name = f"{prefix}{k}"
        if isinstance(v, dict) and depth < 1 and len(v) <= 12 and k != "histories":
            rows += _flat_rows(v, name + ".", depth + 1)
        else:
            rows.append([name, _value_cell(v)])
    return rows


def _resimulation_section(result) -> list[str]:
    resim = result.data.get("resimulation")
    err = result.summary.get("resimulation_error")
    if resim is None and err is None:
        return []
    lines = ["### Re-simulation (explicit integration of the solved controls)", ""]
    if isinstance(resim, dict) and resim:
        shown = {k: v for k, v in resim.items() if k != "histories"}  # the arrays are not a table
        lines += [md_table(["item", "value"], _flat_rows(shown), fmt=".6g"), ""]
    elif isinstance(err, dict) and err:
        lines += [md_table(["item", "value"], _flat_rows(err), fmt=".6g"), ""]
    elif err is not None:
        lines += [f"- resimulation error: {_fmt(err)}", ""]
    return lines


def _budget_section(result) -> list[str]:
    """Upper-stage propellant budget, as thesis Tables 4.9 / 4.13 / 4.17 (Eq 4.91)."""
    b = result.summary.get("budget")
    if not b:
        return []
    rows = [["orbit insertion (burnt in the upper-stage phases)", b["m_ascent"]],
            ["trajectory corrections (Eq 4.11)", b["m_corrections"]],
            ["deorbiting (Eqs 4.13-4.14)", b["m_deorbit"]],
            ["unusable", b["m_unusable"]],
            ["remaining (Eq 4.91 margin)", b["margin"]],
            ["total loaded", b["m_load"]]]
    return ["### Upper-stage propellant budget (thesis Tables 4.9, 4.13, 4.17)", "",
            md_table(["mission event", "propellant [kg]"], rows, fmt=".7g"), "",
            f"- ideal ΔV of the lower stages behind the corrections (Eq 4.10): {b['dv_lower']:.6g} m/s", ""]


def _impact_section(result) -> list[str]:
    """Nominal impact points of the separated stages (thesis Tables 4.10 / 4.14 / 4.18)."""
    pts = result.summary.get("impact_points")
    if not pts:
        return []
    rows = []
    for p in pts:
        if p.get("impact"):
            rows.append([p["stage"], p["t_sep"], p["mass"], p["lon"], p["lat"], p["downrange"], p["t_impact"],
                         "C_D(Mach)" if p.get("drag") else "vacuum"])
        else:
            rows.append([p["stage"], p["t_sep"], p["mass"], _DASH, _DASH, _DASH, _DASH, p.get("message", "")])
    return ["### Impact points of the separated stages (thesis Tables 4.10, 4.14, 4.18)", "",
            md_table(["stage", "separation [s]", "mass [kg]", "longitude [deg]", "geodetic latitude [deg]",
                      "downrange [km]", "impact [s]", "descent"], rows, fmt=".6g"), ""]


def _refinement_section(result) -> list[str]:
    """Mesh refinement passes (lvmdo.trajectory.refine): per phase, the grid solved first and
    last, Dymos's error estimate on each, and whether the tolerance is met."""
    passes = result.summary.get("refinement")
    if not passes:
        return []
    first, last = passes[0], passes[-1]
    before = {r["phase"]: r for r in first.get("phases", [])}
    rows = []
    for r in last.get("phases", []):
        b = before.get(r["phase"], r)
        rows.append([r["phase"], f"{b['segments']} → {r['segments']}", f"{b['nodes']} → {r['nodes']}",
                     _fmt(b.get("max_error"), ".3g"), _fmt(r.get("max_error"), ".3g"), _fmt(r.get("tolerance"), ".3g"),
                     "yes" if r.get("tolerance_met") else "**no**"])
    steps = ", ".join(f"pass {p['pass']}: {p['nlp'].get('status')} in {p['nlp'].get('iterations')} it."
                      for p in passes)
    return ["### Mesh refinement", "",
            md_table(["phase", "segments before → after", "nodes before → after", "max error before",
                      "max error after", "tolerance", "tolerance met"], rows), "",
            f"- {len(passes) - 1} refinement pass(es) after the first solve ({steps}); error = Dymos's "
            "estimate, max over segments and states of |x_quadrature − x| / (1 + max |x|)", ""]


def _reference_section(result) -> list[str]:
    ref = result.summary.get("reference")
    if not ref:
        return []
    rows = []
    for name, entry in ref.items():
        entry = entry if isinstance(entry, dict) else {"value": entry}
        want = _num(entry.get("value"))
        got = _num(entry["computed"]) if "computed" in entry else _num(_lookup(result.summary, name))
        diff = got - want if None not in (got, want) else None
        rel = diff / abs(want) if (diff is not None and want) else None
        rows.append([name, got if got is not None else _DASH, want if want is not None else _DASH,
                     entry.get("unit", ""), diff if diff is not None else _DASH,
                     f"{rel * 100:.3g} %" if rel is not None else _DASH, entry.get("source", "")])
    return ["### Comparison with published values", "",
            md_table(["quantity", "lvmdo", "reference", "unit", "difference", "relative", "source"],
                     rows, fmt=".8g"), ""]


def _plots_section(plot_paths, run_dir: Path, plot_error) -> list[str]:
    lines = ["## Plots", ""]
    if plot_error:
        lines += [f"**Plots failed**: `{plot_error}`", ""]
    if not plot_paths:
        return lines if plot_error else []
    for path in plot_paths:
        rel = path.relative_to(run_dir).as_posix()
        lines += [f"![{PLOT_NAMES.get(path.stem, path.stem)}]({rel})", ""]
    return lines


# ------------------------------------------------------------------ entry point


def write_markdown(result, study, run_dir, derived, plot_paths, plot_error, extra_lines=()) -> Path:
    """report.md of a trajectory study in ``run_dir``: every section from what is present."""
    name = study.study.name if study is not None else result.summary.get("study", "trajectory")
    lines = []
    if not result.converged:
        lines += [f"> **NOT CONVERGED** — status `{result.status}`. The numbers below are the last "
                  "iterate, not an optimum.", ""]
    lines += [f"# Trajectory study `{name}`", "", f"status: `{result.status}`", ""]
    desc = getattr(getattr(study, "study", None), "description", "") if study is not None else ""
    if desc:
        lines += [desc, ""]
    lines += _inputs_section(study)
    lines += _method_section(result, study)
    lines += list(extra_lines)
    lines += ["## Results", ""]
    if derived is None:
        lines += ["No trajectory solution available (no time histories, tables or plots).", ""]
    lines += _key_results(result)
    lines += _phase_section(result, derived)
    lines += _orbit_section(result, study, derived)
    lines += _extremes_section(derived)
    lines += _nlp_section(result)
    lines += _resimulation_section(result)
    lines += _budget_section(result)
    lines += _impact_section(result)
    lines += _refinement_section(result)
    lines += _reference_section(result)
    if derived is not None:
        lines += ["## Files", "", "- `summary.json`: the result summary (SI units, angles in degrees)",
                  "- `trajectory.csv`: time histories at the collocation nodes of every phase "
                  "(units in the headers, angles in degrees)",
                  "- `trajectory.xlsx`: the same, one sheet per phase plus a summary sheet", ""]
    lines += _plots_section(plot_paths, run_dir, plot_error)
    path = run_dir / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
