"""Report of an architecture study: summary.json, the case table (written by the run), report.md
with the ranked architectures, the infeasible ones, the ideal-staging check and the Pareto front,
two plots (:mod:`lvmdo.reports.architecture_plots`: GLOM against the number of stages beside the
ideal staging of Ch. 3, GLOM against dry mass), report.html; each design's own report is in its
case directory."""
from __future__ import annotations

import math
from pathlib import Path

from lvmdo.reports import render
from lvmdo.reports.html import write_html_report
from lvmdo.writers import md_table, write_json

PLOT_MODULES = ("lvmdo.reports.architecture_plots",)
#: plot file stem -> caption (lvmdo.reports.architecture_plots writes these files)
PLOT_NAMES = {"glom_vs_stages": "GLOM against the number of stages: the coupled designs and the ideal staging (Ch. 3)",
              "pareto": "GLOM against dry mass; the Pareto front joined"}
_DASH = "—"


def _num(v, fmt=",.0f") -> str:
    return _DASH if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, fmt)


def _list(v, fmt=",.0f", scale=1.0) -> str:
    return _DASH if not v else " / ".join(format(x * scale, fmt) for x in v)


def ranked_rows(summary: dict) -> list[list]:
    rows = []
    for k, r in enumerate(summary["architectures"], start=1):
        link = f"[{r['architecture']}]({r['run_dir']}/report.md)" if r.get("run_dir") else r["architecture"]
        rows.append([k, link, r.get("status", ""), _num(r.get("glom")), _num(r.get("glom_ideal")),
                     _num(r.get("payload_ratio"), ".4f"), _num(r.get("dry_mass")), _list(r.get("stage_mass")),
                     _list(r.get("thrust"), ",.0f", 1e-3), _list(r.get("burn_time"), ".1f"),
                     _list(r.get("delta_v_split")), _num(r.get("drag_loss")), _num(r.get("gravity_loss"))])
    return rows


def _search_lines(search: dict | None) -> list[str]:
    """The genetic search's generations (lvmdo.pipeline.architecture.run_search)."""
    if not search:
        return []
    rows = [[h["generation"], h["new"], len(set(h["architectures"])), f"`{h['best']}`", _num(h["best_glom"])]
            for h in search["history"]]
    return ["## Genetic search", "", f"{search['designed']} architectures designed and {search['infeasible']} found "
            f"infeasible of the {search['space_size']:,} in the space, in {len(rows)} generation(s) of "
            f"{search['population']} (seed {search['seed']}, crossover {search['crossover']}, elite "
            f"{search['elite']}; lvmdo.drivers.genetic). The best so far after each generation:", "",
            md_table(["generation", "new designs", "distinct", "best so far", "its GLOM [kg]"], rows), ""]


def _write_markdown(result, study, run_dir: Path, plot_error=None) -> Path:
    s = result.summary
    lines = []
    if not result.converged:
        lines += [f"> **NOT CONVERGED** — status `{result.status}`: {s['n_failed']} of {s['n_cases']} designs did "
                  "not converge (their rows below).", ""]
    name = study.study.name if study is not None else s.get("study", "architecture")
    lines += [f"# Architecture study `{name}`", "", f"status: `{result.status}` · {s['n_cases']} architectures "
              f"designed, {s['n_failed']} not converged, {s['n_infeasible']} infeasible · wall time "
              f"{s['wall_time']:.1f} s on {s['ranks']} rank(s)", ""]
    if study is not None and study.study.description:
        lines += [study.study.description, ""]
    lines += [f"Payload {s['payload_mass']:,.0f} kg. Each architecture is a coupled design (min GLOM, constant "
              "or shaped thrust: the case table's thrust_model) of a vehicle built from the requirement "
              "(lvmdo.vehicle.template); the ideal GLOM is its "
              "reference sizing, the Lagrange staging of Ch. 3 (Eq 3.39) for the budget's ΔV (Eq 3.24). Best: "
              f"`{s['best']}`.", "", "## Ranked", "",
              md_table(["#", "architecture", "status", "GLOM [kg]", "ideal GLOM [kg]", "payload ratio", "dry mass [kg]",
                        "stage masses [kg]", "thrust [kN]", "burn times [s]", "ΔV split [m/s]", "drag loss [m/s]",
                        "gravity loss [m/s]"], ranked_rows(s)), ""]
    lines += _search_lines(s.get("search"))
    if s["infeasible"]:
        lines += ["## Infeasible", "", md_table(["architecture", "why"],
                                                [[r["architecture"], r["message"]] for r in s["infeasible"]]), ""]
    checks = [r for r in s["architectures"] if r.get("delta_v_ideal")]
    if checks:
        lines += ["## Ideal cross-check (Tables 5.9-5.11)", "", "The achieved ΔV split of each design against the "
                  "ideal staging of the same total ΔV (deviation per stage, %):", "",
                  md_table(["architecture", "ΔV [m/s]", "ideal ΔV [m/s]", "deviation [%]"],
                           [[r["architecture"], _list(r["delta_v_split"]), _list(r["delta_v_ideal"]),
                             _list(r["delta_v_deviation_pct"], "+.1f")] for r in checks]), ""]
    lines += ["## Pareto front", "", "GLOM against the dry mass (every stage's structure and the fixed items but "
              "payload and fairing), a proxy of the production cost: " + (", ".join(f"`{n}`" for n in s["pareto"])
                                                                          or "none"), ""]
    lines += render.plots_markdown(run_dir, PLOT_NAMES, plot_error)
    path = run_dir / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def write_report(result, study, run_dir: Path) -> list[Path]:
    run_dir = Path(run_dir)
    s = result.summary
    files = [write_json(run_dir / "summary.json", s)]
    jobs = [render.submit("lvmdo.reports.architecture_plots:write_architecture_plots", run_dir / "plots",
                          s["architectures"], s["pareto"], label="architecture plots")]
    plots, plot_error = render.gather_recorded(jobs, s, run_dir / "summary.json")
    files += plots
    files.append(_write_markdown(result, study, run_dir, plot_error))
    files.append(write_html_report(run_dir, s))
    if plot_error is not None:
        raise plot_error
    return files
