"""Report of a DOE / trade study: summary.json, report.md, report.html and trade plots from the
case table; ``lvmdo report DOE_RUN_DIR`` rebuilds them from the records (:func:`load_result`).

``report.html`` (:func:`write_doe_html`, through :func:`lvmdo.reports.html.write_html_report`):
the status banner, report.md's sections with the plots embedded, the factors and their levels,
the case table (every recorded case with its status, numbers and solver message; failed or not
converged rows highlighted; a link to ``cases/case_NNNN/report.html`` where the case wrote one),
the recorded study (``study.toml``, its base as an absolute path) and the run's files.

Plots (``plots/``): with two numeric factors x, y a contour map of z (default: the objective;
GLOM for staging) per value of an optional panel factor — the trade-study view of thesis Figs
3.6-3.8 over two technology parameters; with one numeric factor, z against it, one curve per
value of the other factors. ``[doe.plot]`` names x, y, z and panels (factor keys or case-table
numbers) and optionally ``x_axis``, a derived x axis (the target orbit's altitude, perigee or
apogee altitude in km: :mod:`lvmdo.study.doe_labels`); only converged cases are plotted.
Axes, curves and panels are labelled in words with units ("target inclination 5.4°").
"""
from __future__ import annotations

import json
import math
from pathlib import Path

from lvmdo.doe.table import read_records, table_rows
from lvmdo.errors import StudyError
from lvmdo.reports.html import Section, write_html_report
from lvmdo.reports.study_file import write_study_file
from lvmdo.result import Result
from lvmdo.study.doe_design import design_of, numeric_value, plot_spec
from lvmdo.study.doe_labels import DERIVED_AXES, axis_label, derived_x, value_label
from lvmdo.writers import md_table, write_json

OK = ("optimal", "acceptable")


def _axis_label(design, key: str) -> str:
    """``key``'s name with its unit: the factor's unit as written (one unit in every case), else
    the case-table number's (:mod:`lvmdo.study.doe_labels`)."""
    units = [u for k, u in design.columns() if k == key]
    return axis_label(key, units[0] if len(units) == 1 and units[0] else None)


def _x_of(design, plot: dict):
    """record -> its x coordinate: the x column's value, or the derived axis ``x_axis`` of the
    case's target orbit (km); and the x axis label."""
    axis = plot.get("x_axis") or "value"
    if DERIVED_AXES[axis] is None:
        return (lambda rec: _value(rec, plot["x"])), _axis_label(design, plot["x"])
    targets = {c.index: getattr(c.study, "target", None) for c in design.cases}
    return (lambda rec: derived_x(axis, targets.get(rec["case"]))), DERIVED_AXES[axis][0]


def _panel_label(pkey, pv: str) -> str:
    return value_label(pkey, json.loads(pv))


def _value(rec: dict, key: str):
    if key in rec["factors"]:
        return numeric_value(rec["factors"][key])
    return numeric_value(rec.get(key))


