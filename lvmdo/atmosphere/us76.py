"""U.S. Standard Atmosphere 1976 (COESA 1976), 0-1000 km geometric altitude, smooth.

Atmosphere-component interface (shared with ``ExponentialAtmosphereComp``)
--------------------------------------------------------------------------
``Comp(num_nodes=nn)``; input ``h`` (nn,) in m (geometric altitude); outputs ``rho``
(kg/m**3), ``p`` (Pa), ``T`` (K), ``sos`` (m/s), each with diagonal partials w.r.t. ``h``
declared with ``rows=cols=np.arange(nn)``.

Model
-----
* **0-86 km**: the standard's seven-layer model in geopotential altitude
  ``H = r0 Z / (r0 + Z)`` with its exact closed forms for ``p`` and molecular-scale
  temperature ``T_M``; ``rho = p / (R T_M)``, ``sos = sqrt(gamma R T_M)``.  The kinetic
  temperature is ``T = T_M (M / M0)``; ``M / M0`` departs from 1 only between 80 and 86 km
  (the standard's Table 8, linearly interpolated), e.g. ``T(86 km) = 186.8673 K`` versus
  ``T_M = 186.946 K``.
* **86-1000 km**: kinetic temperature from the standard's defining segments (isothermal
  86-91 km, elliptical 91-110 km, linear 12 K/km 110-120 km, exponential to
  ``T_inf = 1000 K`` above 120 km).  Pressure and density are the standard's published
  Table I values at 25 altitudes (``data/us76_upper.csv``, with its source note),
  interpolated by natural-log cubic splines (pressure spline with the hydrostatic slope of
  the lower model at 86 km).  The standard's species-diffusion equations are *not*
  integrated here.  ``sos = sqrt(gamma p / rho)`` (the standard defines the speed of
  sound only below 86 km; this is its continuation with the molecular-scale temperature).
  The thesis (Sec. 4.1.1.5) notes that extrapolating T linearly and p logarithmically
  above 86 km is common practice; the table-based model is used instead because such an
  extrapolation misses the standard's densities by orders of magnitude at 150 km and above.
* **Smooth interpolant** (what :func:`us76` and :class:`US76AtmosphereComp` return):
  C2 cubic splines of ``ln rho``, ``ln p`` and ``T`` through the reference model on a
  uniform 100 m grid from 0 to 1000 km, built once on first use.  It is C1 (indeed C2)
  across the layer boundaries where the standard itself has slope kinks; the price is a
  relative deviation from the piecewise reference of < 1e-3 within ~0.5 km of a kink and
  < 1e-6 elsewhere (see tests/unit/test_us76.py).
* **Outside 0-1000 km**: below 0 the values are clamped to sea level (zero derivative);
  above 1000 km ``ln rho``, ``ln p`` and ``T`` continue linearly with their slope at
  1000 km (exponential decay with the local scale height, T ~ constant).
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import openmdao.api as om
from scipy.interpolate import CubicSpline

from lvmdo.constants import G0, GAMMA_AIR, P0_SEA_LEVEL, R0_US76, R_AIR, T0_SEA_LEVEL

__all__ = [
    "US76AtmosphereComp",
    "us76",
    "us76_with_derivatives",
    "us76_pressure",
    "us76_reference",
    "geopotential_altitude",
    "Z_TOP",
]

#: Top of the tabulated standard (m).
Z_TOP = 1000.0e3
_DZ_GRID = 100.0  # m, spacing of the smooth interpolant's grid

# Lower atmosphere (standard Table 4): base geopotential altitude (m), lapse rate of T_M (K/m)
_H_BASE = np.array([0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0])
_LAPSE = np.array([-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3])
_Z86 = 86000.0
# Standard Table 8: M/M0 from 80 to 86 km geometric, every 0.5 km.
_MRATIO_Z = np.arange(80.0e3, 86.0e3 + 1.0, 500.0)
_MRATIO = np.array([1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870,
                    0.999829, 0.999786, 0.999741, 0.999694, 0.999641, 0.999579])
# Upper atmosphere temperature (standard Sec. 1.2.5): segment bases (m) and coefficients.
_T7 = 186.8673  # K, 86-91 km
_Z8, _Z9, _Z10 = 91.0e3, 110.0e3, 120.0e3
_TC, _A_ELL, _a_ELL = 263.1905, -76.3232, -19.9429e3  # K, K, m
_T9, _LK9 = 240.0, 12.0e-3  # K, K/m
_T10, _TINF = 360.0, 1000.0  # K
_LAMBDA = _LK9 / (_TINF - _T10)  # 1/m

_GMR = G0 / R_AIR  # g0' M0 / R*  (K/m)


def _base_values():
    """T_M and p at each lower layer base (standard Table 4, computed exactly)."""
    t_b = [T0_SEA_LEVEL]
    p_b = [P0_SEA_LEVEL]
    for k in range(len(_H_BASE) - 1):
        dh = _H_BASE[k + 1] - _H_BASE[k]
        t1 = t_b[k] + _LAPSE[k] * dh
        if _LAPSE[k] == 0.0:
            p1 = p_b[k] * np.exp(-_GMR * dh / t_b[k])
        else:
            p1 = p_b[k] * (t_b[k] / t1) ** (_GMR / _LAPSE[k])
        t_b.append(t1)
        p_b.append(p1)
    return np.array(t_b), np.array(p_b)


_TM_BASE, _P_BASE = _base_values()


def geopotential_altitude(z):
    """Geopotential altitude H (m') of geometric altitude z (m): ``r0 z / (r0 + z)``."""
    z = np.asarray(z, dtype=float)
    return R0_US76 * z / (R0_US76 + z)


def _lower(z):
    """Exact 0-86 km model: (T, p, rho, T_M) at geometric altitude z (m)."""
    hg = geopotential_altitude(z)
    k = np.clip(np.searchsorted(_H_BASE, hg, side="right") - 1, 0, len(_H_BASE) - 1)
    lapse = _LAPSE[k]
    t_m = _TM_BASE[k] + lapse * (hg - _H_BASE[k])
    iso = lapse == 0.0
    safe_l = np.where(iso, 1.0, lapse)
    p = np.where(
        iso,
        _P_BASE[k] * np.exp(-_GMR * (hg - _H_BASE[k]) / _TM_BASE[k]),
        _P_BASE[k] * (_TM_BASE[k] / t_m) ** (_GMR / safe_l),
    )
    rho = p / (R_AIR * t_m)
    t = t_m * np.interp(z, _MRATIO_Z, _MRATIO, left=1.0, right=_MRATIO[-1])
    return t, p, rho, t_m


def _upper_temperature(z):
    """Kinetic temperature (K) of the standard above 86 km, z in m (vectorised)."""
    z = np.asarray(z, dtype=float)
    arg = np.clip(1.0 - ((z - _Z8) / _a_ELL) ** 2, 0.0, 1.0)
    t_ell = _TC + _A_ELL * np.sqrt(arg)
    t_lin = _T9 + _LK9 * (z - _Z9)
    xi = (z - _Z10) * (R0_US76 + _Z10) / (R0_US76 + z)
    t_exp = _TINF - (_TINF - _T10) * np.exp(-_LAMBDA * xi)
    return np.where(z < _Z8, _T7, np.where(z < _Z9, t_ell, np.where(z < _Z10, t_lin, t_exp)))


def _read_upper_table():
    path = Path(__file__).with_name("data") / "us76_upper.csv"
    lines = [ln.strip() for ln in path.read_text().splitlines()
             if ln.strip() and not ln.startswith("#")]
    header = lines[0].split(",")
    rows = [[float(x) if x else np.nan for x in ln.split(",")] for ln in lines[1:]]
    data = np.array(rows)
    cols = {name: data[:, i] for i, name in enumerate(header)}
    return cols["z_km"] * 1e3, cols["p_Pa"], cols["rho_kgm3"]


@lru_cache(maxsize=1)
def _upper_splines():
    z, p, rho = _read_upper_table()
    ok_p = np.isfinite(p)
    ok_r = np.isfinite(rho)
    # hydrostatic slope of ln p at 86 km from the lower model: -g M0 / (R* T_M)
    _, _, _, tm86 = _lower(np.array(_Z86))
    g86 = G0 * (R0_US76 / (R0_US76 + _Z86)) ** 2
    dlnp86 = -g86 / (R_AIR * float(tm86))
    s_p = CubicSpline(z[ok_p], np.log(p[ok_p]), bc_type=((1, dlnp86), "not-a-knot"))
    s_r = CubicSpline(z[ok_r], np.log(rho[ok_r]), bc_type="not-a-knot")
    return s_p, s_r


def us76_reference(h):
    """Piecewise reference model (not smoothed): ``(rho, p, T, sos)`` at geometric h (m).

    Exact standard below 86 km; above, analytic T and log-spline of the published table.
    Valid for 0 <= h <= 1000 km (values outside are clamped to that range).
    """
    z = np.clip(np.asarray(h, dtype=float), 0.0, Z_TOP)
    t_lo, p_lo, rho_lo, _ = _lower(np.minimum(z, _Z86))
    s_p, s_r = _upper_splines()
    zu = np.maximum(z, _Z86)
    p_hi = np.exp(s_p(zu))
    rho_hi = np.exp(s_r(zu))
    t_hi = _upper_temperature(zu)
    up = z > _Z86
    rho = np.where(up, rho_hi, rho_lo)
    p = np.where(up, p_hi, p_lo)
    t = np.where(up, t_hi, t_lo)
    return rho, p, t, np.sqrt(GAMMA_AIR * p / rho)


@lru_cache(maxsize=1)
def _smooth_tables():
    """Piecewise-cubic coefficients (4, n) of ln rho, ln p, T on the uniform grid."""
    grid = np.linspace(0.0, Z_TOP, int(round(Z_TOP / _DZ_GRID)) + 1)
    rho, p, t, _ = us76_reference(grid)
    out = []
    for y in (np.log(rho), np.log(p), t):
        cs = CubicSpline(grid, y, bc_type="not-a-knot")
        out.append(np.ascontiguousarray(cs.c))  # (4, n-1), highest power first
    return grid, out


def _eval_pp(coefs, grid, z):
    """Value and derivative of each piecewise cubic of ``coefs`` (on the same uniform grid) at z
    (complex-step safe); the interval and offset are found once for all of them."""
    n_int = coefs[0].shape[1]
    idx = np.minimum(np.maximum(np.floor(np.real(z) / _DZ_GRID).astype(int), 0), n_int - 1)
    dx = z - grid[idx]
    out = []
    for coef in coefs:
        c3, c2, c1, c0 = coef[:, idx]
        out.append((((c3 * dx + c2) * dx + c1) * dx + c0, (3.0 * c3 * dx + 2.0 * c2) * dx + c1))
    return out


def _smooth(h, which):
    """(y, dy/dh) of the smooth tables ``which`` (indices into ln rho, ln p, T) at geometric altitude
    h (m): flat clamp below 0 (zero slope), linear continuation above the top."""
    h = np.asarray(h)
    if not np.iscomplexobj(h):
        h = h.astype(float)
    grid, tables = _smooth_tables()
    hr = np.real(h)
    below = hr < 0.0
    above = hr > Z_TOP
    z = np.where(below, 0.0, np.where(above, Z_TOP, h))
    ext = np.where(above, h - Z_TOP, 0.0)
    out = []
    for y, d in _eval_pp([tables[k] for k in which], grid, z):
        out.append((y + d * ext, np.where(below, np.zeros_like(d), d)))
    return out


def us76_with_derivatives(h):
    """Smooth US76 values and derivatives at geometric altitude h (m), vectorised.

    Returns ``(rho, p, T, sos, drho_dh, dp_dh, dT_dh, dsos_dh)`` in SI units.
    Complex inputs are supported (complex step).
    """
    (lr, dlr), (lp, dlp), (t, dt) = _smooth(h, (0, 1, 2))
    rho = np.exp(lr)
    p = np.exp(lp)
    sos = np.sqrt(GAMMA_AIR * p / rho)
    return rho, p, t, sos, rho * dlr, p * dlp, dt, 0.5 * sos * (dlp - dlr)


def us76_pressure(h):
    """``(p, dp_dh)`` of :func:`us76_with_derivatives` alone (the pressure of the NRLMSISE-00
    table), without evaluating the density and temperature tables."""
    ((lp, dlp),) = _smooth(h, (1,))
    p = np.exp(lp)
    return p, p * dlp


def us76(h):
    """Smooth US76 ``(rho, p, T, sos)`` at geometric altitude h (m)."""
    return us76_with_derivatives(h)[:4]


class US76AtmosphereComp(om.ExplicitComponent):
    """US Standard Atmosphere 1976 (smooth interpolant), see the module docstring."""

    def initialize(self):
        self.options.declare("num_nodes", types=int, default=1, desc="number of nodes")

    def setup(self):
        nn = self.options["num_nodes"]
        self.add_input("h", val=np.zeros(nn), shape=(nn,), units="m",
                       desc="geometric altitude")
        self.add_output("rho", val=np.ones(nn), shape=(nn,), units="kg/m**3", desc="density")
        self.add_output("p", val=np.ones(nn), shape=(nn,), units="Pa", desc="pressure")
        self.add_output("T", val=np.ones(nn), shape=(nn,), units="K",
                        desc="kinetic temperature")
        self.add_output("sos", val=np.ones(nn), shape=(nn,), units="m/s",
                        desc="speed of sound")
        ar = np.arange(nn)
        for name in ("rho", "p", "T", "sos"):
            self.declare_partials(name, "h", rows=ar, cols=ar)
        _smooth_tables()  # build the interpolant once, at setup

    def compute(self, inputs, outputs):
        rho, p, t, sos = us76(inputs["h"])
        outputs["rho"] = rho
        outputs["p"] = p
        outputs["T"] = t
        outputs["sos"] = sos

    def compute_partials(self, inputs, partials):
        _, _, _, _, drho, dp, dt, dsos = us76_with_derivatives(inputs["h"])
        partials["rho", "h"] = drho
        partials["p", "h"] = dp
        partials["T", "h"] = dt
        partials["sos", "h"] = dsos
