"""Aerodynamic models for the ascent ODE: drag, C_D(M) tables, the zero-lift build-up from
geometry (numpy) and their components. The names are lazy (lvmdo._lazy): the build-up loads
without OpenMDAO (``lvmdo check`` reads a designed body's layout)."""
from lvmdo._lazy import lazy_exports

__all__ = ["BodyGeometry", "DragBuildupComp", "Section", "zero_lift_drag", "DragComp", "DynamicPressureComp",
           "FlightConditionsComp"]
__getattr__, __dir__ = lazy_exports(__name__, {
    "BodyGeometry": "lvmdo.aero.buildup", "Section": "lvmdo.aero.buildup", "zero_lift_drag": "lvmdo.aero.buildup",
    "DragBuildupComp": "lvmdo.aero.buildup_comp", "DragComp": "lvmdo.aero.drag",
    "DynamicPressureComp": "lvmdo.aero.dynamic_pressure", "FlightConditionsComp": "lvmdo.aero.flight_conditions"})
