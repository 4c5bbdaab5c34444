"""Report of a motor study: summary.json, burnback.csv (the history on the web nodes), plots
(:mod:`lvmdo.reports.motor_plots`), report.md with the performance, masses, fit and the comparison
with the study's ``[reference]`` values, report.html."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from lvmdo.approaches.motor_study import HISTORY_COLUMNS
from lvmdo.reports import render
from lvmdo.reports.html import write_html_report
from lvmdo.result import Result
from lvmdo.writers import finite_number, md_table, write_csv, write_json

#: no plot workers: the burn-back takes milliseconds, a worker's start-up would only add its IPC
#: (the staging report's reasoning, lvmdo.reports.staging_report); matplotlib is imported in process
PLOT_MODULES = ()

#: plot file stem -> caption (lvmdo.reports.motor_plots writes these files)
PLOT_NAMES = {"pressure": "Chamber pressure p_c(t)", "thrust": "Thrust T_vac(t) and T(t) at the altitudes",
              "kn_mass_flux": "K_n and aft-end mass flux", "port_to_throat": "Port-to-throat area ratio"}
_DASH = "—"


def _history(result) -> dict:
    """The arrays the plots and burnback.csv take, from the BurnBack (a run) or the CSV (a rebuild)."""
    hist = result.data["burnback"]
    if isinstance(hist, dict):
        return hist
    out = {attr: getattr(hist, attr) for attr, _ in HISTORY_COLUMNS}
    out["thrust_at"] = {f"{h:g}": th for h, (_, th) in hist.thrust_at.items()}
    return out


def write_report(result, study, run_dir: Path) -> list[Path]:
    run_dir = Path(run_dir)
    s = result.summary
    hist = _history(result)
    files = [write_json(run_dir / "summary.json", s)]
    columns = [h for _, h in HISTORY_COLUMNS] + [f"T(h = {k} m) [N]" for k in hist["thrust_at"]]
    rows = np.column_stack([hist[a] for a, _ in HISTORY_COLUMNS] + list(hist["thrust_at"].values())).tolist()
    files.append(write_csv(run_dir / "burnback.csv", columns, rows))
    fit = s.get("fit") or {}
    j_min = (fit.get("constraints") or {}).get("port_to_throat_start", {}).get("limit")
    jobs = [render.submit("lvmdo.reports.motor_plots:write_motor_plots", run_dir / "plots", hist,
                          (s.get("case") or {}).get("meop"), j_min, label="motor plots")]
    plots, plot_error = render.gather_recorded(jobs, s, run_dir / "summary.json")
    files += plots
    files.append(_write_markdown(result, study, run_dir, plot_error))
    files.append(write_html_report(run_dir, s))
    if plot_error is not None:
        raise plot_error
    return files


def _lookup(summary: dict, key: str):
    node = summary
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def reference_rows(summary: dict) -> list[list]:
    """quantity, lvmdo, reference, unit, difference, relative, source: one row per ``[reference]``
    entry, the lvmdo value the summary key's (dotted) value."""
    rows = []
    for name, entry in (summary.get("reference") or {}).items():
        want, got = finite_number(entry.get("value")), finite_number(_lookup(summary, name))
        diff = got - want if None not in (got, want) else None
        rel = diff / abs(want) if (diff is not None and want) else None
        rows.append([name, _DASH if got is None else got, _DASH if want is None else want, entry.get("unit", ""),
                     _DASH if diff is None else diff, _DASH if rel is None else f"{rel * 100:+.3g} %",
                     entry.get("source", "")])
    return rows


def _performance_rows(s: dict) -> list[list]:
    rows = [["burn time (web burnout)", s["burn_time"], "s"], ["web thickness", s["web"], "m"],
            ["total impulse, vacuum", s["total_impulse"], "N s"],
            ["delivered Isp, vacuum (I / (m_p g0))", s["isp_vac_delivered"], "s"],
            ["vacuum thrust at ignition", s["thrust_vac_start"], "N"],
            ["max vacuum thrust", s["thrust_vac_max"], "N"], ["  at time", s["time_of_thrust_vac_max"], "s"],
            ["vacuum thrust at burnout", s["thrust_vac_end"], "N"], ["average vacuum thrust (I / t_b)",
                                                                   s["thrust_vac_average"], "N"],
            ["p_c at ignition", s["p_c_start"], "Pa"], ["max p_c", s["p_c_max"], "Pa"],
            ["average p_c (time)", s["p_c_average"], "Pa"], ["MEOP", s["case"]["meop"], "Pa"],
            ["MEOP margin (MEOP - max p_c) / MEOP", s["meop_margin"], "-"],
            ["K_n at ignition", s["k_n_start"], "-"], ["max K_n", s["k_n_max"], "-"],
            ["max aft-end mass flux", s["mass_flux_max"], "kg/(m^2 s)"],
            ["min port-to-throat ratio", s["port_to_throat_min"], "-"],
            ["vacuum C_F (with eta_F)", s["c_f_vac"], "-"], ["throat area", s["throat_area"], "m^2"],
            ["exit diameter", s["nozzle"]["exit_diameter"], "m"], ["grain length", s["grain_length"], "m"]]
    for h, a in (s.get("thrust_at_altitude") or {}).items():
        rows += [[f"thrust at h = {float(h) / 1e3:g} km: ignition / max", f"{a['thrust_start']:.6g} / "
                  f"{a['thrust_max']:.6g}", "N"],
                 [f"total impulse at h = {float(h) / 1e3:g} km (p_a = {a['ambient_pressure']:.4g} Pa)",
                  a["total_impulse"], "N s"]]
    return rows


