"""PNG plots of a solved trajectory, the thesis figure set of Sec 4.2.5 (Figs 4.5-4.16).

The only trajectory module importing matplotlib (Agg backend).  Time plots mark the phase
boundaries (dotted vertical lines, phase names on top); scalar histories are coloured by
phase, vector histories by component.  One figure object is reused for all single-axes
plots so that the full set renders in about a second.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lvmdo.constants import G0  # noqa: E402
from lvmdo.earth.geodesy import ground_distance
from lvmdo.reports.trajectory_figures import PLOT_NAMES  # noqa: E402

__all__ = ["write_plots", "orbit_phases", "PLOT_NAMES"]

_DEG = 180.0 / math.pi
_DPI = 100
_SIZE = (7.0, 4.2)
#: altitude (m) above which a phase counts as exo-atmospheric for the orbit-elements plot
ORBIT_PLOT_MIN_ALTITUDE = 100e3

def orbit_phases(derived) -> list[str]:
    """Phases shown in the orbit-elements plot: from the first one starting above 100 km
    (the upper-stage phases; osculating elements of the lower stages are meaningless
    sub-orbital values), else the last phase."""
    h = np.asarray(derived.get("h", derived.get("alt_sphere")))
    for i, name in enumerate(derived.phase_names):
        if h[derived.slices[name].start] >= ORBIT_PLOT_MIN_ALTITUDE:
            return derived.phase_names[i:]
    return derived.phase_names[-1:]


class _Plotter:
    def __init__(self, derived, out_dir: Path, title_prefix: str = ""):
        self.d = derived
        self.out = out_dir
        self.prefix = title_prefix
        self.fig = plt.figure(figsize=_SIZE, dpi=_DPI)
        self.paths: list[Path] = []
        self.colors = {n: f"C{i % 10}" for i, n in enumerate(derived.phase_names)}
        self.t = np.asarray(derived["time"], dtype=float)
        self.bounds = [self.t[i] for i in derived.boundary_indices()]

    # ------------------------------------------------------------------ helpers
    def _ax(self):
        """The single axes, emptied for the next plot.  It is kept rather than re-created:
        new axes create their tick objects again, the largest part of drawing these plots
        (re-used, the 17 Delta III plots take 1.37 instead of 1.62 s CPU, pixel-identical)."""
        ax = self.fig.axes[0] if len(self.fig.axes) == 1 else None
        if ax is None:
            self.fig.clf()
            ax = self.fig.add_subplot(111)
        else:
            for artist in [*ax.lines, *ax.texts, *ax.collections, *ax.patches, *ax.images]:
                artist.remove()
            if ax.get_legend() is not None:
                ax.get_legend().remove()
            if ax.get_yscale() != "linear":
                ax.set_yscale("linear")
            ax.set_aspect("auto", adjustable="box")
            ax.set_xlabel("")
            ax.set_ylabel("")
            ax.relim()
            ax.autoscale(True)
        ax.grid(True, alpha=0.35)
        return ax

    def _save(self, stem, fig=None):
        fig = fig or self.fig
        fig.suptitle(f"{self.prefix}{PLOT_NAMES[stem]}", fontsize=11)
        if fig is self.fig:  # fixed margins: tight_layout would cost a third of the time
            fig.subplots_adjust(left=0.11, right=0.97, bottom=0.12, top=0.86)
        else:
            fig.subplots_adjust(left=0.07, right=0.98, bottom=0.1, top=0.9, wspace=0.38,
                                hspace=0.12)
        path = self.out / f"{stem}.png"
        fig.savefig(path, dpi=_DPI)
        self.paths.append(path)
        return path

    def _phase_marks(self, ax, names=None):
        names = names or self.d.phase_names
        for name in names[1:]:
            ax.axvline(self.t[self.d.slices[name].start], color="0.45", ls=":", lw=0.9)
        trans = ax.get_xaxis_transform()
        for name in names:
            s = self.d.slices[name]
            mid = 0.5 * (self.t[s.start] + self.t[s.stop - 1])
            ax.text(mid, 1.01, name, transform=trans, ha="center", va="bottom", fontsize=7,
                    color=self.colors[name], clip_on=False)

    def _by_phase(self, ax, y, names=None, label_phases=True, **kw):
        names = names or self.d.phase_names
        for name in names:
            s = self.d.slices[name]
            ax.plot(self.t[s], y[s], color=self.colors[name],
                    label=name if label_phases else None, **kw)

    def _components(self, ax, y, labels, scale=1.0):
        for k, (lab, c) in enumerate(zip(labels, ("k", "C0", "C3"))):
            ax.plot(self.t, y[:, k] * scale, color=c, label=lab, lw=1.4)
            idx = self.d.boundary_indices()
            ax.plot(self.t[idx], y[idx, k] * scale, "x", color=c, ms=7)
        ax.legend(fontsize=8, loc="best")

    def time_plot(self, stem, series, ylabel, legend=None):
        """``series`` = list of (array, label, style): the first coloured by phase, the
        others grey; every line is broken at the phase boundaries."""
        ax = self._ax()
        for i, (y, lab, style) in enumerate(series):
            if i == 0:
                self._by_phase(ax, y, lw=1.6)
            else:
                for j, name in enumerate(self.d.phase_names):
                    s = self.d.slices[name]
                    ax.plot(self.t[s], y[s], style, color="0.25", lw=1.1,
                            label=lab if j == 0 else None)
        self._phase_marks(ax)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        if legend or len(series) > 1:
            title = f"{series[0][1]} by phase" if len(series) > 1 else None
            ax.legend(fontsize=7, loc="best", title=title, title_fontsize=7)
        return self._save(stem)

    def vector_plot(self, stem, y, labels, ylabel, scale=1.0):
        ax = self._ax()
        self._components(ax, y, labels, scale)
        self._phase_marks(ax)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        return self._save(stem)


def _break_wraps(lon_deg, lat_deg):
    """Insert NaN where the longitude wraps around +-180 deg (no line across the map)."""
    lon = np.asarray(lon_deg, dtype=float)
    lat = np.asarray(lat_deg, dtype=float)
    jumps = np.where(np.abs(np.diff(lon)) > 180.0)[0] + 1
    return np.insert(lon, jumps, np.nan), np.insert(lat, jumps, np.nan)


def write_plots(solution, derived, out_dir, *, target: dict | None = None,
                title_prefix: str = "", impact_points: list | None = None,
                only=None) -> list[Path]:
    """Write the trajectory PNGs into ``out_dir`` and return their paths.

    ``derived`` is :func:`lvmdo.post.derived.derive` of ``solution``; ``target`` optionally
    gives target orbit elements drawn as dashed lines on the orbit-elements plot, in the
    units of the summary (``a`` m, ``e``, ``i``/``raan``/``argp`` degrees).
    ``impact_points`` is ``summary["impact_points"]`` (:mod:`lvmdo.post.stage_impacts`): the
    separated stages' impact points and descent tracks on the ground-track and the
    altitude-downrange plots (thesis Figs 4.40, 4.58, 4.59).
    ``only`` (stems of :data:`PLOT_NAMES`) draws a subset, e.g. one plot worker's share
    (:func:`lvmdo.reports.trajectory_figures.plot_groups`); ``solution`` is not used (kept for
    callers; pass None).
    """
    out = Path(out_dir)
    os.makedirs(out, exist_ok=True)
    d = derived
    p = _Plotter(d, out, title_prefix)
    get = lambda k: np.asarray(d[k], dtype=float)  # noqa: E731
    draw = {
        "position": lambda: p.vector_plot("position", get("r"), ["x", "y", "z"], "position [km]", 1e-3),
        "velocity": lambda: p.vector_plot("velocity", get("v"), ["v_x", "v_y", "v_z"], "inertial velocity [m/s]"),
        "controls": lambda: p.vector_plot("controls", get("u"), ["u_x", "u_y", "u_z"],
                                          "thrust direction cosines [-]"),
        "mass": lambda: p.time_plot("mass", [(get("m") * 1e-3, "mass", "-")], "mass [t]", legend=True),
        "altitude": lambda: p.time_plot("altitude", [(get("h") * 1e-3, "altitude above R_e", "-"),
                                                     (get("alt_geodetic") * 1e-3, "geodetic altitude (WGS-84)", "--")],
                                        "altitude [km]"),
        "speeds": lambda: p.time_plot("speeds", [(get("v_inertial"), "inertial speed", "-"),
                                                 (get("v_rel"), "relative speed", "--")], "speed [m/s]"),
        "flight_path_angle": lambda: p.time_plot("flight_path_angle", [(get("fpa") * _DEG, "relative", "-"),
                                                                       (get("fpa_inertial") * _DEG, "inertial", "--")],
                                                 "flight path angle [deg]"),
        "heading": lambda: p.time_plot("heading", [(get("heading") * _DEG, "relative", "-"),
                                                   (get("heading_inertial") * _DEG, "inertial", "--")],
                                       "heading angle from north [deg]"),
        "thrust_angles": lambda: p.time_plot("thrust_angles", [(get("psi_vertical") * _DEG, "vertical", "-"),
                                                               (get("psi_lateral") * _DEG, "lateral", "--")],
                                             "thrust angle to velocity [deg]"),
        "acceleration": lambda: p.time_plot("acceleration", [(get("axial_accel") / G0, "axial (T-D)/m", "-"),
                                                             (get("dvdt") / G0, "d|v|/dt", "--")],
                                            "acceleration [g]"),
        "dynamic_pressure": lambda: p.time_plot("dynamic_pressure", [(get("q") * 1e-3, "q", "-")],
                                                "dynamic pressure [kPa]", legend=True),
        "heat_flux": lambda: p.time_plot("heat_flux", [(get("heat_flux") * 1e-6, "Q", "-")],
                                         "heat flux [MW/m^2]", legend=True),
        "angle_of_attack": lambda: p.time_plot("angle_of_attack", [(get("alpha") * _DEG, "alpha", "-")],
                                               "angle of attack [deg]", legend=True),
        "density": lambda: _density(p, get("rho")),
        "orbit_elements": lambda: _orbit_elements(p, target),
        "ground_track": lambda: _ground_track(p, impact_points),
        "altitude_downrange": lambda: _altitude_downrange(p, impact_points),
    }
    assert list(draw) == list(PLOT_NAMES)
    wanted = list(PLOT_NAMES) if only is None else [s for s in PLOT_NAMES if s in set(only)]
    unknown = set(only or ()) - set(PLOT_NAMES)
    if unknown:
        raise ValueError(f"unknown trajectory plots {sorted(unknown)} (allowed: {', '.join(PLOT_NAMES)})")
    try:
        for stem in wanted:
            draw[stem]()
    finally:
        plt.close(p.fig)
    return p.paths


def _density(p, rho):
    ax = p._ax()
    p._by_phase(ax, np.where(rho > 0, rho, np.nan), lw=1.6)
    ax.set_yscale("log")
    p._phase_marks(ax)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("density [kg/m^3]")
    ax.legend(fontsize=7)
    p._save("density")


def _orbit_elements(p, target):
    d = p.d
    names = orbit_phases(d)
    idx = np.concatenate([np.arange(d.slices[n].start, d.slices[n].stop) for n in names])
    t = p.t[idx]
    target = target or {}
    panels = [
        ("a", "a [km]", 1e-3, "a", 1e-3), ("e", "e [-]", 1.0, "e", 1.0),
        ("inc", "i [deg]", _DEG, "i", 1.0), ("raan", "raan [deg]", _DEG, "raan", 1.0),
        ("argp", "argp [deg]", _DEG, "argp", 1.0), ("ta", "true anomaly [deg]", _DEG, None, 1.0),
        ("perigee_alt", "perigee alt. [km]", 1e-3, None, 1.0),
        ("apogee_alt", "apogee alt. [km]", 1e-3, None, 1.0),
    ]
    fig, axes = plt.subplots(2, 4, figsize=(11.0, 5.4), dpi=_DPI, sharex=True)
    try:
        for ax, (key, label, scale, tkey, tscale) in zip(axes.flat, panels):
            y = np.asarray(d[key], dtype=float)[idx] * scale
            for name in names:
                s = d.slices[name]
                m = (idx >= s.start) & (idx < s.stop)
                tt, yy = t[m], y[m]
                if scale == _DEG and key != "inc":  # angles in [0, 360): no line across a wrap
                    tt, yy = _break_wraps(yy, tt)[::-1]
                ax.plot(tt, yy, color=p.colors[name], lw=1.5, label=name)
            tv = target.get(tkey) if tkey else None
            if tv is not None and np.isfinite(tv):
                ax.axhline(tv * tscale, color="k", ls="--", lw=0.9, label="target")
            ax.set_ylabel(label, fontsize=8)
            ax.tick_params(labelsize=7)
            ax.ticklabel_format(axis="y", useOffset=False)
            ax.grid(True, alpha=0.35)
        for ax in axes[1]:
            ax.set_xlabel("time [s]", fontsize=8)
        axes.flat[0].legend(fontsize=7)
        p._save("orbit_elements", fig)
    finally:
        plt.close(fig)


def _impacts(impact_points) -> list[dict]:
    """The impact points that reached the ground (with lat/lon)."""
    return [ip for ip in impact_points or () if ip.get("impact") and "lat" in ip and "lon" in ip]


def _ground_track(p, impact_points=None):
    d = p.d
    ax = p._ax()
    pts = _impacts(impact_points)
    for k, ip in enumerate(pts):  # descent tracks first, under the ascent
        tr = ip.get("track")
        if tr and len(tr.get("lon", ())) > 1:
            x, y = _break_wraps(tr["lon"], tr["lat"])
            ax.plot(x, y, color="0.4", ls="--", lw=1.0, label="stage descent" if k == 0 else None)
    if pts:
        ax.plot([ip["lon"] for ip in pts], [ip["lat"] for ip in pts], "v", color="C3", ms=7,
                mec="k", mew=0.6, ls="none", label="impact points", gid="impact_points")
        for ip in pts:
            ax.annotate(str(ip["stage"]), (ip["lon"], ip["lat"]), textcoords="offset points",
                        xytext=(4, -10), fontsize=7, color="C3")
    lon, lat = np.asarray(d["lon"]) * _DEG, np.asarray(d["lat"]) * _DEG
    for name in d.phase_names:
        s = d.slices[name]
        x, y = _break_wraps(lon[s], lat[s])
        ax.plot(x, y, color=p.colors[name], lw=1.8, label=name)
    idx = d.boundary_indices()
    if idx:
        ax.plot(lon[idx], lat[idx], "kx", ms=8, label="phase boundary")
    ax.plot(math.degrees(d.launch["longitude"]), math.degrees(d.launch["latitude"]), "r*", ms=12,
            label="launch site")
    ax.plot(lon[-1], lat[-1], "ko", ms=5, mfc="none", label="injection")
    ax.set_xlabel("longitude [deg]")
    ax.set_ylabel("geodetic latitude [deg]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=7, loc="best")
    p._save("ground_track")


def _descent_downrange(p, track) -> np.ndarray:
    """Downrange (km) of a descent track from the derived history's reference point (the
    ascent's), so each arc starts on the ascent curve at its separation."""
    lat0, lon0 = p.d.launch["latitude"], p.d.launch["longitude"]
    lat, lon = np.radians(track["lat"]), np.radians(track["lon"])
    return np.asarray(ground_distance(lat0, lon0, lat, lon)[0], dtype=float) * 1e-3


