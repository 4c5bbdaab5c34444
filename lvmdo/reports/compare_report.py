"""Report of ``lvmdo compare``: Table 5.12 (markdown + CSV), the ideal-rocket cross-check of
Tables 5.9–5.11 per design run, thrust-profile and trajectory overlay plots."""
from __future__ import annotations

import csv
import json
from pathlib import Path


def write_compare_report(records, out_dir: Path) -> list[Path]:
    from lvmdo.approaches.compare import fmt, ideal_check, table_rows
    from lvmdo.reports.design_plots import plot_overlays, plot_thrust_profiles

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = table_rows(records)
    labels = [r.label for r in records]
    files = []
    with open(out_dir / "compare.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["quantity", "unit"] + labels)
        for name, unit, values in rows:
            w.writerow([name, unit] + [v if isinstance(v, str) else f"{v:.6g}" for v in values])
    files.append(out_dir / "compare.csv")
    ideal = {r.label: ideal_check(r) for r in records if r.design}
    (out_dir / "compare.json").write_text(json.dumps({"runs": [str(r.path) for r in records],
                                                      "table": [[n, u, v] for n, u, v in rows],
                                                      "ideal": ideal}, indent=2, default=float))
    files.append(out_dir / "compare.json")
    plots = plot_thrust_profiles([(r.label, r.design) for r in records if r.design], out_dir / "plots")
    plots += plot_overlays([(r.label, r.histories) for r in records if r.histories], out_dir / "plots")
    files += plots
    lines = ["# Design comparison (thesis Table 5.12)", "",
             "| quantity | unit | " + " | ".join(labels) + " |", "|---|---|" + "---|" * len(labels)]
    for name, unit, values in rows:
        lines.append(f"| {name} | {unit} | " + " | ".join(fmt(v) for v in values) + " |")
    lines += ["", "m_k is the stage's propellant + structure plus what leaves with it (the fairing with "
              "Vega's stage 2), the bookkeeping of Table 5.12: GLOM = Σ m_k + fixed items + payload.", ""]
    for label, chk in ideal.items():
        lines += [f"## Ideal-rocket cross-check: {label} (Tables 5.9–5.11)", "",
                  f"Total ΔV of the designed stages {chk['total_delta_v']:.1f} m/s; ideal staging of the same ΔV: "
                  f"GLOM {chk['glom_ideal']:.1f} kg.", "",
                  "| stage | Δv (m/s) | ideal Δv (m/s) | % dev. | mass (kg) | ideal mass (kg) | % dev. |",
                  "|---|---|---|---|---|---|---|"]
        for k, st in enumerate(chk["stages"]):
            lines.append(f"| {st} | {chk['delta_v'][k]:.1f} | {chk['delta_v_ideal'][k]:.1f} | "
                         f"{chk['delta_v_deviation_pct'][k]:.2f} | {chk['stage_mass'][k]:.1f} | "
                         f"{chk['stage_mass_ideal'][k]:.1f} | {chk['mass_deviation_pct'][k]:.2f} |")
        lines.append("")
    lines += ["## Plots", ""] + [f"![{p.stem}](plots/{p.name})" for p in plots] + [""]
    lines += ["## Runs", ""] + [f"- `{r.label}`: `{r.path}`" for r in records] + [""]
    (out_dir / "compare.md").write_text("\n".join(lines), encoding="utf-8")
    files.append(out_dir / "compare.md")
    return files