def _write_markdown(result, study, run_dir: Path, plot_error=None) -> Path:
    s = result.summary
    name = study.study.name if study is not None else s.get("study", "motor")
    lines = []
    if not result.converged:
        lines += [f"> **NOT CONVERGED** — status `{result.status}`: " + "; ".join(s.get("notes", [])), ""]
    lines += [f"# Motor study `{name}`", "", f"status: `{result.status}`", ""]
    if study is not None and study.study.description:
        lines += [study.study.description, ""]
    p, g, nz, c = s["propellant"], s["grain"], s["nozzle"], s["case"]
    geo = ", ".join(f"{k} = {v:.6g}" + ("" if k in ("segments", "fins") else " m")
                    for k, v in g.items() if k != "kind")
    lines += ["## Inputs", "",
              f"- propellant: `{p['name']}`: rho_p {p['rho_p']:.6g} kg/m^3, r = a p_c^n with a = {p['a']:.6g} "
              f"m/s/Pa^n ({p['a_source']}), n = {p['n']:.4g} ({p['n_source']}), delivered c* {p['c_star']:.6g} m/s, "
              f"gamma {p['gamma']:.5g}",
              f"- grain: {g['kind']}, {geo}" + (" (fitted)" if (s.get("fit") or {}).get("applied") else ""),
              f"- nozzle: throat diameter {nz['throat_diameter']:.6g} m, expansion ratio {nz['expansion_ratio']:.6g}, "
              f"eta_F {nz['efficiency']:.4g}",
              f"- case: outer diameter {c['diameter']:.6g} m, cylindrical length {c['length']:.6g} m, "
              f"{c['material']}, MEOP {c['meop'] / 1e6:.4g} MPa, safety factor {c['safety_factor']:.3g}", "",
              "## Method", "", s["method"] + ". Equilibrium chamber pressure p_c = (a rho_p c* K_n)^(1/(1-n)), "
              "T_vac = eta_F C_F,vac A_t p_c, T(h) = T_vac - eta_F p_a(h) A_e (no nozzle flow separation), "
              "mdot = p_c A_t / c*; no ignition transient, no tail-off (the tube, BATES and finocyl grains leave no sliver); "
              "mass flux = mdot / A_port at the aft end.", ""]
    lines += ["## Performance", "", md_table(["quantity", "value", "unit"], _performance_rows(s)), ""]
    lines += ["## Masses", "", md_table(["part", "mass [kg]"], [[k, v] for k, v in s["masses"].items()
                                                             if k != "propellant_mass_fraction"]), "",
              f"- propellant mass fraction m_p / (m_p + m_inert): {s['masses']['propellant_mass_fraction']:.4g}; "
              "propellant from the grain volume, inert parts from lvmdo.propulsion.motor_mass.inert_mass (its "
              "relations and their errors on public motors: docs/motors.md)", ""]
    fit = s.get("fit")
    if fit:
        lines += ["## Fit", "", f"SLSQP {'converged' if fit['converged'] else '**did not converge**'} "
                  f"({fit['message']}, {fit['iterations']} iterations), objective sum of squared relative "
                  f"deviations {fit['objective']:.3g}.", "",
                  md_table(["dimension", "start [m]", "fitted [m]", "low [m]", "high [m]"],
                           [[k, v["start"], v["fitted"], v["low"], v["high"]] for k, v in fit["parameters"].items()]),
                  "", md_table(["target", "fitted", "target value", "relative"],
                               [[k, v["fitted"], v["target"], f"{v['relative'] * 100:+.3g} %"]
                                for k, v in fit["targets"].items()]),
                  "", md_table(["constraint", "value", "limit"],
                               [[k, v["value"], v["limit"]] for k, v in fit["constraints"].items()]), ""]
    refs = reference_rows(s)
    if refs:
        lines += ["## Comparison with published values", "",
                  md_table(["quantity", "lvmdo", "reference", "unit", "difference", "relative", "source"], refs,
                           fmt=".8g"), ""]
    lines += render.plots_markdown(run_dir, PLOT_NAMES, plot_error)
    lines += ["## Files", "", "- `summary.json`: the figures (SI)", "- `burnback.csv`: the history on the web "
              "nodes (units in the headers)", ""]
    path = run_dir / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


# ------------------------------------------------------------------ lvmdo report RUN_DIR
def load_result(run_dir, summary: dict, study=None):
    """The Result of a finished motor run from summary.json and burnback.csv."""
    run_dir = Path(run_dir)
    with (run_dir / "burnback.csv").open(newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    header, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    hist = {attr: data[:, k] for k, (attr, _) in enumerate(HISTORY_COLUMNS)}
    hist["thrust_at"] = {h.split("= ", 1)[1].split(" m)")[0]: data[:, k]
                         for k, h in enumerate(header) if h.startswith("T(h = ")}
    return Result("motor", summary.get("status", "failed"), summary, {"burnback": hist})