def _altitude_downrange(p, impact_points=None):
    d = p.d
    ax = p._ax()
    for k, ip in enumerate(_impacts(impact_points)):
        tr = ip.get("track")
        if not tr or len(tr.get("h", ())) < 2:
            continue
        xs = _descent_downrange(p, tr)
        ax.plot(xs, np.asarray(tr["h"]) * 1e-3, color="0.4", ls="--", lw=1.0,
                label="stage descent (to geodetic h = 0)" if k == 0 else None)
        ax.plot(xs[-1], tr["h"][-1] * 1e-3, "v", color="C3", ms=6, mec="k", mew=0.6,
                label="impact points" if k == 0 else None)
        ax.annotate(str(ip["stage"]), (xs[-1], tr["h"][-1] * 1e-3), textcoords="offset points",
                    xytext=(3, 4), fontsize=7, color="C3")
    x, h = np.asarray(d["downrange"]) * 1e-3, np.asarray(d["h"]) * 1e-3
    for name in d.phase_names:
        s = d.slices[name]
        ax.plot(x[s], h[s], color=p.colors[name], lw=1.8, label=name)
    idx = d.boundary_indices()
    if idx:
        ax.plot(x[idx], h[idx], "kx", ms=8, label="phase boundary")
    ax.set_xlabel("downrange [km]")
    ax.set_ylabel("altitude [km]")
    ax.legend(fontsize=7, loc="best")
    p._save("altitude_downrange")
