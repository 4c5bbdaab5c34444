"""Report of ``lvmdo compare``: Table 5.12 (markdown + CSV) with a column of published values
beside the runs whose study has a ``[reference]`` table, the ideal-rocket cross-check of
Tables 5.9–5.11 per design run, thrust-profile and trajectory overlay plots."""
from __future__ import annotations

import csv
import json
from pathlib import Path

from lvmdo.pipeline.compare import fmt, ideal_check, reference_columns, table_rows
from lvmdo.reports.design_plots import plot_overlays, plot_thrust_profiles


def write_compare_report(records, out_dir: Path) -> list[Path]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    _unique_labels(records)
    rows = table_rows(records)
    refs = reference_columns(records, rows)
    order = _column_order(len(records), refs)  # ("run", i) or ("ref", j): each reference beside its run
    labels = [records[i].label if kind == "run" else refs[i]["label"] for kind, i in order]

    def cells(r, values):
        return [values[i] if kind == "run" else refs[i]["values"][r] for kind, i in order]

    files = []
    with open(out_dir / "compare.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["quantity", "unit"] + labels)
        for r, (name, unit, values) in enumerate(rows):
            w.writerow([name, unit] + [v if isinstance(v, str) else f"{v:.6g}" for v in cells(r, values)])
    files.append(out_dir / "compare.csv")
    ideal = {r.label: ideal_check(r) for r in records if r.design}
    (out_dir / "compare.json").write_text(json.dumps({
        "runs": [str(r.path) for r in records], "labels": [r.label for r in records],
        "table": [[n, u, v] for n, u, v in rows],
        "reference_columns": [{k: c[k] for k in ("label", "runs", "after", "values", "sources")} for c in refs],
        "ideal": ideal}, indent=2, default=float))
    files.append(out_dir / "compare.json")
    plots = plot_thrust_profiles([(r.label, r.design) for r in records if r.design], out_dir / "plots")
    plots += plot_overlays([(r.label, r.histories) for r in records if r.histories], out_dir / "plots")
    files += plots
    lines = ["# Design comparison (thesis Table 5.12)", "",
             "| quantity | unit | " + " | ".join(labels) + " |", "|---|---|" + "---|" * len(labels)]
    for r, (name, unit, values) in enumerate(rows):
        lines.append(f"| {name} | {unit} | " + " | ".join(fmt(v) for v in cells(r, values)) + " |")
    lines += ["", "m_k is the stage's propellant + structure plus what leaves with it (the fairing with "
              "Vega's stage 2), the bookkeeping of Table 5.12: GLOM = Σ m_k + fixed items + payload.", ""]
    for c in refs:
        lines.append(f"- `{c['label']}`: the `[reference]` of {', '.join(f'`{x}`' for x in c['runs'])}: "
                     + "; ".join(c["sources"]))
    if refs:
        lines.append("")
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


def _column_order(n_runs: int, refs: list[dict]) -> list[tuple[str, int]]:
    """The table's value columns: every run, each reference column right after its first run."""
    order = []
    for i in range(n_runs):
        order.append(("run", i))
        order += [("ref", j) for j, c in enumerate(refs) if c["after"] == i]
    return order


def _unique_labels(records) -> None:
    """Runs of the same study share its name: the second and later get their directory's name
    added, so every column (and the ideal check keyed by label) is its own."""
    seen = set()
    for rec in records:
        label, n = rec.label, 1
        while label in seen:  # the same directory twice: numbered
            n += 1
            label = f"{rec.label} ({rec.path.name})" + (f" #{n - 1}" if n > 2 else "")
        rec.label = label
        seen.add(label)
