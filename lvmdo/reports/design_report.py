"""Design-study report: the trajectory report of the optimal vehicle plus the design tables
(thesis Tables 5.3–5.7, 5.12 columns): per designed stage m_p, m_s, T_avg, t_b, the thrust knots,
and the GLOM split into stages and fixed items; for a serial-equivalent design (Sec 5.1.2) the
vehicle converted back to boosters + core (Table 5.2's 2SLV), its phases against the serial
optimum's and its maximum-payload flight (``design.parallel`` of ``summary.json``)."""
from __future__ import annotations

import csv
from pathlib import Path

from lvmdo.reports import trajectory_report
from lvmdo.reports.design_plots import plot_thrust_profiles
from lvmdo.reports.design_sections import active_text, geometry_section, limits_section, motor_section, split_section
from lvmdo.reports.trajectory_report import PLOT_MODULES  # noqa: F401  (the plot workers' imports)
from lvmdo.reports.trajectory_report import load_result as trajectory_result
from lvmdo.result import Result


def write_report(result, study, run_dir) -> list[Path]:
    design = result.summary["design"]

    def design_part(run_dir: Path):
        plots = plot_thrust_profiles([(result.summary.get("study", "design"), design)], run_dir / "plots",
                                     prefix="design_thrust")
        figs = [f"![{p.stem}](plots/{p.name})" for p in plots] + [""]

        text = (design_section(result.summary) + split_section(result.summary) + limits_section(result.summary)
                + motor_section(result.summary) + geometry_section(result.summary))
        return text + figs, [_write_design_csv(design, run_dir / "design.csv"), *plots]

    files = trajectory_report.write_report(result, result.data.get("study") or study, Path(run_dir), extra=design_part)
    par = [parallel_table(design["parallel"])] if design.get("parallel") else []
    result.data["tables"] = [design_table(design)] + par + result.data.get("tables", [])
    return files


def load_result(run_dir, summary: dict, study=None):
    """The design run's Result from its run directory (``lvmdo report``): the trajectory of the
    optimal vehicle as :func:`lvmdo.reports.trajectory_report.load_result` reads it."""
    res = trajectory_result(run_dir, summary, study)
    return Result("design", res.status, res.summary, res.data)


def _write_design_csv(design: dict, path: Path) -> Path:
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["stage", "m_p [kg]", "m_s [kg]", "m_stage [kg]", "T_avg [kN]", "T_max [kN]", "T_min [kN]",
                    "t_b [s]", "segments", "knots [kN]"])
        for s in design["stages"]:
            w.writerow([s["name"], f"{s['m_p']:.1f}", f"{s['m_s']:.1f}", f"{s['m_stage']:.1f}",
                        f"{s['T_avg'] / 1e3:.2f}", f"{s['T_max'] / 1e3:.2f}", f"{s['T_min'] / 1e3:.2f}",
                        f"{s['t_b']:.2f}", s["segments"], " ".join(f"{k / 1e3:.1f}" for k in s["knots"])])
        for name, value in design["fixed_items"].items():
            w.writerow([name, "", "", f"{value:.1f}"])
        w.writerow(["GLOM", "", "", f"{design['glom']:.1f}"])
    return path


def design_section(summary: dict) -> list[str]:
    d = summary["design"]
    lines = [f"## Designed vehicle ({d['approach']})", "",
             f"GLOM **{d['glom']:.1f} kg** for the desired payload {d['payload_mass']:.1f} kg.", "",
             *_fairing_lines(d),
             "| stage | m_p (kg) | m_s (kg) | stage (kg) | T_avg (kN) | T_max (kN) | T_min (kN) | t_b (s) | thrust |",
             "|---|---|---|---|---|---|---|---|---|"]
    for s in d["stages"]:
        model = "constant" if not s["segments"] else f"{s['segments']} linear pieces"
        lines.append(f"| {s['name']} | {s['m_p']:.1f} | {s['m_s']:.1f} | {s['m_stage']:.1f} | {s['T_avg'] / 1e3:.2f} | "
                     f"{s['T_max'] / 1e3:.2f} | {s['T_min'] / 1e3:.2f} | {s['t_b']:.2f} | {model} |")
    for name, value in d["fixed_items"].items():
        lines.append(f"| {name} (fixed) | | | {value:.1f} | | | | | |")
    lines += [f"| **GLOM** | | | **{d['glom']:.1f}** | | | | | |", ""]
    for step in d.get("strategy_steps", []):
        lines.append(f"- step `{step['name']}`: {step['status']}, {step['iterations']} iterations, "
                     f"{step['wall_time']:.1f} s, GLOM {step['glom']:.1f} kg")
    if d.get("strategy_steps"):
        lines.append("")
    if d.get("parallel"):
        lines += parallel_section(d["parallel"])
    return lines


def _flight_head(f: dict, bold: str = "") -> str:
    """'2SLV flown: <status>', or the flight's failure stated (``bold``: markdown emphasis for it)."""
    if f["status"] in ("optimal", "acceptable"):
        return f"2SLV flown: {f['status']}"
    return f"{bold}2SLV flight NOT CONVERGED{bold} ({f['status']})"


