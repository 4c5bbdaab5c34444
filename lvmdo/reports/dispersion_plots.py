"""PNG plots of a dispersion study: the objective's histogram, the convergence of the mean and the
reserve, the regression sensitivity, the impact points with their 3σ ellipses. The only dispersion
module importing matplotlib."""
from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lvmdo.post.dispersion_stats import ellipse_points  # noqa: E402
from lvmdo.reports.png import PngWriter  # noqa: E402


def write_dispersion_plots(output_dir: str | os.PathLike, summary: dict, site=None) -> list[Path]:
    """``summary``: the dispersion result's; ``site``: (lat, lon) of the launch site in degrees."""
    png = PngWriter(output_dir)

    values = [s["objective"] for s in summary.get("samples", []) if s.get("objective") is not None
              and s["status"] in ("optimal", "acceptable")]
    nominal = summary["nominal"]["objective"]
    if len(values) >= 2:
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.hist(values, bins=max(5, min(40, len(values) // 5)), color="tab:blue", alpha=0.75)
        ax.axvline(nominal, color="k", lw=1.5, label=f"nominal {nominal:,.0f}")
        r = summary["reserve"]
        ax.axvline(r["quantile"], color="tab:red", ls="--",
                   label=f"{100 * (1 - r['probability']):.1f} % quantile: reserve {r['value']:,.1f}")
        ax.set_xlabel(f"{summary['nominal']['objective_kind']} [kg]")
        ax.set_ylabel("samples")
        ax.legend()
        png.save(fig, "histogram")

        conv = summary["convergence"]
        fig, ax = plt.subplots(figsize=(7, 4))
        n = [c["n"] for c in conv]
        ax.plot(n, [nominal - c["mean"] for c in conv], "o-", label="nominal − mean")
        ax.plot(n, [c["reserve"] for c in conv], "s-", label="reserve")
        ax.set_xlabel("samples N")
        ax.set_ylabel("kg")
        ax.legend()
        png.save(fig, "convergence")

        items = summary["sensitivity"]["items"]
        if items:
            fig, ax = plt.subplots(figsize=(7, 0.5 + 0.4 * len(items)))
            ax.barh([i["name"] for i in items][::-1], [i["share"] for i in items][::-1], color="tab:green")
            ax.set_xlabel(f"SRC² (R² = {summary['sensitivity']['r2']:.3f})")
            png.save(fig, "sensitivity")

    ellipses = (summary.get("open_loop") or {}).get("impact_ellipses") or []
    if ellipses:
        fig, ax = plt.subplots(figsize=(7, 5))
        for k, e in enumerate(ellipses):
            pts = np.asarray(e["points"])
            color = f"C{k}"
            ax.plot(pts[:, 1], pts[:, 0], ".", ms=3, color=color, alpha=0.5)
            lat, lon = ellipse_points(e)
            ax.plot(lon, lat, "-", color=color, label=f"{e['stage']}: {e['semi_major_km']:.0f} × "
                                                       f"{e['semi_minor_km']:.0f} km (3σ)")
        if site is not None:
            ax.plot(site[1], site[0], "k^", ms=9, label="launch site")
        ax.set_xlabel("longitude [deg]")
        ax.set_ylabel("latitude [deg]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        png.save(fig, "impacts")
    return png.paths
