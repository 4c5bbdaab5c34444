"""Tornado chart of post-optimality sensitivities (the only sensitivity module importing matplotlib)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def tornado_bars(sens: dict) -> list[tuple[str, float, float]]:
    """(label, ΔJ at θ(1 − swing), ΔJ at θ(1 + swing)) per parameter, largest |ΔJ| first; the
    change is the linear one, dJ*/dθ · swing · θ (θ = 1 for cd_scale)."""
    sw = sens["swing"]
    bars = []
    for p in sens["parameters"]:
        d = p["derivative"] * sw * abs(p["value"])
        unit = "" if p["unit"] == "1" else f" {p['unit']}"
        bars.append((f"{p['name']} ({p['value']:.4g}{unit})", -d, d))
    return sorted(bars, key=lambda b: abs(b[2]))


def plot_tornado(sens: dict, path: Path, title: str = "") -> Path:
    bars = tornado_bars(sens)
    fig, ax = plt.subplots(figsize=(8, 0.45 * len(bars) + 1.6))
    y = range(len(bars))
    ax.barh(y, [b[1] for b in bars], color="tab:blue", label=f"parameter −{100 * sens['swing']:g} %")
    ax.barh(y, [b[2] for b in bars], color="tab:orange", label=f"parameter +{100 * sens['swing']:g} %")
    ax.set_yticks(list(y), [b[0] for b in bars], fontsize=8)
    ax.axvline(0.0, color="k", lw=0.8)
    what = {"max_payload": "the maximum payload", "max_final_mass": "the maximum final mass",
            "min_glom": "the minimum GLOM"}.get(
        sens["objective_kind"], "the optimum")
    ax.set_xlabel(f"change of {what} (kg), linear: dJ*/dθ · Δθ")
    ax.set_title(title or f"sensitivity of the optimum ({sens['objective_value']:.6g} kg)", fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
