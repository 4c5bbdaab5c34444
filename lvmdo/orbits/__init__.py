"""Orbits: classical elements (:mod:`.elements`) and the OpenMDAO ``OrbitElementsComp``."""
from lvmdo.orbits.components import OrbitElementsComp  # noqa: F401
from lvmdo.orbits.elements import (  # noqa: F401
    OrbitalElements,
    apsides,
    apsis_altitudes,
    circular_velocity,
    elements_to_rv,
    flight_path_angle,
    orbital_period,
    perifocal_to_eci_matrix,
    rv_to_elements,
    semi_latus_rectum,
    specific_energy,
    time_since_periapsis,
    vis_viva_speed,
)
