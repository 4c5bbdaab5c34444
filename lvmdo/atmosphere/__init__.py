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

from lvmdo.atmosphere.us76 import US76AtmosphereComp

__all__ = ["US76AtmosphereComp", "make_atmosphere", "ATMOSPHERE_MODELS"]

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


def __getattr__(name):
    # lazy access to ExponentialAtmosphereComp without importing it at package import
    if name == "ExponentialAtmosphereComp":
        return getattr(importlib.import_module("lvmdo.atmosphere.exponential"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
