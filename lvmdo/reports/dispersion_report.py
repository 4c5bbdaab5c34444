"""Report of a dispersion study: summary.json, the case table (written by the run), report.md with
the nominal, the objective's statistics, the flight performance reserve and its convergence, the
regression sensitivity, the linear (KKT) check, the open-loop orbit errors, load extremes and
impact ellipses, the worst samples with their ``--set`` lines; four plots
(:mod:`lvmdo.reports.dispersion_plots`), report.html."""
from __future__ import annotations

import math
from pathlib import Path

from lvmdo.reports import render
from lvmdo.reports.html import write_html_report
from lvmdo.writers import md_table, write_json

PLOT_MODULES = ("lvmdo.reports.dispersion_plots",)
#: plot file stem -> caption (lvmdo.reports.dispersion_plots writes these files)
PLOT_NAMES = {"histogram": "The objective over the samples, the nominal and the reserve's quantile",
              "convergence": "Mean and reserve over the first N samples",
              "sensitivity": "Which dispersion drives the objective: the squared standardized regression coefficients",
              "impacts": "Impact points of the spent stages and their 3σ ellipses, with the launch site"}
_DASH = "—"


def _n(v, fmt=",.1f") -> str:
    return _DASH if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, fmt)


def _lines(result, study) -> list[str]:
    s = result.summary
    nom = s["nominal"]
    unit = "kg"
    lines = []
    if not result.converged:
        lines += [f"> **NOT CONVERGED** — status `{result.status}`: {s['n_failed']} of {s['n_cases']} samples did not "
                  f"converge, nominal `{nom['status']}`.", ""]
    lines += [f"# Dispersion study `{s['study']}`", "", f"status: `{result.status}` · {s['n_recorded']} of "
              f"{s['n_cases']} samples recorded, {s['n_failed']} not converged · {s['sampling']} sampling, seed "
              f"{s['seed']} · wall time {s['wall_time']:.1f} s on {s['ranks']} rank(s) · {s['warm_started']} "
              "samples started from the nominal optimum", ""]
    if study is not None and study.study.description:
        lines += [study.study.description, ""]
    lines += [f"Base `{Path(s['base']).name}`: nominal {nom['objective_kind']} **{nom['objective']:,.1f} {unit}** "
              f"(`{nom['status']}`).", ""]
    lines += ["## Dispersed quantities", "", md_table(["quantity", "1 σ"], [[q, f"{s['sigmas'][q]:.4g}"]
                                                                          for q in s["quantities"]]), ""]
    if "objective" in s:
        o, r = s["objective"], s["reserve"]
        lines += ["## The objective", "", md_table(
            ["n", "mean", "95 % CI of the mean", "σ", "min", "max"],
            [[o["n"], _n(o["mean"]), f"{_n(o['mean_ci95'][0])} … {_n(o['mean_ci95'][1])}", _n(o["std"]),
              _n(o["min"]), _n(o["max"])]]), "",
            f"**Flight performance reserve** for {100 * r['probability']:.1f} % of the flights: **{_n(r['value'])} "
            f"{unit}** (nominal − the {100 * (1 - r['probability']):.1f} % quantile; distribution-free 95 % interval "
            f"{_n(r['ci95'][0])} … {_n(r['ci95'][1])}" + ("" if r["enough_samples"] else ", too few samples for its "
                                                          "bounds") + f"); Gaussian {_n(r['gaussian'])} {unit} "
            f"(z = {r['z']:.2f}).", ""]
        lines += ["### Convergence", "", md_table(["N", "mean", "σ", "reserve"], [
            [c["n"], _n(c["mean"]), _n(c["std"]), _n(c["reserve"])] for c in s["convergence"]]), ""]
        sens = s["sensitivity"]
        lines += ["## Which dispersion drives it", "", f"Least squares of the objective on the deviations, R² = "
                  f"{_n(sens['r2'], '.4f')}: the squared standardized coefficients are the first-order Sobol "
                  "indices of a linear response.", "",
                  md_table(["quantity", "slope", "SRC", "share"], [[i["name"], f"{i['slope']:.4g}", f"{i['src']:+.3f}",
                                                                   f"{i['share']:.3f}"] for i in sens["items"]]), ""]
        lc = s.get("linear_check")
        if lc:
            lines += ["## Linear check (KKT sensitivities)", "", "σ_J² = Σ (∂J/∂θ_i θ_i σ_i)² from the nominal "
                      "optimum's multipliers (lvmdo sens)" + ("" if lc["complete"] else
                                                               "; the other dispersed quantities have none, so this "
                                                               "covers part of the variance") + ":", "",
                      md_table(["quantity", "∂J/∂θ", "θ", "σ_J"], [[i["name"], f"{i['derivative']:.4g}",
                                                                   f"{i['value']:.5g}", _n(i["sigma_j"], ".2f")]
                                                                  for i in lc["items"]]), "",
                      f"σ_J linear {_n(lc['std'], '.2f')} against Monte Carlo {_n(lc.get('mc_std'), '.2f')}: variance "
                      f"ratio {_n(lc.get('variance_ratio'), '.3f')}; with the covariance of the deviations drawn "
                      f"(the samples' own spread) {_n(lc.get('variance_ratio_realized'), '.3f')}.", ""]
        if s.get("worst"):
            lines += ["## Worst samples", "", md_table(["sample", "objective", "run it alone with"], [
                [w["sample"], _n(w["objective"]), " ".join(f"`--set {x}`" for x in w["set"])] for w in s["worst"]]), ""]
    ol = s.get("open_loop") or {}
    if ol:
        lines += ["## Open loop: the nominal controls in the dispersed flights", "",
                  f"{ol['n']} flights. Final-orbit errors against the target:", "",
                  md_table(["element", "mean", "σ", "min", "max"], [[k, f"{v['mean']:.4g}", f"{v['std']:.4g}",
                                                                     f"{v['min']:.4g}", f"{v['max']:.4g}"]
                                                                    for k, v in ol["errors"].items()]), "",
                  md_table(["load", "mean", "σ", "max", "99.7 %"], [[k, f"{v['mean']:.4g}", f"{v['std']:.4g}",
                                                                     f"{v['max']:.4g}", f"{v['p99_7']:.4g}"]
                                                                    for k, v in ol["loads"].items()]), "",
                  f"Final mass against the nominal's: mean {_n(ol['final_mass_error']['mean'])} kg, σ "
                  f"{_n(ol['final_mass_error']['std'])} kg.", ""]
        if ol.get("impact_ellipses"):
            lines += ["### Impact ellipses (3σ)", "", md_table(
                ["stage", "n", "centre lat / lon [deg]", "semi-axes [km]", "major-axis azimuth [deg]"],
                [[e["stage"], e["n"], f"{e['lat']:.3f} / {e['lon']:.3f}",
                  f"{e['semi_major_km']:.1f} × {e['semi_minor_km']:.1f}", f"{e['azimuth_deg']:.0f}"]
                 for e in ol["impact_ellipses"]]), ""]
    return lines


def write_report(result, study, run_dir: Path) -> list[Path]:
    run_dir = Path(run_dir)
    s = result.summary
    files = [write_json(run_dir / "summary.json", s)]
    launch = (study.dispersion._design.nominal.launch if study is not None and study.dispersion._design else None)
    site = None if launch is None else (math.degrees(launch.latitude), math.degrees(launch.longitude))
    jobs = [render.submit("lvmdo.reports.dispersion_plots:write_dispersion_plots", run_dir / "plots", s, site,
                          label="dispersion plots")]
    plots, plot_error = render.gather_recorded(jobs, s, run_dir / "summary.json")
    files += plots
    lines = _lines(result, study) + render.plots_markdown(run_dir, PLOT_NAMES, plot_error)
    md = run_dir / "report.md"
    md.write_text("\n".join(lines) + "\n", encoding="utf-8")
    files += [md, write_html_report(run_dir, s)]
    if plot_error is not None:
        raise plot_error
    return files
