"""The design disciplines of one vehicle wired together: thrust shape → stage mass → GLOM.

:class:`VehicleDesignGroup` holds, per designed stage ``<name>``, a
:class:`~lvmdo.propulsion.thrust_shape_comp.ThrustShapeComp` ``thrust_<name>``; one vectorized
:class:`~lvmdo.mass.sizing_comp.StageMassComp` ``mass``; a :class:`~lvmdo.mass.sizing_comp.GlomComp`
``glom``; and, if asked, an :class:`~lvmdo.propulsion.thrust_shape_comp.EqualBurnTimeComp` ``equal_burn_time``.
Each stage's propellant mass feeds ``mass.propellant_mass[k]`` through an ``om.MuxComp`` ``mux``;
``mass.stage_mass`` feeds ``glom``.

Promoted inputs (the design variables and fixed data): ``<name>_thrust_initial`` (N),
``<name>_slopes`` ((n,) N/s, shaped stages only), ``<name>_burn_time`` (s), ``<name>_isp`` (s,
default from the spec), ``mass_<item>`` (kg, default from ``items``). Promoted outputs: ``glom``
(kg), ``stage_mass`` / ``structural_mass`` / ``separation_mass`` ((N,) kg),
``burn_time_difference`` (s, with ``equal_burn_time``). Everything else stays under
``thrust_<name>.`` (``knots``, ``impulse``, ``propellant_mass``, ``thrust_avg``, ``tr_margin``,
``slope_margin_lo/hi``, KS max/min).
"""
from __future__ import annotations

from dataclasses import dataclass

import openmdao.api as om

from lvmdo.mass.sizing import StructuralMassModel
from lvmdo.mass.sizing_comp import GlomComp, StageMassComp
from lvmdo.propulsion.thrust_shape_comp import SLOPE_LOWER, SLOPE_UPPER, EqualBurnTimeComp, ThrustShapeComp

__all__ = ["DesignedStage", "VehicleDesignGroup"]


@dataclass(frozen=True)
class DesignedStage:
    """One designed solid stage (Sec 5.2.1): technology and thrust-shape limits."""

    name: str
    isp: float  # s, vacuum
    structure: StructuralMassModel
    n_segments: int = 0  # 0: constant thrust
    t_max_design: float | None = None  # N, Eqs 5.5 / 5.8
    thrust_ratio: float | None = None  # TR, Eqs 5.3 / 5.6 / 5.9
    slope_lower: float = SLOPE_LOWER  # 1/s, Eq 5.7
    slope_upper: float = SLOPE_UPPER  # 1/s, Eq 5.7
    included_mass: float = 0.0  # kg inside m_s that leaves at its own event (e.g. a fairing)


class VehicleDesignGroup(om.Group):
    """Thrust shapes, stage masses and GLOM of the designed stages (see module docstring).

    Options: ``stages`` (list of :class:`DesignedStage`, stage 1 first); ``items`` (dict name → kg of
    fixed items, e.g. ``{"avum": 1265.0, "payload": 1488.0}``); ``equal_burn_time`` (stage names
    with one common burn time, or None).
    """

    def initialize(self):
        self.options.declare("stages", types=(list, tuple))
        self.options.declare("items", default=None, types=dict, allow_none=True)
        self.options.declare("equal_burn_time", default=None, types=(list, tuple), allow_none=True)

    def setup(self):
        stages = list(self.options["stages"])
        names = [s.name for s in stages]
        if not stages or len(set(names)) != len(names):
            raise ValueError(f"{self.pathname}: stages need distinct names, got {names}")
        items = dict(self.options["items"] or {})
        for k, st in enumerate(stages):
            ins = [("thrust_initial", f"{st.name}_thrust_initial"), ("burn_time", f"{st.name}_burn_time"),
                   ("isp", f"{st.name}_isp")]
            if st.n_segments >= 1:
                ins.append(("slopes", f"{st.name}_slopes"))
            self.add_subsystem(f"thrust_{st.name}", ThrustShapeComp(
                n_segments=st.n_segments, t_max_design=st.t_max_design, thrust_ratio=st.thrust_ratio,
                slope_lower=st.slope_lower, slope_upper=st.slope_upper), promotes_inputs=ins)
            self.set_input_defaults(f"{st.name}_isp", val=st.isp, units="s")
        mux = self.add_subsystem("mux", om.MuxComp(vec_size=len(stages)))
        mux.add_var("propellant_mass", shape=(1,), axis=0, units="kg")
        self.add_subsystem("mass", StageMassComp(models=[s.structure for s in stages],
                                                 included_mass=[s.included_mass for s in stages]),
                           promotes_outputs=["stage_mass", "structural_mass", "separation_mass"])
        self.add_subsystem("glom", GlomComp(num_stages=len(stages), items=list(items)),
                           promotes_inputs=["stage_mass"] + [f"mass_{it}" for it in items], promotes_outputs=["glom"])
        for it, val in items.items():
            self.set_input_defaults(f"mass_{it}", val=val, units="kg")
        for k, st in enumerate(stages):
            self.connect(f"thrust_{st.name}.propellant_mass", f"mux.propellant_mass_{k}")
        self.connect("mux.propellant_mass", "mass.propellant_mass")
        eq = self.options["equal_burn_time"]
        if eq:
            unknown = [n for n in eq if n not in names]
            if unknown:
                raise ValueError(f"{self.pathname}: equal_burn_time names {unknown} are not designed stages {names}")
            self.add_subsystem("equal_burn_time", EqualBurnTimeComp(stages=list(eq)),
                               promotes_inputs=[(f"burn_time_{n}", f"{n}_burn_time") for n in eq],
                               promotes_outputs=["burn_time_difference"])
