"""The vehicle's geometry, drag bodies and structure in the coupled design (issue 22 item 4):
``[design] aero = "geometry"`` and ``mass = "geometry"``.

:func:`add_geometry` adds ``design.geometry`` after the motors (the N2 shows motors → geometry →
mass and geometry → trajectory)::

    fixed       IVC: upper-module diameter and engine protrusion, fairing dimensions
    stages      MuxComp: each motor's case diameter and length, exit area, ε, MEOP, average
                thrust, propellant and inert mass as vectors over the stages (bottom first)
    nozzle      NozzleProtrusionComp: exit diameter and the nozzle's protrusion past the aft dome
    above       MuxComp: the diameter and nozzle protrusion of what sits on each stage
    interstage  InterstageComp: the interstage above each stage (length, area, mass)
    aft_skirt   AftSkirtComp: the first stage's aft skirt
    body        StackBodyComp: every phase's drag body (→ traj.<phase>.parameters:body_geometry),
                the stage lengths (≤ stage_length_max), the vehicle length
    structure   StageStructureComp: skirts, TVC, wiring, dry mass and ε per stage
                (→ design.mass.added_structural_mass_k with mass = "geometry")

Values are the reference vehicle's (:func:`lvmdo.vehicle.physical.stack_values`, the same
relations in numpy).
"""
from __future__ import annotations

import openmdao.api as om

from lvmdo.geometry.body import NozzleProtrusionComp, StackBodyComp, StageStructureComp
from lvmdo.geometry.components import AftSkirtComp, InterstageComp
from lvmdo.vehicle.physical import stack_layout

#: the per-stage quantities gathered by ``design.geometry.stages``: name -> (units, source in design.<stage>)
STAGE_SOURCES = {"diameter": ("m", "motor.case_diameter"), "case_length": ("m", "motor.case_length"),
                 "exit_area": ("m**2", "motor.exit_area"), "eps": (None, "dv.eps"), "meop": ("Pa", "dv.meop"),
                 "thrust_avg": ("N", "motor.thrust_avg"), "propellant_mass": ("kg", "motor.propellant_mass"),
                 "inert_mass": ("kg", "motor_mass.inert_mass")}


#: a nozzle's exit diameter at most this fraction of its stage's diameter (it sits inside the aft
#: skirt or the interstage below; Vega: P80 1.87 / 3.0 = 0.62, Zefiro 23 1.47 / 1.9 = 0.77, Zefiro 9
#: 1.23 / 1.9 = 0.65, lvmdo/propulsion/data/public_motors.toml)
EXIT_FRACTION_MAX = 0.9


def add_geometry(design, study, stages, values) -> None:
    """``design.geometry`` (module docstring) in the design group ``design``."""
    g = study.design.geometry
    sv = values.geometry
    n = len(stages)
    geo = design.add_subsystem("geometry", om.Group())
    fixed = geo.add_subsystem("fixed", om.IndepVarComp())
    fixed.add_output("top_diameter", val=g.top_diameter, units="m")
    fixed.add_output("top_protrusion", val=g.top_protrusion, units="m")
    for name in ("fairing_diameter", "fairing_cylinder_length", "fairing_nose_length"):
        fixed.add_output(name, val=sv[name], units="m")
    mux = geo.add_subsystem("stages", om.MuxComp(vec_size=n))
    for var, (units, src) in STAGE_SOURCES.items():
        mux.add_var(var, shape=(1,), axis=0, units=units)
        for i, d in enumerate(stages):
            design.connect(f"{d.name}.{src}", f"geometry.stages.{var}_{i}")
    geo.add_subsystem("nozzle", NozzleProtrusionComp(vec_size=n))
    geo.connect("stages.exit_area", "nozzle.exit_area")
    geo.connect("stages.eps", "nozzle.eps")
    geo.connect("stages.diameter", "nozzle.diameter")
    above = geo.add_subsystem("above", om.MuxComp(vec_size=n))
    above.add_var("d_up", shape=(1,), axis=0, units="m")
    above.add_var("p_up", shape=(1,), axis=0, units="m")
    for i in range(n - 1):
        geo.connect("stages.diameter", f"above.d_up_{i}", src_indices=[i + 1])
        geo.connect("nozzle.protrusion", f"above.p_up_{i}", src_indices=[i + 1])
    geo.connect("fixed.top_diameter", f"above.d_up_{n - 1}")
    geo.connect("fixed.top_protrusion", f"above.p_up_{n - 1}")
    geo.add_subsystem("interstage", InterstageComp(vec_size=n, material=g.interstage_material))
    geo.connect("stages.diameter", "interstage.d_lo")
    geo.connect("above.d_up", "interstage.d_up")
    geo.connect("above.p_up", "interstage.protrusion_up")
    geo.add_subsystem("aft_skirt", AftSkirtComp(material=g.interstage_material))
    geo.connect("stages.diameter", "aft_skirt.diameter", src_indices=[0])
    geo.connect("nozzle.protrusion", "aft_skirt.protrusion", src_indices=[0])
    bodies = {study.phases[k].name: bottom for k, (bottom, _) in values.bodies.items()}
    geo.add_subsystem("body", StackBodyComp(layout=stack_layout(study, n), bodies=bodies, reference=sv["x"]))
    geo.connect("stages.diameter", "body.diameter")
    geo.connect("stages.case_length", "body.case_length")
    geo.connect("nozzle.protrusion", "body.protrusion")
    geo.connect("interstage.length", "body.interstage_length")
    for name in ("fairing_diameter", "fairing_cylinder_length", "fairing_nose_length"):
        geo.connect(f"fixed.{name}", f"body.{name}")
    geo.add_subsystem("structure", StageStructureComp(vec_size=n))
    for a, b in (("stages.inert_mass", "inert_mass"), ("stages.propellant_mass", "propellant_mass"),
                 ("interstage.mass", "interstage_mass"), ("aft_skirt.mass", "aft_skirt_mass"),
                 ("stages.thrust_avg", "thrust"), ("stages.meop", "chamber_pressure"),
                 ("body.stage_length", "stage_length")):
        geo.connect(a, f"structure.{b}")


def geometry_post(model, study, values) -> None:
    """The drag bodies into their phases and the stage-length limit."""
    for k in values.bodies:
        phase = study.phases[k].name
        model.connect(f"design.geometry.body.body_{phase}", f"traj.{phase}.parameters:body_geometry")
    g = study.design.geometry
    model.add_constraint("design.geometry.body.stage_length", upper=g.stage_length_max, ref=10.0)
    model.add_constraint("design.geometry.nozzle.exit_fraction", upper=EXIT_FRACTION_MAX)


def structural_sources(study, stages) -> dict:
    """stage index → the output of its added structural mass (the motor's inert mass alone, or
    with mass = "geometry" its whole dry mass from the geometry) and its src_indices."""
    if study.design.mass == "geometry":
        return {i: ("geometry.structure.dry_mass", [i]) for i in range(len(stages))}
    return {i: (f"{d.name}.motor_mass.inert_mass", None) for i, d in enumerate(stages) if d.motor is not None}


__all__ = ["add_geometry", "geometry_post", "structural_sources", "STAGE_SOURCES"]