def write_plots(design, records: dict, plot: dict, out_dir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    ok = [r for r in records.values() if r["status"] in OK]
    if not ok:
        return []
    out_dir.mkdir(parents=True, exist_ok=True)
    pkey = plot["panels"]
    panel_values = sorted({json.dumps(r["factors"].get(pkey)) for r in ok}) if pkey else ["null"]
    files = []
    x_of, x_label = _x_of(design, plot)
    z_label = axis_label(plot["z"])
    if plot["y"] is None:  # z(x), one curve per panel value
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for pv in panel_values:
            pts = [(x_of(r), _value(r, plot["z"])) for r in ok
                   if not pkey or json.dumps(r["factors"].get(pkey)) == pv]
            pts = sorted(p for p in pts if None not in p)
            if pts:
                ax.plot(*zip(*pts), marker="o", label=_panel_label(pkey, pv) if pkey else None)
        for mx, mz, label in plot.get("marks", ()):  # published optima (a user's manual, the thesis)
            ax.plot([mx], [mz], "k*", ms=11, zorder=5)
            ax.annotate(label, (mx, mz), textcoords="offset points", xytext=(6, 6), fontsize=8)
        ax.set_xlabel(x_label)
        ax.set_ylabel(z_label)
        ax.grid(True, alpha=0.3)
        if pkey or plot.get("marks"):
            ax.legend()
        path = out_dir / f"{plot['z']}_vs_x.png"
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        return [path]
    allz = np.array([v for v in (_value(r, plot["z"]) for r in ok) if v is not None], dtype=float)
    log = bool(allz.size) and bool(np.all(allz > 0))
    if not allz.size:
        return []
    # one colour scale and one set of iso-lines for every panel, so panels compare directly
    fill_levels = np.linspace(*(np.log10([allz.min(), allz.max()]) if log else (allz.min(), allz.max())), 15)
    line_levels = _nice_levels(allz)
    n = len(panel_values)
    fig, axes = plt.subplots(1, n, figsize=(4.6 * n + 0.8, 4.4), squeeze=False, sharey=True)
    for ax, pv in zip(axes[0], panel_values):
        pts = [(x_of(r), _value(r, plot["y"]), _value(r, plot["z"])) for r in ok
               if not pkey or json.dumps(r["factors"].get(pkey)) == pv]
        pts = np.array([p for p in pts if None not in p], dtype=float).reshape(-1, 3)
        if len(pts) >= 3 and len(set(pts[:, 0])) > 1 and len(set(pts[:, 1])) > 1:
            cs = ax.tricontourf(pts[:, 0], pts[:, 1], np.log10(pts[:, 2]) if log else pts[:, 2],
                                levels=fill_levels, cmap="viridis")
            lines = ax.tricontour(pts[:, 0], pts[:, 1], pts[:, 2], levels=line_levels, colors="k", linewidths=0.6)
            ax.clabel(lines, fmt="%.4g", fontsize=7)
        ax.plot(pts[:, 0], pts[:, 1], "k.", ms=2)
        ax.set_xlabel(x_label)
        ax.set_title(_panel_label(pkey, pv) if pkey else z_label, fontsize=10)
    axes[0][0].set_ylabel(_axis_label(design, plot["y"]))
    if "cs" in locals():
        fig.colorbar(cs, ax=list(axes[0]), label=f"log10 {z_label}" if log else z_label)
    fig.suptitle(f"{design.name}: {z_label}", fontsize=11)
    path = out_dir / f"{plot['z']}_contours.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    files.append(path)
    return files


def _nice_levels(z):
    import numpy as np

    lo, hi = float(np.min(z)), float(np.max(z))
    if not (hi > lo > 0):
        return 8
    return list(np.geomspace(lo, hi, 9)[1:-1])


def write_report(result, study, run_dir) -> list[Path]:
    run_dir = Path(run_dir)
    s, design, records = result.summary, result.data["design"], result.data["records"]
    files = [write_json(run_dir / "summary.json", s)]
    plot = plot_spec(design, dict(study.doe.plot), design.base_kind)
    if plot is not None:
        plot["marks"] = [tuple(m) for m in study.doe.marks]
    plot_files, plot_error = [], None
    if plot is not None:
        try:
            plot_files = write_plots(design, records, plot, run_dir / "plots")
        except Exception as exc:  # noqa: BLE001 - the report must still be written; the failure is shown
            plot_error = f"{type(exc).__name__}: {exc}"
    files += plot_files
    lines = [f"# DOE `{design.name}`", ""]
    if s["status"] not in OK:
        lines += [f"**NOT COMPLETE / NOT ALL CONVERGED** — {s['n_recorded']} of {s['n_cases']} cases recorded, "
                  f"{s['n_failed']} failed or not converged", ""]
    if study.study.description:
        lines += [study.study.description, ""]
    lines += ["## Design", "",
              f"- base study: `{design.base_path}` ({design.base_kind})",
              f"- method: {study.doe.method}, {s['n_cases']} cases, factors: "
              + ", ".join(f"`{k}`" for k in design.factor_keys),
              f"- common overrides: {', '.join(f'`{k}`' for k in study.doe.set) or 'none'}",
              f"- wall time of this run: {s['wall_time']:.3g} s on {s['ranks']} rank(s), {s['n_run_now']} cases run",
              "- case table: `cases.csv`" + (", `cases.xlsx`" if s.get("case_table_xlsx") else ""), "",
              "## Status", "", md_table(["status", "cases"], [[k, v] for k, v in s["statuses"].items()]), ""]
    failed = [r for r in records.values() if r["status"] not in OK]
    if failed:
        lines += ["### Failed or not converged", "",
                  md_table(["case", "status", "message"], [[r["case"], r["status"], r["message"]] for r in failed[:50]]),
                  ""]
    if plot_files:
        lines += ["## Plots", ""] + [f"![{p.stem}](plots/{p.name})" for p in plot_files] + [""]
    if plot_error:
        lines += [f"Plots failed: {plot_error}", ""]
    path = run_dir / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    files.append(path)
    files.append(_write_study(study, design, run_dir))
    files.append(write_doe_html(result, study, run_dir))
    return files


def _write_study(study, design, run_dir: Path) -> Path:
    """``study.toml``: the DOE study with its base as an absolute path, so that ``lvmdo report``
    expands the same design from the run directory (the manifest's fingerprint checks that)."""
    doe = study.doe.model_copy(update={"base": str(design.base_path)})
    return write_study_file(study.model_copy(update={"doe": doe}), run_dir)


def load_result(run_dir, summary: dict, study=None):
    """The DOE result from its run directory (``lvmdo report``): the design expanded again from
    ``study.toml`` and the case records read from ``records/*.db``; a base study edited since the
    run (another design fingerprint than ``doe.json``'s) is refused."""
    run_dir = Path(run_dir)
    if study is None:
        raise StudyError("study.toml", "missing; a DOE report needs its study", file=str(run_dir))
    design = design_of(study)
    manifest = json.loads((run_dir / "doe.json").read_text(encoding="utf-8")) if (run_dir / "doe.json").is_file() else {}
    if manifest.get("fingerprint") not in (None, design.fingerprint):
        raise StudyError("doe.json", f"design {manifest.get('fingerprint')} of this run differs from the study's "
                         f"{design.fingerprint} (base {design.base_path} edited since?)", file=str(run_dir))
    return Result("doe", summary.get("status", "unknown"), summary, {"design": design, "records": read_records(run_dir)})


# --------------------------------------------------------------------------- report.html
_CASE_CSS = ("<style>tr.failed td{background:#fdecea;color:#b71c1c}tr.failed td:first-child{font-weight:bold}"
             "td.msg{text-align:left;max-width:28em;font-size:.85em}</style>")


def _fmt(v) -> str:
    if isinstance(v, float):
        return "" if not math.isfinite(v) else format(v, ".6g")
    return "" if v is None else str(v)


def _levels_of(design, key: str) -> list[str]:
    return list(dict.fromkeys(json.dumps(c.factors.get(key)) for c in design.cases))


def factors_section(result, study):
    """The design's inputs: base study, method, each factor's levels, the common overrides."""
    import html

    design, s = result.data["design"], result.summary
    rows = "".join(f"<tr><th>{html.escape(k)}</th><td>{len(_levels_of(design, k))}</td>"
                   f"<td>{html.escape(', '.join(_levels_of(design, k)))}</td></tr>" for k in design.factor_keys)
    common = "".join(f"<li><code>{html.escape(k)} = {html.escape(json.dumps(v, default=str))}</code></li>"
                     for k, v in study.doe.set.items()) or "<li>none</li>"
    body = (f"<table class=\"kv\"><tr><th>base study</th><td>{html.escape(str(design.base_path))} "
            f"({html.escape(design.base_kind)})</td></tr><tr><th>method</th><td>{html.escape(study.doe.method)}, "
            f"{s['n_cases']} cases</td></tr></table><h3>Factors</h3><table><thead><tr><th>key</th><th>levels</th>"
            f"<th>values</th></tr></thead><tbody>{rows}</tbody></table><h3>Common overrides</h3><ul>{common}</ul>")
    return Section("Factors", body, id="factors")


def cases_section(result, run_dir: Path):
    """Every recorded case: factors, status (failed / not converged rows highlighted), numbers, the
    solver message and a link to the case's own report.html when the case wrote one."""
    import html

    design, records = result.data["design"], result.data["records"]
    columns, rows = table_rows(design, records)
    keep = [i for i, c in enumerate(columns) if c not in ("overrides", "run_dir")]
    msg = columns.index("message")
    head = "".join(f"<th>{html.escape(columns[i])}</th>" for i in keep) + "<th>report</th>"
    body = []
    for row, rec in zip(rows, records.values()):
        cls = "" if rec["status"] in OK else ' class="failed"'
        cells = "".join(f'<td class="msg">{html.escape(_fmt(row[i]))}</td>' if i == msg else
                        f"<td>{html.escape(_fmt(row[i]))}</td>" for i in keep)
        rel = rec.get("run_dir")
        link = (f'<a href="{html.escape(rel)}/report.html">{html.escape(rel)}</a>'
                if rel and (run_dir / rel / "report.html").is_file() else "")
        body.append(f"<tr{cls}>{cells}<td>{link}</td></tr>")
    missing = [c.index for c in design.cases if c.index not in records]
    note = (f"<p>{len(records)} of {len(design.cases)} cases recorded"
            + (f"; not run yet: {', '.join(map(str, missing[:40]))}{' ...' if len(missing) > 40 else ''}" if missing else "")
            + f"; {sum(1 for r in records.values() if r['status'] not in OK)} failed or not converged (highlighted). "
            "The same table: <a href=\"cases.csv\">cases.csv</a>.</p>")
    table = (f"<div style=\"overflow-x:auto\"><table id=\"case-table\"><thead><tr>{head}</tr></thead>"
             f"<tbody>{''.join(body)}</tbody></table></div>")
    return Section("Case table", _CASE_CSS + note + table, id="case-table-section")


def write_doe_html(result, study, run_dir) -> Path:
    """``report.html`` of the DOE: report.md's sections (design, statuses, plots embedded), the
    factors, the case table and the recorded inputs, one self-contained file."""
    run_dir = Path(run_dir)
    return write_html_report(run_dir, result.summary, [factors_section(result, study), cases_section(result, run_dir)],
                             title=f"lvmdo DOE {result.data['design'].name}")
