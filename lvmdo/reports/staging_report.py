"""Report of a staging study: summary.json, CSV tables, sweep plots, report.md."""
from __future__ import annotations

from pathlib import Path

from lvmdo.reports.writers import md_table, write_csv, write_json


def write_report(result, study, run_dir: Path) -> list[Path]:
    run_dir = Path(run_dir)
    files = [write_json(run_dir / "summary.json", result.summary)]
    tables = result.data["tables"]
    for title, columns, rows in tables:
        stem = "staging" if title.startswith("Optimal") else "parallel" if title.startswith("Parallel") else "budget"
        files.append(write_csv(run_dir / f"{stem}.csv", columns, rows))
    sweeps = result.data.get("sweeps") or []
    if sweeps:
        from lvmdo.staging.plots import write_sweep_plots

        files += write_sweep_plots(run_dir / "plots", sweeps)
        for sw in sweeps:
            name = sw.figure.replace(" ", "_").replace(".", "_").lower()
            files.append(write_csv(run_dir / f"sweep_{name}.csv", [f"{sw.x_name} [{sw.x_unit}]", "GLOM [kg]", "lambda_t [-]"],
                                   [list(r) for r in sw.rows()]))
    files.append(_write_markdown(result, study, run_dir, sweeps))
    return files


def _write_markdown(result, study, run_dir: Path, sweeps) -> Path:
    s, spec = result.summary, study.staging
    lines = [f"# Staging study `{study.study.name}`", ""]
    if not result.converged:
        lines += [f"**NOT CONVERGED** — status `{result.status}`", ""]
    if study.study.description:
        lines += [study.study.description, ""]
    lines += ["## Inputs", "",
              md_table(["stage", "Isp [s]", "eps [-]"],
                       [[k + 1, i, e] for k, (i, e) in enumerate(zip(spec.isp, spec.structural_ratio))]),
              "", f"- payload mass: {spec.payload_mass:.6g} kg",
              f"- mission delta-V: {s['delta_v_mission']:.6g} m/s" + (" (budget below)" if spec.mission else " (given)"),
              "", "## Method", "",
              "Minimum gross lift-off mass for the given delta-V by the Lagrange-multiplier method "
              "(thesis Eqs 3.28-3.49): the multiplier p solves Eq 3.39 (safeguarded Newton in the "
              "bracket of Eq 3.44), the mass ratios follow, and the second-order condition (Eq 3.38) "
              f"is checked ({'satisfied' if s['second_order_ok'] else 'NOT satisfied'}).", ""]
    lines += ["## Results", ""]
    for title, columns, rows in result.data["tables"]:
        lines += [f"### {title}", "", md_table(columns, rows), ""]
    lines += [f"- GLOM: **{s['glom']:.6g} kg** (stages {s['vehicle_mass_without_payload']:.6g} kg + payload)",
              f"- total payload ratio: {s['total_payload_ratio']:.4g}", ""]
    if "parallel" in s:
        p = s["parallel"]
        lines += [f"- parallel vehicle: GLOM {p['glom']:.6g} kg (stages {p['vehicle_mass_without_payload']:.6g} kg), "
                  f"delta-V {p['delta_v']:.6g} m/s", ""]
    if sweeps:
        lines += ["## Sweeps", ""]
        for sw in sweeps:
            stem = {"Fig 3.6": "glom_vs_stages", "Fig 3.7": "glom_vs_delta_v", "Fig 3.8": "glom_vs_payload"}.get(sw.figure)
            if stem:
                lines += [f"![{sw.figure}](plots/{stem}.png)", ""]
    path = run_dir / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
