"""Aerodynamic models for the ascent ODE."""
from lvmdo.aero.drag import DragComp
from lvmdo.aero.dynamic_pressure import DynamicPressureComp
from lvmdo.aero.flight_conditions import FlightConditionsComp

__all__ = ['DragComp', 'DynamicPressureComp', 'FlightConditionsComp']
