"""The ``[dispersion]`` table (``[study] kind = "dispersion"``, issue 24): a Monte Carlo of a
trajectory study's optimum under dispersed vehicle, atmosphere and wind parameters.

Every sample is the base study with the dispersed quantities moved from their nominal values
(lvmdo.study.dispersion_design), run twice: the re-optimization (what an ideal guidance could
deliver: the payload distribution and the flight performance reserve) and the nominal open-loop
controls flown through the dispersed model (orbit errors, load extremes, impact points).
"""
from __future__ import annotations

from typing import Literal

from pydantic import Field, PrivateAttr

from lvmdo.study.fields import OrderedPair, Quantity, StrictModel

#: name -> (argument, kind of deviation, description): "relative" quantities are factors (1 + δ) on the
#: nominal value with δ drawn from the distribution; "m/s" ones are the value itself
VOCABULARY = {
    "thrust": ("stage", "relative", "burn rate: thrust and mass flow × (1 + δ), the burn time / (1 + δ), the same "
               "impulse (a thrust table T(t) becomes (1 + δ) T((1 + δ) t)); the fixed durations of the stage's burns "
               "follow"),
    "isp": ("stage", "relative", "vacuum Isp × (1 + δ) at the same mass flow, so the thrust too (a solid's table "
            "values, a liquid's level): the same propellant gives (1 + δ) times the impulse"),
    "propellant_mass": ("stage", "relative", "propellant of one unit × (1 + δ); a solid on a thrust table burns it "
                        "in the same time: its thrust × (1 + δ)"),
    "structural_mass": ("stage", "relative", "dry mass of one unit × (1 + δ)"),
    "cd_scale": (None, "relative", "every phase's drag C_D S_ref × (1 + δ), as lvmdo sens's cd_scale"),
    "density_scale": (None, "relative", "air density × (1 + δ) ([environment] density_scale)"),
    "wind_east": (None, "m/s", "eastward component of a uniform horizontal wind"),
    "wind_north": (None, "m/s", "northward component of a uniform horizontal wind"),
}


class DispersedQuantitySpec(StrictModel):
    """One dispersed quantity: a name of :data:`VOCABULARY` (``thrust:P80``) and its distribution
    of δ (relative quantities) or of the value (m/s)."""

    name: str = Field(min_length=1, description="thrust:<stage>, isp:<stage>, propellant_mass:<stage>, "
                      "structural_mass:<stage>, cd_scale, density_scale, wind_east, wind_north")
    distribution: Literal["normal", "uniform", "truncnormal"] = Field(
        "normal", description="normal (sigma), uniform (bounds) or a normal truncated to bounds (sigma, bounds)")
    sigma: Quantity(None, ge=0, description="1 σ of δ (a fraction: 0.01 is 1 %) or of the wind component (m/s)") | None = None
    bounds: OrderedPair(None) | None = Field(None, description="[low, high] of δ or of the wind (m/s): the uniform "
                                             "range, or where the normal is truncated")


class DispersionSpec(StrictModel):
    base: str = Field(min_length=1, description="the trajectory study dispersed: a path relative to this file, or "
                      "a shipped example name")
    quantities: list[DispersedQuantitySpec] = Field(min_length=1, description="the dispersed quantities")
    samples: int = Field(ge=1, le=100000, description="number of samples")
    seed: int = Field(0, ge=0, description="seed of the sampling (the same seed, the same samples)")
    sampling: Literal["sobol", "lhs", "random"] = Field(
        "sobol", description="scrambled Sobol' sequence, Latin hypercube (scipy.stats.qmc) or plain random")
    probability: Quantity(None, gt=0.5, lt=1, description="the flight performance reserve covers this share of "
                          "the samples (0.997: 3 σ of a normal)") = 0.997
    open_loop: bool = Field(True, description="also fly the nominal open-loop controls through each sample's model "
                            "(orbit-element errors, q, q α and axial-acceleration extremes, impact points)")
    linear_check: bool = Field(True, description="the payload variance from the KKT sensitivities of the nominal "
                               "optimum, Σ (∂J/∂θ_i σ_i)², beside the Monte Carlo variance (the quantities lvmdo sens "
                               "knows: structural_mass, cd_scale)")
    case_reports: bool = Field(False, description="write each sample's full report (cases/case_NNNN/)")
    worst: int = Field(5, ge=0, le=100, description="the worst samples listed with their --set lines")
    #: the expanded samples (lvmdo.study.dispersion_design.DispersionDesign), attached by the loader
    _design: object = PrivateAttr(None)
