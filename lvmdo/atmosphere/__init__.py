"""Atmosphere models as OpenMDAO components with a common interface.

Every model is a component ``Comp(num_nodes=nn)`` with input ``h`` (nn,) in m and outputs
``rho`` (kg/m**3), ``p`` (Pa), ``T`` (K) and ``sos`` (m/s), with diagonal partials.

* ``'us76'``        -- :class:`lvmdo.atmosphere.us76.US76AtmosphereComp` (0-1000 km, smooth)
* ``'exponential'`` -- ``lvmdo.atmosphere.exponential.ExponentialAtmosphereComp``
  (thesis Eq. 4.41)
* ``'nrlmsis'``     -- :class:`lvmdo.atmosphere.nrlmsis_table.NRLMSISTableAtmosphereComp`
  (NRLMSISE-00 corridor table, pass ``table=build_nrlmsis_table(...)``)

Use :func:`make_atmosphere` to build one by name; models are imported on demand.
"""
from __future__ import annotations

import importlib
from functools import partial

from lvmdo.atmosphere.exponential import exponential_atmosphere
from lvmdo.atmosphere.us76 import US76AtmosphereComp, us76_pressure, us76_with_derivatives
from lvmdo.constants import EXP_SCALE_HEIGHT, RHO0_SEA_LEVEL

__all__ = ["US76AtmosphereComp", "make_atmosphere", "atmosphere_function", "pressure_function", "ATMOSPHERE_MODELS"]

#: name -> (module, class) of the available atmosphere components.
ATMOSPHERE_MODELS = {
    "us76": ("lvmdo.atmosphere.us76", "US76AtmosphereComp"),
    "exponential": ("lvmdo.atmosphere.exponential", "ExponentialAtmosphereComp"),
    "nrlmsis": ("lvmdo.atmosphere.nrlmsis_table", "NRLMSISTableAtmosphereComp"),
}


def make_atmosphere(name, num_nodes, **options):
    """Instantiate the atmosphere component ``name`` ('us76' | 'exponential' | 'nrlmsis').

    Extra keyword ``options`` are passed to the component (e.g. ``scale_height`` of the
    exponential model).
    """
    key = str(name).lower()
    if key not in ATMOSPHERE_MODELS:
        raise ValueError(f"unknown atmosphere model {name!r}; choose from {sorted(ATMOSPHERE_MODELS)}")
    module, cls = ATMOSPHERE_MODELS[key]
    return getattr(importlib.import_module(module), cls)(num_nodes=num_nodes, **options)


def atmosphere_function(name, table=None, rho0=None, scale_height=None):
    """The vectorised model ``h -> (rho, p, T, sos, drho/dh, dp/dh, dT/dh, dsos/dh)`` of ``name``:
    what the components of that model evaluate (the ODE and the numpy right-hand side share it).

    ``table``: the NRLMSISTable of 'nrlmsis'; ``rho0``, ``scale_height``: the exponential model's.
    """
    key = str(name).lower()
    if key == "us76":
        return us76_with_derivatives
    if key == "nrlmsis":
        if table is None:
            raise ValueError("atmosphere 'nrlmsis' needs its table")
        return table.evaluate
    if key == "exponential":
        return partial(exponential_atmosphere, rho0=RHO0_SEA_LEVEL if rho0 is None else rho0,
                       scale_height=EXP_SCALE_HEIGHT if scale_height is None else scale_height)
    raise ValueError(f"unknown atmosphere model {name!r}; choose from {sorted(ATMOSPHERE_MODELS)}")


def density_scaled(model, scale: float):
    """``model`` (:func:`atmosphere_function`'s form) with its density and dρ/dh times ``scale`` (a
    dispersed atmosphere: pressure, temperature and speed of sound stay); ``model`` itself at 1."""
    if scale == 1.0:
        return model

    def scaled(h):
        out = list(model(h))
        out[0], out[4] = out[0] * scale, out[4] * scale
        return tuple(out)

    return scaled


def pressure_function(name, table=None, rho0=None, scale_height=None):
    """``h -> (p, dp/dh)`` of the model ``name``: the pressure of :func:`atmosphere_function` alone,
    the same values, for the rates of a phase without aerodynamics (the pressure-corrected thrust,
    Eq 4.7, reads nothing else of the atmosphere)."""
    key = str(name).lower()
    if key in ("us76", "nrlmsis"):
        if key == "nrlmsis" and table is None:
            raise ValueError("atmosphere 'nrlmsis' needs its table")

        return us76_pressure
    full = atmosphere_function(name, table, rho0, scale_height)

    def pressure(h):
        out = full(h)
        return out[1], out[5]

    return pressure


def __getattr__(name):
    # lazy access to ExponentialAtmosphereComp without importing it at package import
    if name == "ExponentialAtmosphereComp":
        return getattr(importlib.import_module("lvmdo.atmosphere.exponential"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
