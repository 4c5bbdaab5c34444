"""PNG plots of the staging sweeps (thesis Figs 3.6–3.8). The only staging module importing matplotlib."""
from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from lvmdo.staging.sweeps import Sweep  # noqa: E402

__all__ = ["plot_sweep", "write_sweep_plots"]

_FILE_NAMES = {"Fig 3.6": "glom_vs_stages.png", "Fig 3.7": "glom_vs_delta_v.png", "Fig 3.8": "glom_vs_payload.png"}


def plot_sweep(sweep: Sweep, path: str | os.PathLike) -> Path:
    """Write one sweep as a PNG (feasible points only) and return its path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6.0, 4.0), dpi=120)
    x, y = sweep.x[sweep.feasible], sweep.glom[sweep.feasible]
    style = "o-" if sweep.x_unit == "-" else "-"
    ax.plot(x, y / 1e3, style, color="C0")
    unit = "" if sweep.x_unit == "-" else f" ({sweep.x_unit})"
    ax.set_xlabel(f"{sweep.x_name}{unit}")
    ax.set_ylabel("GLOM (t)")
    ax.set_title(f"GLOM vs {sweep.x_name} (cf. thesis {sweep.figure})")
    if sweep.x_unit == "-":
        ax.set_xticks(sweep.x)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def write_sweep_plots(output_dir: str | os.PathLike, sweeps) -> list[Path]:
    """Write each sweep of ``sweeps`` into ``output_dir`` (named after its thesis figure)."""
    out = Path(output_dir)
    paths = []
    for i, s in enumerate(sweeps):
        name = _FILE_NAMES.get(s.figure, f"staging_sweep_{i}.png")
        paths.append(plot_sweep(s, out / name))
    return paths
