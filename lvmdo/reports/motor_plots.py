"""PNG plots of a motor study's burn-back: p_c(t), T_vac(t) and T(t) at the altitudes, K_n and the
aft-end mass flux, the port-to-throat ratio. The only motor module importing matplotlib."""
from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from lvmdo.reports.motor_report import PLOT_NAMES  # noqa: E402
from lvmdo.reports.png import PngWriter  # noqa: E402


def write_motor_plots(output_dir: str | os.PathLike, hist: dict, meop: float | None = None,
                      port_to_throat_min: float | None = None) -> list[Path]:
    """``hist``: arrays ``time`` (s), ``p_c`` (Pa), ``thrust_vac`` (N), ``k_n``, ``mass_flux``
    (kg/(m^2 s)), ``port_to_throat`` and ``thrust_at`` (altitude label -> thrust N)."""
    png = PngWriter(output_dir)
    t = hist["time"]

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, hist["p_c"] / 1e6, label="p_c")
    if meop:
        ax.axhline(meop / 1e6, color="r", ls="--", lw=1, label="MEOP")
    ax.set(xlabel="time since ignition [s]", ylabel="chamber pressure [MPa]", title=PLOT_NAMES["pressure"])
    ax.grid(alpha=0.3)
    ax.legend()
    png.save(fig, "pressure")

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, hist["thrust_vac"] / 1e3, label="vacuum", lw=2)
    for label, th in hist["thrust_at"].items():
        ax.plot(t, th / 1e3, label=f"h = {float(label) / 1e3:g} km")
    ax.set(xlabel="time since ignition [s]", ylabel="thrust [kN]", title=PLOT_NAMES["thrust"])
    ax.grid(alpha=0.3)
    ax.legend()
    png.save(fig, "thrust")

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, hist["k_n"], color="C0")
    ax.set(xlabel="time since ignition [s]", ylabel="K_n = A_b / A_t [-]", title=PLOT_NAMES["kn_mass_flux"])
    ax.yaxis.label.set_color("C0")
    ax2 = ax.twinx()
    ax2.plot(t, hist["mass_flux"], color="C1")
    ax2.set_ylabel("mass flux mdot / A_port [kg/(m^2 s)]", color="C1")
    ax.grid(alpha=0.3)
    png.save(fig, "kn_mass_flux")

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, hist["port_to_throat"])
    if port_to_throat_min:
        ax.axhline(port_to_throat_min, color="r", ls="--", lw=1, label="fit limit")
        ax.legend()
    ax.set(xlabel="time since ignition [s]", ylabel="A_port / A_t [-]", title=PLOT_NAMES["port_to_throat"])
    ax.grid(alpha=0.3)
    png.save(fig, "port_to_throat")
    return png.paths
