"""Design plots (matplotlib, Agg): the designed thrust profiles against their bounds and the
reference motor's table (thesis Figs 5.16, 5.22, 5.26–5.32), and trajectory overlays of several
runs (acceleration, dynamic pressure, q α, altitude: Figs 5.20–5.25)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lvmdo.propulsion.motor_catalog import motor_from_path

_SIZE = (7.0, 4.2)
_DPI = 100


def _reference_table(motor: str | None):
    if not motor:
        return None
    try:
        m = motor_from_path(motor)
    except (ValueError, OSError):
        return None
    if getattr(m, "t", None) is None:
        return None
    t = np.linspace(0.0, float(m.t[-1]), 400)  # the table as the ODE reads it (PCHIP between knots)
    return t, np.asarray(m.table(t), dtype=float), m.name


def plot_thrust_profiles(designs: list[tuple[str, dict]], out_dir: Path, prefix: str = "thrust") -> list[Path]:
    """One figure per designed stage: each run's vacuum-thrust knots over its burn, the design
    bounds (T_max, thrust bounds) and the reference motor's thrust table (time since ignition)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    names = []
    for _, d in designs:
        names += [s["name"] for s in d["stages"] if s["name"] not in names]
    paths = []
    for name in names:
        fig, ax = plt.subplots(figsize=_SIZE)
        ref = None
        t_hi = 0.0
        for label, d in designs:
            s = next((x for x in d["stages"] if x["name"] == name), None)
            if s is None:
                continue
            k = np.asarray(s["knots"], dtype=float)
            t = np.linspace(0.0, s["t_b"], k.size)
            ax.plot(t, k / 1e3, marker="o" if k.size > 2 else None, ms=3, label=f"{label} (t_b {s['t_b']:.1f} s)")
            t_hi = max(t_hi, s["t_b"])
            ref = ref or _reference_table(s.get("reference_motor"))
            if s.get("thrust_max_design"):
                ax.axhline(s["thrust_max_design"] / 1e3, color="0.5", ls="--", lw=0.8)
            lo, hi = s.get("thrust_bounds") or (None, None)
            if lo is not None and not s.get("segments"):
                ax.axhspan(lo / 1e3, hi / 1e3, color="0.9", zorder=0)
        if ref is not None:
            ax.plot(ref[0], ref[1] / 1e3, color="k", lw=1.2, label=f"reference {ref[2]}")
            t_hi = max(t_hi, float(ref[0][-1]))
        ax.set_xlim(0.0, t_hi * 1.02)
        ax.set_xlabel("time since ignition [s]")
        ax.set_ylabel("vacuum thrust [kN]")
        ax.set_title(f"Thrust profile of stage {name}")
        paths.append(_finish(fig, ax, out_dir / f"{prefix}_{name}.png"))
    return paths


def _finish(fig, ax, path: Path) -> Path:
    """Grid, legend, tight layout; write the PNG and free the figure."""
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=_DPI)
    plt.close(fig)
    return path


OVERLAYS = (("axial acceleration [m/s^2]", "axial acceleration [m/s²]", 1.0, "accel"),
            ("dynamic pressure [Pa]", "dynamic pressure [kPa]", 1e-3, "q"),
            ("q alpha [Pa deg]", "q α [kPa·deg]", 1e-3, "q_alpha"),
            ("altitude [m]", "altitude [km]", 1e-3, "altitude"))


def plot_overlays(runs: list[tuple[str, dict]], out_dir: Path) -> list[Path]:
    """Time histories of several runs on common axes (``runs``: label, column -> array)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for column, ylabel, scale, stem in OVERLAYS:
        fig, ax = plt.subplots(figsize=_SIZE)
        drawn = False
        for label, hist in runs:
            t, y = hist.get("time [s]"), hist.get(column)
            if t is None or y is None:
                continue
            ax.plot(t, y * scale, label=label, lw=1.2)
            drawn = True
        if not drawn:
            plt.close(fig)
            continue
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        paths.append(_finish(fig, ax, out_dir / f"overlay_{stem}.png"))
    return paths
