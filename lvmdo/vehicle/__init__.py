"""Vehicle bookkeeping: per-phase propulsion and the mass sequence of a multiphase flight."""
from lvmdo.vehicle.sequence import FlightPlan, PhasePlan, flight_plan

__all__ = ["PhasePlan", "FlightPlan", "flight_plan"]
