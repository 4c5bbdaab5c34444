"""Motor data files (``components/motors/*.toml``): loading, and how the solid curves were built.

The thesis gives the Vega and Taurus solid-motor thrust curves only as figures (Figs. 4.18,
4.77).  The tables in ``components/motors`` are therefore *constructed* (not digitised) by
:func:`construct_solid_curve`, which honours the thesis's tabulated data exactly and uses
public data (``public-data.md``) only for the shape:

* knots ``t = [0, t_rise, t_max, t_tail, t_trim, t_b]`` with values
  ``[0, F_start, F_max, L, r L, 0]`` (``t_max``/``F_max`` omitted when no maximum is published,
  ``F_start = L`` when no start thrust is published); ``t_b`` is the thesis burn time,
  ``t_trim`` the thesis phase end (below), ``t_rise = 0.5 s`` (ignition transient),
  ``t_max = 0.3 t_b``, ``t_tail = t_trim − 0.07 t_b`` (a tail-off lasting 7 % of the burn)
  and ``r = TAIL_RESIDUAL = 0.05``: the tail-off ends at the phase end, so that what the
  trimming removes is the "very low thrust" of thesis Sec. 4.3.2, which "does not contribute
  to the ascent performance at all". (Until Dec 2026 the tail-off ended at ``t_b``; at the
  thesis phase ends the Castor 120 still gave 1023 kN and 1028 kg of its propellant was
  jettisoned unburnt — Taurus 708 kg instead of 804 kg, Vega LETO 2055 instead of 2112 kg.
  ``r`` is an assumption: Taurus payload 807.5 / 804.1 / 798.3 kg for r = 0.02 / 0.05 / 0.10.);
* the curve is the PCHIP interpolant through the knots (what :class:`ThrustTable` evaluates);
* ``F_start``, ``F_max`` are the published ratios start/avg and max/avg times the thesis's
  average vacuum thrust ``I / t_b`` when the source publishes an average (it is then used
  for the shape only), else the published absolute values;
* the level ``L`` at the start of the tail-off is solved (Brent) so that the exact integral
  of the interpolant equals the total impulse ``I = Isp g0 m_p`` (thesis Isp and propellant
  mass), i.e. the table is consistent with Eq. 4.9 and the thesis's propellant mass.

Tail-off trimming (thesis Sec. 4.3.2): the thesis ends each solid phase slightly before
burn-out (Vega Table 4.6: 106.7 / 76 / 116.8 s for burn times 109.9 / 77.1 / 119.6 s; Taurus
Table 4.20: 79.5 / 75 / 75.6 / 67.7 s for 84.6 / 77.9 / 75.8 / 68.6 s) by deleting the
last table points, because the near-zero thrust of the tail-off causes control
singularities.  The files carry this as ``trim_time``; :meth:`Motor.trimmed_table` cuts the
table there and :meth:`Motor.unburned_propellant` is the propellant left in the stage at the
cut (it is jettisoned with the stage, since the mass follows Eq. 4.9 from the thrust).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import tomllib
from scipy.optimize import brentq

from lvmdo.catalog import MOTOR_DIR  # components/motors (installed as package data)
from lvmdo.constants import G0
from lvmdo.propulsion.thrust_table import ThrustTable

__all__ = ["Motor", "load_motor", "list_motors", "construct_solid_curve", "MOTOR_DIR",
           "T_RISE", "T_MAX_FRAC", "T_TAIL_FRAC", "TAIL_RESIDUAL"]

#: Shape parameters of :func:`construct_solid_curve` (assumptions, see module docstring).
T_RISE = 0.5  # s, ignition transient to the start thrust
T_MAX_FRAC = 0.3  # time of the maximum thrust as a fraction of the burn time
T_TAIL_FRAC = 0.93  # 1 - T_TAIL_FRAC: duration of the tail-off as a fraction of the burn time
#: thrust left at the thesis phase end as a fraction of the tail-off level (ASSUMPTION: thesis
#: Sec 4.3.2 only says the trimmed points are "very low thrust values")
TAIL_RESIDUAL = 0.05


def construct_solid_curve(propellant_mass, isp, burn_time, trim_time, f_start=None, f_max=None):
    """Knots ``(t, thrust_vac)`` of a solid-motor curve with impulse ``isp g0 m_p`` whose
    tail-off ends at ``trim_time`` (the thesis phase end) with TAIL_RESIDUAL of its level.

    ``f_start``, ``f_max`` (N) are the shape values (None = not published).  Returns the
    knot arrays; the curve is the PCHIP through them.  Raises if no non-negative tail
    level reproduces the impulse.
    """
    impulse = isp * G0 * propellant_mass
    t = [0.0, T_RISE]
    if f_max is not None:
        t.append(T_MAX_FRAC * burn_time)
    t += [trim_time - (1.0 - T_TAIL_FRAC) * burn_time, trim_time, burn_time]
    t = np.array(t)
    if np.any(np.diff(t) <= 0):
        raise ValueError("curve knots not increasing (trim time too early or too late)")

    def values(level):
        v = [0.0, level if f_start is None else f_start]
        if f_max is not None:
            v.append(f_max)
        return np.array(v + [level, TAIL_RESIDUAL * level, 0.0])

    def residual(level):
        return ThrustTable(t, values(level)).total_impulse() - impulse

    hi = 10.0 * impulse / burn_time
    if residual(0.0) > 0 or residual(hi) < 0:
        raise ValueError("shape values inconsistent with the total impulse")
    level = brentq(residual, 0.0, hi, xtol=1e-9, rtol=1e-15)
    return t, values(level)


@dataclass(frozen=True)
class Motor:
    """One motor file.  Masses kg, times s, thrust N, lengths m."""

    name: str
    kind: str  # 'solid' | 'liquid'
    propellant_mass: float
    isp_vac: float
    burn_time: float
    nozzle_exit_diameter: float
    stage_diameter: float
    stage_structural_mass: float
    source: str
    trim_time: float | None = None
    motor_inert_mass: float | None = None
    thrust_vac_constant: float | None = None  # liquid engines
    t: np.ndarray | None = field(default=None, repr=False)
    thrust_vac: np.ndarray | None = field(default=None, repr=False)

    @property
    def exit_area(self):
        """Nozzle exit area A_e = pi d_e**2 / 4 (m**2), from the thesis exit diameter."""
        return math.pi * self.nozzle_exit_diameter**2 / 4.0

    @property
    def reference_area(self):
        """Stage cross-section pi d**2 / 4 (m**2)."""
        return math.pi * self.stage_diameter**2 / 4.0

    @property
    def total_impulse(self):
        """Isp g0 m_p (N s)."""
        return self.isp_vac * G0 * self.propellant_mass

    @property
    def mass_flow(self):
        """Constant mass flow T_vac / (Isp g0) of a liquid engine (kg/s, positive)."""
        if self.thrust_vac_constant is None:
            raise ValueError(f"{self.name} has no constant thrust")
        return self.thrust_vac_constant / (self.isp_vac * G0)

    @property
    def table(self):
        """Full thrust table (solid motors)."""
        if self.t is None:
            raise ValueError(f"{self.name} has no thrust table (constant-thrust engine)")
        return ThrustTable(self.t, self.thrust_vac)

    def trimmed_table(self):
        """Table cut at ``trim_time`` (thesis tail-off trimming); full table if none."""
        return self.table if self.trim_time is None else self.table.truncated(self.trim_time)

    def burned_propellant(self, t_end=None):
        """Propellant (kg) burnt from ignition to ``t_end`` (default: end), Eq. 4.9."""
        return self.table.total_impulse(t_end) / (self.isp_vac * G0)

    def unburned_propellant(self):
        """Propellant (kg) left in the stage when the phase ends at ``trim_time``."""
        if self.trim_time is None:
            return 0.0
        return self.propellant_mass - self.burned_propellant(self.trim_time)


def _path(name):
    p = Path(name)
    if p.suffix == ".toml" and p.exists():
        return p
    cand = MOTOR_DIR / f"{name}.toml"
    if not cand.exists():
        raise FileNotFoundError(f"no motor file {cand}; available: {list_motors()}")
    return cand


def list_motors():
    """Names of the motor files in :data:`MOTOR_DIR`."""
    return sorted(p.stem for p in MOTOR_DIR.glob("*.toml"))


def load_motor(name):
    """Load ``components/motors/<name>.toml`` (or a path to a motor file)."""
    with open(_path(name), "rb") as f:
        d = tomllib.load(f)
    thr = d.get("thrust", {})
    return Motor(
        name=d["name"],
        kind=d["type"],
        propellant_mass=float(d["propellant_mass"]),
        isp_vac=float(d["isp_vac"]),
        burn_time=float(d["burn_time"]),
        nozzle_exit_diameter=float(d["nozzle_exit_diameter"]),
        stage_diameter=float(d["stage_diameter"]),
        stage_structural_mass=float(d["stage_structural_mass"]),
        source=d["source"],
        trim_time=d.get("trim_time"),
        motor_inert_mass=d.get("motor_inert_mass"),
        thrust_vac_constant=d.get("thrust_vac_constant"),
        t=np.array(thr["t"], float) if "t" in thr else None,
        thrust_vac=np.array(thr["thrust_vac"], float) if "thrust_vac" in thr else None,
    )
