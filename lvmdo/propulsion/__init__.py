"""Propulsion models for the ascent ODE."""
from lvmdo.propulsion.thrust import PropulsionComp

__all__ = ['PropulsionComp']
