"""PNG plots of an architecture study: GLOM against the number of stages (the designs, and the
ideal staging of Ch. 3 as each architecture's reference sizing) and GLOM against dry mass with the
Pareto front. The only architecture module importing matplotlib."""
from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from lvmdo.reports.architecture_report import PLOT_NAMES  # noqa: E402
from lvmdo.reports.png import PngWriter  # noqa: E402
from lvmdo.result import SUCCESS  # noqa: E402


def write_architecture_plots(output_dir: str | os.PathLike, rows: list[dict], pareto: list[str]) -> list[Path]:
    """``rows``: the summary's ranked architectures; ``pareto``: the names on its Pareto front
    (lvmdo.pipeline.architecture.pareto)."""
    png = PngWriter(output_dir)
    ok = [r for r in rows if r.get("status") in SUCCESS]

    fig, ax = plt.subplots(figsize=(7, 4.5))
    groups = sorted({(r["stages"][-1], ) for r in rows})
    for (top,) in groups:
        mine = sorted((r for r in ok if r["stages"][-1] == top), key=lambda r: r["n_stages"])
        if mine:
            ax.plot([r["n_stages"] for r in mine], [r["glom"] / 1e3 for r in mine], "o", label=f"design, top: {top}")
        ideal = sorted((r for r in rows if r["stages"][-1] == top), key=lambda r: r["n_stages"])
        ax.plot([r["n_stages"] for r in ideal], [r["glom_ideal"] / 1e3 for r in ideal], "x--", lw=1,
                label=f"ideal staging (Ch. 3), top: {top}")
    ax.set(xlabel="number of stages", ylabel="GLOM [t]", title=PLOT_NAMES["glom_vs_stages"])
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    png.save(fig, "glom_vs_stages")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for r in ok:
        if "dry_mass" in r:
            ax.plot(r["dry_mass"] / 1e3, r["glom"] / 1e3, "o")
            ax.annotate(r["architecture"], (r["dry_mass"] / 1e3, r["glom"] / 1e3), fontsize=6)
    front = sorted((r for r in ok if r["architecture"] in pareto), key=lambda r: r["dry_mass"])
    if front:
        ax.plot([r["dry_mass"] / 1e3 for r in front], [r["glom"] / 1e3 for r in front], "k-", lw=1, label="Pareto front")
        ax.legend(fontsize=7)
    ax.set(xlabel="dry mass [t]", ylabel="GLOM [t]", title=PLOT_NAMES["pareto"])
    ax.grid(alpha=0.3)
    png.save(fig, "pareto")
    return png.paths
