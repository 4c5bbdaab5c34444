"""NRLMSISE-00 density and temperature along the flight corridor, US76 pressure (Sec. 4.1.1.5).

The thesis takes temperature and total mass density from NRLMSISE-00 (Matlab
``atmosnrlmsise00``, at the vehicle's position and the launch date) and the pressure from the
US Standard Atmosphere 1976 (``atmoscoesa``), because NRLMSISE-00 gives no pressure.  Calling
MSIS at every collocation node was the thesis's run-time bottleneck (Sec. 4.3.4: 242 s for
90,000 calls); here the model is evaluated **once at setup** on a 0.5 km altitude grid at
one point of the corridor (geodetic latitude/longitude, UTC date-time) and replaced by C2
cubic splines of ``ln rho`` and ``T`` in altitude (one pymsis call, a few ms).

* MSIS: ``pymsis.msis.run(..., version=0)`` (NRLMSISE-00) with **explicit** F10.7 (previous
  day), F10.7a (81-day centred mean) and daily Ap: pymsis would otherwise download a
  space-weather file.  The 7-element ap array is filled with the daily Ap (pymsis uses only
  element 0 unless storm-time mode is switched on).  pymsis altitudes are geodetic km.
* ``p``: :func:`lvmdo.atmosphere.us76.us76_pressure` (the project's smooth US76).
* ``sos = sqrt(gamma R T)`` with MSIS's kinetic temperature, thesis Eq. 4.18 (air constants);
  above ~90 km, where the mean molar mass drops, this is the thesis's continuation, not a
  physical speed of sound -- it only feeds the Mach number, irrelevant there.
* Outside 0-1000 km: below 0 the sea-level values are held; above 1000 km ``ln rho``
  continues linearly (exponential decay with the local scale height) and T is held.

The altitude input ``h`` is whatever the caller uses (the ascent ODE passes the spherical
altitude |r| - R_e, as the thesis does, Sec. 4.1.1.4); the table is evaluated as if it were
the geodetic altitude above the corridor point, i.e. horizontal variation along the
trajectory is neglected.
"""
from __future__ import annotations

import time as _time
from dataclasses import dataclass, field

import numpy as np
import openmdao.api as om
from scipy.interpolate import CubicSpline

from lvmdo.atmosphere.us76 import us76_pressure
from lvmdo.constants import GAMMA_AIR, R_AIR
from lvmdo.numerics import PiecewiseCubic

__all__ = ["NRLMSISTable", "build_nrlmsis_table", "msis00_direct", "NRLMSISTableAtmosphereComp"]

#: altitude grid of the table (m)
H_MAX = 1000.0e3
DH = 500.0


def msis00_direct(date, lat, lon, h, f107, f107a, ap):
    """(rho kg/m**3, T K) from NRLMSISE-00 at geodetic ``lat``, ``lon`` (deg), altitudes
    ``h`` (m, array), UTC ``date`` (numpy.datetime64 or ISO string).  No downloads."""
    from pymsis import msis  # deferred: the compiled NRLMSISE-00 model, only while a table is built

    for name, val in (("f107", f107), ("f107a", f107a), ("ap", ap)):
        if val is None:
            raise ValueError(f"{name} must be given explicitly (pymsis would download space weather)")
    h = np.atleast_1d(np.asarray(h, float))
    out = msis.run(np.datetime64(date), float(lon), float(lat), h / 1e3,
                   [float(f107)], [float(f107a)], [[float(ap)] * 7], version=0)
    out = np.asarray(out).reshape(-1, out.shape[-1])
    return out[:, 0], out[:, 10]


