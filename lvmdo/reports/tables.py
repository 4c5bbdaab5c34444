"""Time-history tables of a solved trajectory: ``trajectory.csv`` and ``trajectory.xlsx``.

The columns follow the thesis's App. C.3 results workbook (``header1``: t, r, v, mass, u,
r, dlong, delta, vrel, chi, gamma, alt, v_i, long, range, rho, q, Q, thrust angles, psi,
acceleration, orbit elements), plus geodetic quantities.  Units are in the headers
(``time [s]``); angles are written in degrees, everything else in SI.

``trajectory.xlsx`` (written by :mod:`lvmdo.writers` with XlsxWriter) has one sheet
per phase and a ``summary`` sheet (key/value rows).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from lvmdo.writers import write_csv, write_xlsx

__all__ = ["COLUMNS", "history_table", "write_trajectory_csv", "write_trajectory_xlsx",
           "summary_rows"]

_DEG = 180.0 / math.pi

#: (derived key, component or None, header, scale): the column order of the tables
COLUMNS = [
    ("time", None, "time [s]", 1.0),
    ("r", 0, "r_x [m]", 1.0), ("r", 1, "r_y [m]", 1.0), ("r", 2, "r_z [m]", 1.0),
    ("v", 0, "v_x [m/s]", 1.0), ("v", 1, "v_y [m/s]", 1.0), ("v", 2, "v_z [m/s]", 1.0),
    ("m", None, "mass [kg]", 1.0),
    ("u", 0, "u_x [-]", 1.0), ("u", 1, "u_y [-]", 1.0), ("u", 2, "u_z [-]", 1.0),
    ("radius", None, "radius [m]", 1.0),
    ("h", None, "altitude [m]", 1.0),
    ("alt_geodetic", None, "geodetic altitude [m]", 1.0),
    ("lon_rel", None, "longitude from launch meridian [deg]", _DEG),
    ("lon", None, "longitude [deg]", _DEG),
    ("lat_gc", None, "geocentric latitude [deg]", _DEG),
    ("lat", None, "geodetic latitude [deg]", _DEG),
    ("downrange", None, "downrange [m]", 1.0),
    ("v_inertial", None, "inertial speed [m/s]", 1.0),
    ("v_rel", None, "relative speed [m/s]", 1.0),
    ("mach", None, "Mach [-]", 1.0),
    ("fpa", None, "flight path angle [deg]", _DEG),
    ("heading", None, "heading [deg]", _DEG),
    ("fpa_inertial", None, "inertial flight path angle [deg]", _DEG),
    ("heading_inertial", None, "inertial heading [deg]", _DEG),
    ("rho", None, "density [kg/m^3]", 1.0),
    ("q", None, "dynamic pressure [Pa]", 1.0),
    ("heat_flux", None, "heat flux [W/m^2]", 1.0),
    ("alpha", None, "angle of attack [deg]", _DEG),
    ("q_alpha", None, "q alpha [Pa deg]", _DEG),
    ("thrust", None, "thrust [N]", 1.0),
    ("drag", None, "drag [N]", 1.0),
    ("axial_accel", None, "axial acceleration [m/s^2]", 1.0),
    ("sensed_accel", None, "sensed acceleration [m/s^2]", 1.0),
    ("dvdt", None, "d|v|/dt [m/s^2]", 1.0),
    ("thrust_azimuth", None, "thrust azimuth [deg]", _DEG),
    ("thrust_elevation", None, "thrust elevation [deg]", _DEG),
    ("psi_lateral", None, "thrust angle lateral [deg]", _DEG),
    ("psi_vertical", None, "thrust angle vertical [deg]", _DEG),
    ("a", None, "a [m]", 1.0),
    ("e", None, "e [-]", 1.0),
    ("inc", None, "i [deg]", _DEG),
    ("raan", None, "raan [deg]", _DEG),
    ("argp", None, "argp [deg]", _DEG),
    ("ta", None, "true anomaly [deg]", _DEG),
    ("perigee_alt", None, "perigee altitude [m]", 1.0),
    ("apogee_alt", None, "apogee altitude [m]", 1.0),
]


def history_table(derived, phase: str | None = None):
    """``(headers, matrix)`` of the time histories (all nodes, or one phase's).

    Columns whose quantity is missing from ``derived`` are left out.
    """
    cols, headers = [], []
    s = slice(None) if phase is None else derived.slices[phase]
    for key, comp, header, scale in COLUMNS:
        if key not in derived:
            continue
        arr = np.asarray(derived[key], dtype=float)[s]
        cols.append((arr if comp is None else arr[:, comp]) * scale)
        headers.append(header)
    n = len(np.asarray(derived["time"])[s])
    matrix = np.column_stack(cols) if cols else np.empty((n, 0))
    return headers, matrix


def write_trajectory_csv(derived, path: Path) -> Path:
    """One CSV over the whole flight, a ``phase`` column first (boundary nodes once per phase)."""
    headers, matrix = history_table(derived)
    phases = list(derived.phase)
    rows = [[ph, *row] for ph, row in zip(phases, matrix.tolist())]
    return write_csv(Path(path), ["phase", *headers], rows)


def summary_rows(summary: dict) -> list[tuple[str, object]]:
    """Flatten a summary dict into (key, value) rows (nested keys joined with '.')."""
    out = []

    def walk(prefix, obj):
        if isinstance(obj, dict):
            for k, v in obj.items():
                walk(f"{prefix}.{k}" if prefix else str(k), v)
        elif isinstance(obj, (list, tuple)):
            for i, v in enumerate(obj):
                walk(f"{prefix}[{i}]", v)
        else:
            out.append((prefix, obj))

    walk("", summary)
    return out


def _cell(v):
    if isinstance(v, (np.floating, float)):
        v = float(v)
        return v if math.isfinite(v) else None
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, (str, int, bool)) or v is None:
        return v
    return str(v)


def _sheet_name(name: str, used: set) -> str:
    bad = '[]:*?/\\'
    base = "".join("_" if c in bad else c for c in name)[:31] or "phase"
    out, k = base, 1
    while out.lower() in used:
        suffix = f"_{k}"
        out = base[: 31 - len(suffix)] + suffix
        k += 1
    used.add(out.lower())
    return out


def write_trajectory_xlsx(derived, path: Path, summary: dict | None = None) -> Path:
    """Workbook with a ``summary`` sheet and one sheet per phase (:mod:`lvmdo.writers`)."""
    used = {"summary"}
    sheets = [("summary", [["key", "value"], *([k, _cell(v)] for k, v in summary_rows(summary or {}))])]
    for name in derived.phase_names:
        headers, matrix = history_table(derived, name)
        sheets.append((_sheet_name(name, used), [headers, *matrix.tolist()]))
    return write_xlsx(path, sheets)