def _flight_line(f: dict) -> str:
    """One line on the converted vehicle's maximum-payload flight (a failure is stated, not hidden)."""
    if f.get("payload_max") is None:
        return f"**2SLV not flown**: {f.get('message', '')}"
    head = _flight_head(f, bold="**")
    return (f"{head}, maximum payload **{f['payload_max']:.1f} kg** against the desired "
            f"{f['payload_desired']:.1f} kg ({f['difference']:+.1f} kg), {f['iterations']} iterations, "
            f"max violation {f['max_violation']:.2g} (run `{f['run_dir']}/`).")


def parallel_section(p: dict) -> list[str]:
    """The optimal serial vehicle converted back to boosters + core (Table 5.2) and the 2SLV flown."""
    lines = ["## Converted parallel vehicle (2SLV, Table 5.2)", ""]
    if p.get("error"):
        return lines + [f"Not converted: {p['error']}", ""]
    flight = p.get("flight")
    if flight:
        lines += [_flight_line(flight), ""]
    lines += [f"The 2SLV: identical units at their fixed unit mass flows (Sec 5.1.1; t_b = m_p/ṁ, T = Isp g0 ṁ, "
              f"Eqs 5.1–5.2), GLOM {p['glom']:.1f} kg. {p['note'][0].upper() + p['note'][1:]}.", "",
              "| stage | units | m_p (kg) | m_s (kg) | T (kN) | ṁ (kg/s) | t_b (s) |", "|---|---|---|---|---|---|---|"]
    lines += [f"| {s['name']} | {s['count']} | {s['m_p']:.1f} | {s['m_s']:.1f} | {s['thrust'] / 1e3:.2f} | "
              f"{s['mass_flow']:.3f} | {s['t_b']:.2f} |" for s in p["stages"]]
    lines += ["", "Phases of the 2SLV against its serial optimum (Δ = 2SLV − serial; ideal ΔV "
              f"{p['delta_v_ideal']:.1f} against {p['serial_delta_v_ideal']:.1f} m/s):", "",
              "| phase | duration (s) | serial t_k (s) | m_p (kg) | Δm_p (kg) | drop (kg) | Δdrop (kg) |",
              "|---|---|---|---|---|---|---|"]
    lines += [f"| {ph['name']} | {ph['duration']:.2f} | {ph['serial_duration']:.2f} | {ph['m_p']:.1f} | "
              f"{ph['delta_m_p']:+.1f} | {ph['m_drop']:.1f} | {ph['delta_m_drop']:+.1f} |" for ph in p["phases"]]
    ex = p["exact"]
    lines += ["", "Exact variant, one unit type per booster group (the serial vehicle's flight plan, phases "
              f"t_k; GLOM {ex['glom']:.1f} kg): " + ", ".join(
                  f"{s['name']} {s['count']} × {s['m_p']:.1f} kg ({s['t_b']:.2f} s)" for s in ex["stages"]) + ".", ""]
    return lines


def parallel_table(p: dict):
    """(title, columns, rows) of the 2SLV for the terminal, its flight in the title."""
    f = p.get("flight") or {}
    if p.get("error"):
        title = f"2SLV: not converted ({p['error']})"
    elif f.get("payload_max") is None:
        title = f"2SLV (not flown{': ' + f['message'] if f.get('message') else ''})"
    else:
        title = f"{_flight_head(f)}, payload {f['payload_max']:.1f} kg (desired {f['payload_desired']:.1f}, {f['difference']:+.1f} kg)"
    rows = [(s["name"], s["count"], s["m_p"], s["m_s"], s["thrust"] / 1e3, s["t_b"]) for s in p["stages"]]
    if not p.get("error"):
        rows.append(("GLOM", "", p["glom"], "", "", ""))
    return (title, ["stage", "units", "m_p [kg]", "m_s [kg]", "T [kN]", "t_b [s]"], rows)


def _fairing_lines(d: dict) -> list[str]:
    """The fairing bookkeeping (``[design] fairing``) and where the staging drops the fixed items."""
    stack = d.get("staging_stack")
    if stack is None or "fairing" not in d:  # a run from before the bookkeeping was recorded
        return []
    where = {item: w for item, w, _ in stack["parts"]}
    if d["fairing"] == "in_stage":
        text = "the fairing is counted in the structure of the stage it leaves with (thesis Table 5.12)"
    elif where.get("fairing") == "payload":
        text = "the fairing is a fixed mass still attached after the last designed stage"
    elif where.get("fairing") == "before":
        text = "the fairing is a fixed mass dropped before the first designed stage burns"
    elif "fairing" in where:
        text = f"the fairing is a fixed mass dropped with {where['fairing']}"
    else:
        text = "no fairing"
    return [f"Fairing bookkeeping: `{d['fairing']}` — {text}; staging payload (above the last designed "
            f"stage) {stack['payload_mass']:.1f} kg.", ""]


def design_table(d: dict):
    """(title, columns, rows) of the designed vehicle for the terminal (with the active bounds,
    :func:`lvmdo.reports.design_sections.active_text`)."""
    rows = [(s["name"], s["m_p"], s["m_s"], s["T_avg"] / 1e3, s["t_b"], active_text(s)) for s in d["stages"]]
    rows += [(name + " (fixed)", "", "", "", "", "") for name in d["fixed_items"]]
    rows.append(("GLOM", d["glom"], "", "", "", ""))
    return (f"Designed vehicle ({d['approach']})",
            ["stage", "m_p [kg]", "m_s [kg]", "T_avg [kN]", "t_b [s]", "active bounds"], rows)