@dataclass(frozen=True)
class NRLMSISTable:
    """Spline tables of ``ln rho`` and ``T`` vs altitude; see the module docstring."""

    h: np.ndarray
    rho: np.ndarray
    T: np.ndarray
    date: str
    lat: float
    lon: float
    f107: float
    f107a: float
    ap: float
    build_seconds: float = 0.0
    _lr: PiecewiseCubic = field(init=False, repr=False, compare=False)
    _t: PiecewiseCubic = field(init=False, repr=False, compare=False)
    #: [altitudes, result] of the last :meth:`evaluate`
    _last: list = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "_last", [None, None])
        object.__setattr__(self, "_lr", PiecewiseCubic.from_ppoly(
            CubicSpline(self.h, np.log(self.rho), bc_type="not-a-knot"), extrapolate="linear"))
        object.__setattr__(self, "_t", PiecewiseCubic.from_ppoly(
            CubicSpline(self.h, self.T, bc_type="not-a-knot"), extrapolate="clamp"))

    def evaluate(self, h):
        """(rho, p, T, sos, drho/dh, dp/dh, dT/dh, dsos/dh) at altitudes ``h`` (m), read-only arrays.

        The last call's altitudes and result are kept: the guess's α / qα steering and its ODE
        evaluation ask for the same altitudes in turn (as do an ODE component's compute and
        compute_partials), and a table evaluation costs ~50 µs against ~2 µs for the comparison.
        """
        h = np.asarray(h)
        last_h, last = self._last
        if last_h is not None and last_h.shape == h.shape and last_h.dtype == h.dtype and np.array_equal(last_h, h):
            return last
        out = self._evaluate(h)
        for a in out:
            a.setflags(write=False)
        self._last[:] = [h.copy(), out]
        return out

    def _evaluate(self, h):
        hr = np.real(h)
        lr, dlr = self._lr.evaluate(h)
        below = hr < self.h[0]
        # hold sea-level values below the table (zero slope), like us76
        lr = np.where(below, np.log(self.rho[0]), lr)
        dlr = np.where(below, 0.0, dlr)
        rho = np.exp(lr)
        t, dt = self._t.evaluate(h)
        p, dp = us76_pressure(h)
        sos = np.sqrt(GAMMA_AIR * R_AIR * t)
        return rho, p, t, sos, rho * dlr, dp, dt, 0.5 * sos * dt / t

    def __call__(self, h):
        """(rho, p, T, sos) -- a numpy atmosphere function, e.g. for trajectory re-simulation."""
        return self.evaluate(h)[:4]

    def density(self, h):
        return self.evaluate(h)[0]


def build_nrlmsis_table(date, lat, lon, f107, f107a, ap, h_max=H_MAX, dh=DH):
    """Evaluate NRLMSISE-00 once on ``0..h_max`` every ``dh`` metres and build the table.

    ``date``: UTC launch date-time (``numpy.datetime64`` or ISO string); ``lat``, ``lon``:
    geodetic latitude / longitude of the corridor point (deg); ``f107``, ``f107a``, ``ap``:
    explicit space-weather indices (required).
    """
    t0 = _time.perf_counter()
    h = np.arange(0.0, h_max + 0.5 * dh, dh)
    rho, temp = msis00_direct(date, lat, lon, h, f107, f107a, ap)
    tab = NRLMSISTable(h, rho, temp, str(np.datetime64(date)), float(lat), float(lon),
                       float(f107), float(f107a), float(ap))
    object.__setattr__(tab, "build_seconds", _time.perf_counter() - t0)
    return tab


class NRLMSISTableAtmosphereComp(om.ExplicitComponent):
    """Atmosphere-component interface (as ``US76AtmosphereComp``): ``h`` (nn,) m ->
    ``rho``, ``p``, ``T``, ``sos``, diagonal partials.  Option ``table``: an
    :class:`NRLMSISTable` (from :func:`build_nrlmsis_table`)."""

    def initialize(self):
        self.options.declare("num_nodes", types=int)
        self.options.declare("table", types=NRLMSISTable)

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        self.add_input("h", val=np.zeros(nn), units="m", desc="altitude")
        self.add_output("rho", val=np.ones(nn), units="kg/m**3", desc="NRLMSISE-00 density")
        self.add_output("p", val=np.ones(nn), units="Pa", desc="US76 pressure")
        self.add_output("T", val=np.ones(nn), units="K", desc="NRLMSISE-00 temperature")
        self.add_output("sos", val=np.ones(nn), units="m/s", desc="speed of sound (Eq. 4.18)")
        for out in ("rho", "p", "T", "sos"):
            self.declare_partials(out, "h", rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        rho, p, t, sos = self.options["table"].evaluate(inputs["h"])[:4]
        outputs["rho"], outputs["p"], outputs["T"], outputs["sos"] = rho, p, t, sos

    def compute_partials(self, inputs, partials):
        d = self.options["table"].evaluate(inputs["h"])
        partials["rho", "h"], partials["p", "h"] = d[4], d[5]
        partials["T", "h"], partials["sos", "h"] = d[6], d[7]
