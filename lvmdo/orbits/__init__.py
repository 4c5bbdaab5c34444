"""Orbits: classical elements (:mod:`.elements`) and the OpenMDAO OrbitElementsComp."""
