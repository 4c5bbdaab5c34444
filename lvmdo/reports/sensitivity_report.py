"""Files of ``lvmdo sens``: sensitivity.json, sensitivity.csv, tornado.png, beside the trajectory (design) report."""
from __future__ import annotations

from pathlib import Path

from lvmdo.reports import design_report, trajectory_report
from lvmdo.reports.html import write_html_report
from lvmdo.reports.sensitivity_plots import plot_tornado
from lvmdo.reports.trajectory_report import PLOT_MODULES  # noqa: F401  (the pipeline's plot workers)
from lvmdo.writers import md_table, write_csv, write_json


def rows(sens: dict) -> list[list]:
    out = []
    for p in sens["parameters"]:
        fd = p.get("fd") or {}
        deriv = fd.get("derivative")
        rel = abs(p["derivative"] - deriv) / max(abs(deriv), 1e-300) if deriv is not None else None
        out.append([p["name"], p["unit"], p["value"], p["derivative"], p["elasticity"], fd.get("step"), deriv, rel,
                    fd.get("converged")])
    return out


COLUMNS = ["parameter", "unit", "value", "dJ/dp (multipliers)", "elasticity", "fd step", "dJ/dp (central FD)",
           "relative difference", "fd converged"]


def write_report(result, study, run_dir) -> list[Path]:
    """The sensitivity files first, then the trajectory (or design) report, then its report.md
    section and report.html again with it (also when a plot of the trajectory report failed)."""
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    sens = result.summary["sensitivity"]
    paths = [write_json(run_dir / "sensitivity.json", sens), write_csv(run_dir / "sensitivity.csv", COLUMNS, rows(sens)),
             plot_tornado(sens, run_dir / "tornado.png", title=f"{study.study.name}: J* = "
                          f"{sens['objective_value']:.6g} kg, ±{100 * sens['swing']:g} % per parameter")]
    base = design_report if result.kind == "design" else trajectory_report
    try:
        paths += base.write_report(result, study, run_dir)
    finally:
        k = sens["kkt"]
        warn = "" if sens.get("at_optimum", True) else "**NOT CONVERGED: these are not the optimum's sensitivities.** "
        md = (f"\n## Sensitivities of the optimum (lvmdo sens)\n\n{warn}J* = {sens['objective_value']:.8g} "
              f"({sens['objective']}); KKT residual {k['residual']:.2e}, active rows {k['active']}, "
              f"inequality multipliers of the wrong sign: {k['sign_violations']}.\n\n" + md_table(COLUMNS, rows(sens))
              + "\n\n![tornado](tornado.png)\n")
        with (run_dir / "report.md").open("a", encoding="utf-8") as fh:
            fh.write(md)
        write_html_report(run_dir, result.summary)
    return paths
