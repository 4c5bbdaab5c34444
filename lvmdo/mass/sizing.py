"""Stage sizing: structural mass from propellant mass, stage mass and GLOM (thesis Ch. 5, Eq 3.12).

One interface, :class:`StructuralMassModel`: ``model.mass(m_p) -> (m_s, dm_s/dm_p)`` (arrays,
complex-step safe). Two implementations:

* :class:`StructuralRatio` (Eq 3.12, ε = m_s/(m_s + m_p)): m_s = ε/(1 − ε) m_p. The thesis's Vega
  and Taurus design studies (Sec 5.1.3 item 4, Sec 5.2.3 item 1) take ε of the reference vehicle.
* :class:`PowerLawMER`: a mass-estimating relation m_s = a m_p^b + c (kg). Example source
  (:data:`PUBLIC_SRM_INERT`): least-squares fit in log space of published motor inert masses
  (P80, Zefiro 23, Zefiro 9: German Wikipedia citing Avio / the ESA VV01 press kit; Orion 50,
  Orion 38: French Wikipedia citing the ATK catalogue): m_inert ≈ 0.360 m_p^0.860,
  scatter −13 … +14 %. It is a *motor* inert mass; a stage adds interstage, avionics etc.

Which ε reproduce the thesis's design tables (tests/test_design_sizing.py): Vega stage 1
ε1 = 8533/96243 (P80 stage, Table 4.5: m_s/(m_s + m_p)), stage 3 ε3 = 1433/12000 (Zefiro 9 stage),
and stage 2 ε2 = (2486 + 540)/26300: the 540 kg fairing counted as stage-2 structure but divided by
the stage mass *without* it. With these, m_k = m_p,k/(1 − ε_k) gives every stage mass of Tables 5.3,
5.4, 5.6–5.8 and 5.12 to the printed kilogram, m2 *including* the fairing (Table 5.12's bookkeeping
GLOM = m1 + m2 + m3 + 1265 kg (AVUM) + 1488 kg (payload); Table 5.8 lists m2 − 540 kg and the
fairing on its own line).

:class:`StageMassComp` (vectorized over stages, diagonal partials) and :class:`GlomComp`
(Σ designed stages + named fixed items: a ready-made upper stage such as AVUM loaded, a fairing
not already inside a stage, the payload).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
import openmdao.api as om

__all__ = ["StructuralMassModel", "StructuralRatio", "PowerLawMER", "PUBLIC_SRM_INERT", "public_srm_mer",
           "StageMassComp", "GlomComp", "VEGA_STRUCTURAL_RATIOS"]


@runtime_checkable
class StructuralMassModel(Protocol):
    """Structural mass of a stage from its propellant mass (kg), with the derivative."""

    def mass(self, propellant_mass):
        """Return ``(m_s, dm_s/dm_p)`` for an array (or scalar) of propellant masses in kg."""
        ...


@dataclass(frozen=True)
class StructuralRatio:
    """m_s = ε/(1 − ε) m_p (Eq 3.12), 0 < ε < 1."""

    epsilon: float

    def __post_init__(self):
        if not (0.0 < self.epsilon < 1.0):
            raise ValueError(f"structural ratio must lie in (0, 1), got {self.epsilon}")

    def mass(self, propellant_mass):
        k = self.epsilon / (1.0 - self.epsilon)
        mp = np.asarray(propellant_mass)
        return k * mp, np.full(np.shape(mp), k)


@dataclass(frozen=True)
class PowerLawMER:
    """m_s = a m_p^b + c (kg, m_p in kg), a > 0; ``source`` says where the constants come from."""

    a: float
    b: float
    c: float = 0.0
    source: str = ""

    def __post_init__(self):
        if not (self.a > 0.0 and np.isfinite(self.b)):
            raise ValueError(f"power-law MER needs a > 0 and finite b, got a={self.a}, b={self.b}")

    def mass(self, propellant_mass):
        mp = np.asarray(propellant_mass)
        p = self.a * mp ** self.b
        return p + self.c, self.b * p / mp

    @classmethod
    def fit(cls, propellant_mass, structural_mass, source: str = "") -> "PowerLawMER":
        """Least squares of ln m_s = ln a + b ln m_p (c = 0)."""
        b, ln_a = np.polyfit(np.log(np.asarray(propellant_mass, float)), np.log(np.asarray(structural_mass, float)), 1)
        return cls(float(np.exp(ln_a)), float(b), 0.0, source)


#: (motor, propellant kg, inert kg), published values (gross − propellant for the Orion motors).
#: Sources: German Wikipedia "P80 (Triebwerk)" / "Zefiro (Triebwerk)" citing
#: Avio and the ESA VV01 press kit; French Wikipedia "Orion (étage)" citing the ATK catalogue.
PUBLIC_SRM_INERT = (
    ("P80", 88365.0, 7408.0),
    ("Zefiro 23", 24000.0, 1935.0),
    ("Zefiro 9", 10500.0, 906.0),
    ("Orion 50", 3025.0, 3369.0 - 3025.0),
    ("Orion 38", 771.0, 892.0 - 771.0),
)


def public_srm_mer() -> PowerLawMER:
    """Power-law MER of solid-motor inert mass fitted to :data:`PUBLIC_SRM_INERT` (≈ 0.360 m_p^0.860)."""
    mp = [r[1] for r in PUBLIC_SRM_INERT]
    mi = [r[2] for r in PUBLIC_SRM_INERT]
    return PowerLawMER.fit(mp, mi, source="log-space fit to public SRM inert masses (public-data.md)")


#: ε of Vega's three solid stages that reproduce the thesis's design tables (see module docstring).
VEGA_STRUCTURAL_RATIOS = (8533.0 / 96243.0, (2486.0 + 540.0) / 26300.0, 1433.0 / 12000.0)


class StageMassComp(om.ExplicitComponent):
    """Structural and stage mass of ``len(models)`` designed stages, one model each.

    Option ``models``: list of :class:`StructuralMassModel` (stage 1 first); ``included_mass``
    (n,) kg of fixed items that a stage's m_s contains but that leave at their own event (Vega's
    540 kg fairing inside ε2, when the trajectory jettisons it apart from stage 2), default 0.
    Input ``propellant_mass`` (n,) kg. Outputs ``structural_mass`` (n,) kg, ``stage_mass``
    (n,) kg = m_p + m_s, ``separation_mass`` (n,) kg = m_s − included (what drops at the stage's
    separation). Partials diagonal.
    """

    def initialize(self):
        self.options.declare("models", types=(list, tuple), desc="one StructuralMassModel per stage")
        self.options.declare("included_mass", default=None, allow_none=True,
                             desc="(n,) kg inside m_s that leaves at its own event (default 0)")

    def setup(self):
        models = list(self.options["models"])
        if not models:
            raise ValueError(f"{self.pathname}: models needs at least one stage")
        for m in models:
            if not isinstance(m, StructuralMassModel):
                raise TypeError(f"{self.pathname}: {m!r} has no mass(m_p) method")
        n = len(models)
        ar = np.arange(n)
        self.add_input("propellant_mass", val=np.full(n, 1.0e4), units="kg", desc="propellant mass per stage")
        self.add_output("structural_mass", val=np.full(n, 1.0e3), units="kg", desc="structural mass per stage")
        self.add_output("stage_mass", val=np.full(n, 1.1e4), units="kg", desc="m_p + m_s per stage")
        self.add_output("separation_mass", val=np.full(n, 1.0e3), units="kg",
                        desc="m_s minus included items: the mass dropped at the stage's separation")
        inc = self.options["included_mass"]
        self._included = np.zeros(n) if inc is None else np.asarray(inc, dtype=float).reshape(-1)
        if self._included.shape != (n,) or np.any(self._included < 0):
            raise ValueError(f"{self.pathname}: included_mass needs {n} values >= 0 kg")
        self.declare_partials(["structural_mass", "stage_mass", "separation_mass"], "propellant_mass",
                              rows=ar, cols=ar)

    def _eval(self, mp):
        out = [m.mass(mp[i]) for i, m in enumerate(self.options["models"])]
        return np.array([o[0] for o in out]), np.array([o[1] for o in out])

    def compute(self, inputs, outputs):
        mp = inputs["propellant_mass"]
        ms, _ = self._eval(mp)
        outputs["structural_mass"] = ms
        outputs["stage_mass"] = mp + ms
        outputs["separation_mass"] = ms - self._included

    def compute_partials(self, inputs, partials):
        _, d = self._eval(inputs["propellant_mass"])
        partials["structural_mass", "propellant_mass"] = d
        partials["separation_mass", "propellant_mass"] = d
        partials["stage_mass", "propellant_mass"] = 1.0 + d


class GlomComp(om.ExplicitComponent):
    """GLOM = Σ designed stage masses + fixed items (thesis Table 5.12 bookkeeping).

    Options: ``num_stages`` n (designed stages); ``items`` names of fixed items (e.g.
    ``["avum", "payload"]``; a fairing that is not inside a stage's mass too).
    Inputs: ``stage_mass`` (n,) kg; ``mass_<item>`` kg each. Output ``glom`` kg. Partials constant 1.
    """

    def initialize(self):
        self.options.declare("num_stages", types=int, lower=1)
        self.options.declare("items", default=("payload",), types=(list, tuple),
                             desc="names of the fixed mass items (inputs mass_<name>, kg)")

    def setup(self):
        n = self.options["num_stages"]
        items = list(self.options["items"])
        if len(set(items)) != len(items):
            raise ValueError(f"{self.pathname}: duplicate item names {items}")
        self.add_input("stage_mass", val=np.full(n, 1.0e4), units="kg", desc="designed stage masses (m_p + m_s)")
        for it in items:
            self.add_input(f"mass_{it}", val=0.0, units="kg", desc=f"fixed mass item {it}")
        self.add_output("glom", val=1.0e5, units="kg", desc="gross lift-off mass")
        self.declare_partials("glom", "stage_mass", rows=np.zeros(n, int), cols=np.arange(n), val=1.0)
        for it in items:
            self.declare_partials("glom", f"mass_{it}", val=1.0)

    def compute(self, inputs, outputs):
        outputs["glom"] = np.sum(inputs["stage_mass"]) + sum(inputs[f"mass_{it}"][0] for it in self.options["items"])
