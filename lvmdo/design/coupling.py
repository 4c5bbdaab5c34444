"""The coupled design problem (thesis Sec 5.2): design disciplines wired into the trajectory.

:class:`DesignCoupling` is the ``extension`` of :func:`lvmdo.trajectory.builder.build_trajectory_problem`.
It adds, before the trajectory, one group per designed stage::

    design.<stage>.dv      IVC: thrust_initial (N), slopes (N/s), burn_time (s)   ← design variables
    design.<stage>.shape   ThrustShapeComp: knots, propellant_mass, thrust_avg, margins (Sec 5.2.1)
    design.propellant      MuxComp: the stages' m_p as one vector
    design.mass            StageMassComp: structural_mass, stage_mass per stage (Eq 3.12 or an MER)
    design.glom            GlomComp: GLOM = Σ stage masses + fixed items (undesigned stages,
                           fairing, payload: Table 5.12's bookkeeping)

and connects them into the trajectory: the knots (two equal ones for a constant thrust) to the
burning phase's ``thrust_knots`` parameter, the burn time to that phase's duration (``input_duration``), the structural
masses to the separations (:class:`lvmdo.mass.separation.SeparationMassComp`: m_f − m_0,next =
dropped mass), the GLOM to the first phase's initial mass. The objective is min GLOM.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import openmdao.api as om

from lvmdo.design.physical import add_geometry, geometry_post, structural_sources
from lvmdo.mass.separation import SeparationMassComp
from lvmdo.mass.sizing import FixedStructure
from lvmdo.mass.sizing_comp import GlomComp, StageMassComp
from lvmdo.propulsion.motor_mass_comp import MotorMassComp
from lvmdo.propulsion.motor_stage_comp import MotorStageComp
from lvmdo.propulsion.thrust_shape import PiecewiseLinearThrust
from lvmdo.propulsion.thrust_shape_comp import EqualBurnTimeComp, ThrustShapeComp
from lvmdo.trajectory.builder import mass_ref
from lvmdo.vehicle.design import DesignValues, fixed_items, glom
from lvmdo.vehicle.motor_design import VARIABLES
from lvmdo.vehicle.physical import geometry_active


class DesignCoupling:
    """Builder extension of a coupled design (one per problem built)."""

    first_mass_free = True

    def __init__(self, study, stages, values: DesignValues):
        self.study = study
        self.stages = stages
        self.values = values
        self.by_phase = {d.phase: d for d in stages}
        self.by_name = {d.name: d for d in stages}
        self.drops = {}
        for d in stages:  # a stage dropped at the end of the last phase (or never) links nothing
            if d.drop_phase < len(study.phases) - 1:
                self.drops.setdefault(d.drop_phase, []).append(d.name)
        self.glom_guess = glom(study, stages, values)  # of the reference vehicle
        self.glom_ref = 10.0 ** math.floor(math.log10(max(self.glom_guess, 1.0)))

    # ---------------------------------------------------------------- builder hooks
    def adjust_plan(self, plan):
        """Each designed phase flies the design's piecewise-linear T_vac (two equal knots for a
        constant thrust), read by the ODE from the ``thrust_knots`` parameter."""
        return design_plan(plan, self.stages, self.values)

    def mass_bounds(self, plan):
        """Every phase's mass within (1 kg, 3 × the reference GLOM): the masses are designed."""
        hi = 3.0 * self.glom_guess
        return [(1.0, hi) for _ in plan.phases]

    def designed_drop(self, k: int) -> bool:
        return k in self.drops

    def configure_phase(self, k: int, phase) -> None:
        if k in self.by_phase:  # the burn lasts the designed burn time (an input)
            phase.set_time_options(fix_duration=False, input_duration=True, duration_bounds=(None, None),
                                   duration_ref=None)

    def add_pre(self, model) -> None:
        design = model.add_subsystem("design", om.Group())
        for d in self.stages:
            if d.motor is not None:
                self._add_motor(design, d)
                continue
            g = design.add_subsystem(d.name, om.Group())
            ivc = g.add_subsystem("dv", om.IndepVarComp())
            knots = np.asarray(self.values.knots[d.name], dtype=float)
            t_b = self.values.t_b[d.name]
            ivc.add_output("thrust_initial", val=float(knots[0]), units="N")
            if d.segments:  # the knots are evenly spaced: slope k = ΔT_k / (t_b / n)
                ivc.add_output("slopes", val=np.diff(knots) / (t_b / d.segments), units="N/s")
            ivc.add_output("burn_time", val=t_b, units="s")
            g.add_subsystem("shape", ThrustShapeComp(
                n_segments=d.segments, t_max_design=d.thrust_max,
                thrust_ratio=d.thrust_ratio_max if d.segments else None,
                slope_lower=-d.slope_bounds[0], slope_upper=d.slope_bounds[1]))
            g.connect("dv.thrust_initial", "shape.thrust_initial")
            g.connect("dv.burn_time", "shape.burn_time")
            if d.segments:
                g.connect("dv.slopes", "shape.slopes")
            g.set_input_defaults("shape.isp", d.isp, units="s")
        n = len(self.stages)
        mux = design.add_subsystem("propellant", om.MuxComp(vec_size=n))
        mux.add_var("m_p", shape=(1,), axis=0, units="kg")
        for i, d in enumerate(self.stages):
            src = "motor" if d.motor is not None else "shape"
            design.connect(f"{d.name}.{src}.propellant_mass", f"propellant.m_p_{i}")
        if geometry_active(self.study):  # motors -> geometry -> (drag bodies, structure)
            add_geometry(design, self.study, self.stages, self.values)
        sources = structural_sources(self.study, self.stages)
        by_geometry = self.study.design.mass == "geometry"
        models = [FixedStructure(0.0 if by_geometry else d.motor.other_mass) if d.motor is not None else d.model
                  for d in self.stages]
        design.add_subsystem("mass", StageMassComp(models=models, added=sorted(sources)))
        for i, (src, idx) in sources.items():
            design.connect(src, f"mass.added_structural_mass_{i}", src_indices=idx)
        design.connect("propellant.m_p", "mass.propellant_mass")
        items = fixed_items(self.study, self.stages)
        design.add_subsystem("glom", GlomComp(num_stages=n, items=list(items)))
        design.connect("mass.stage_mass", "glom.stage_mass")
        for item, value in items.items():
            design.set_input_defaults(f"glom.mass_{item}", value, units="kg")

    def _add_motor(self, design, d) -> None:
        """design.<stage>: dv (the motor's design variables) → motor (MotorStageComp: knots, burn
        time, Isp, m_p, margins) → motor_mass (MotorMassComp: case, insulation, nozzle)."""
        ms = d.motor
        geom = self.values.motor[d.name]
        g = design.add_subsystem(d.name, om.Group())
        ivc = g.add_subsystem("dv", om.IndepVarComp())
        for var, (units, _) in VARIABLES.items():
            ivc.add_output(var, val=geom[var], units=units)
            g.connect(f"dv.{var}", f"motor.{var}")
        g.add_subsystem("motor", MotorStageComp(kind=ms.kind, integers=dict(ms.integers), propellant=dict(ms.prop),
                                                segments=d.segments, eta_f=ms.eta_f))
        g.add_subsystem("motor_mass", MotorMassComp(material=ms.material, safety_factor=ms.safety_factor))
        for a, b in (("dv.meop", "meop"), ("motor.case_diameter", "diameter"), ("motor.case_length", "length"),
                     ("dv.throat_area", "throat_area"), ("dv.eps", "eps"), ("motor.propellant_mass", "propellant_mass"),
                     ("motor.burn_time", "burn_time")):
            g.connect(a, f"motor_mass.{b}")

    def _motor_post(self, model, d, phase) -> None:
        """A motor stage's connections into its phase, its design variables and constraints."""
        ms = d.motor
        src = f"design.{d.name}"
        for out, par in (("knots", "thrust_knots"), ("isp", "isp"), ("exit_area", "exit_area")):
            model.connect(f"{src}.motor.{out}", f"traj.{phase}.parameters:{par}")
        model.connect(f"{src}.motor.burn_time", f"traj.{phase}.t_duration")
        for var, (lo, hi) in ms.bounds.items():
            if hi > lo:
                model.add_design_var(f"{src}.dv.{var}", lower=lo, upper=hi, ref=hi)
        ref_t = 10.0 ** math.floor(math.log10(d.thrust_max))
        model.add_constraint(f"{src}.motor.knots", upper=d.thrust_max, ref=ref_t)
        model.add_constraint(f"{src}.motor.pc_margin", upper=0.0, ref=0.1)
        model.add_constraint(f"{src}.motor.mass_flux", upper=ms.mass_flux_max, ref=ms.mass_flux_max)
        model.add_constraint(f"{src}.motor.port_to_throat", lower=ms.port_to_throat_min, ref=ms.port_to_throat_min)
        model.add_constraint(f"{src}.motor.web_margin", lower=0.0 if ms.kind == "bates" else 1e-3, ref=0.1)
        if d.t_b_bounds is not None:
            model.add_constraint(f"{src}.motor.burn_time", lower=d.t_b_bounds[0], upper=d.t_b_bounds[1], ref=100.0)
        if d.m_p_bounds is not None:
            lo_m, hi_m = d.m_p_bounds
            model.add_constraint(f"{src}.motor.propellant_mass", lower=lo_m, upper=hi_m,
                                 ref=10.0 ** math.floor(math.log10(hi_m)))

    def add_post(self, model, names, plan, objective: bool = True) -> None:
        """The design's connections and constraints into the trajectory and, if ``objective``,
        the objective min GLOM."""
        ref_m = mass_ref(plan)
        for d in self.stages:
            phase = names[d.phase]
            if d.motor is not None:
                self._motor_post(model, d, phase)
                continue
            src = f"design.{d.name}"
            lo, hi = d.thrust_bounds
            ref_t = 10.0 ** math.floor(math.log10(hi))
            model.connect(f"{src}.shape.knots", f"traj.{phase}.parameters:thrust_knots")
            model.add_design_var(f"{src}.dv.thrust_initial", lower=lo, upper=hi, ref=ref_t)
            if d.segments:
                s_lo, s_hi = d.slope_bounds[0] * d.thrust_max, d.slope_bounds[1] * d.thrust_max
                model.add_design_var(f"{src}.dv.slopes", lower=s_lo, upper=s_hi, ref=ref_t / 10.0)
                model.add_constraint(f"{src}.shape.knots", lower=lo, upper=min(hi, d.thrust_max), ref=ref_t)
                if d.thrust_ratio_max is not None:
                    model.add_constraint(f"{src}.shape.tr_margin", upper=0.0, ref=ref_t)
            if d.m_p_bounds is not None:  # a loading limit (equal bounds: a fixed loading)
                lo_m, hi_m = d.m_p_bounds
                ref_m_p = 10.0 ** math.floor(math.log10(hi_m))
                if lo_m == hi_m:
                    model.add_constraint(f"{src}.shape.propellant_mass", equals=lo_m, ref=ref_m_p)
                else:
                    model.add_constraint(f"{src}.shape.propellant_mass", lower=lo_m, upper=hi_m, ref=ref_m_p)
            model.connect(f"{src}.dv.burn_time", f"traj.{phase}.t_duration")
            if d.free_burn_time:
                model.add_design_var(f"{src}.dv.burn_time", lower=d.t_b_bounds[0], upper=d.t_b_bounds[1], ref=100.0)
        if geometry_active(self.study):
            geometry_post(model, self.study, self.values)
        for g, group in enumerate(self.study.design.equal_burn_times):  # Sec 5.2.3 item 5
            name = f"equal_burn_times_{g}"
            model.add_subsystem(name, EqualBurnTimeComp(stages=list(group)))
            for st in group:
                model.connect(f"design.{st}.dv.burn_time", f"{name}.burn_time_{st}")
            model.add_constraint(f"{name}.burn_time_difference", equals=0.0, ref=10.0)
        seps = [(names[k], plan.phases[k].drop_mass - sum(
            self.values.structural_mass(self.by_name[s]) for s in dropped), dropped)
            for k, dropped in sorted(self.drops.items())]
        model.add_subsystem("separation", SeparationMassComp(separations=seps, stages=[d.name for d in self.stages]))
        for k, dropped in sorted(self.drops.items()):
            model.connect(f"traj.{names[k]}.timeseries.m", f"separation.m_final:{names[k]}", src_indices=[-1])
            model.connect(f"traj.{names[k + 1]}.timeseries.m", f"separation.m_initial:{names[k]}", src_indices=[0])
            model.add_constraint(f"separation.c:{names[k]}", equals=0.0, ref=ref_m)
        for i, d in enumerate(self.stages):
            model.connect("design.mass.structural_mass", f"separation.m_s:{d.name}", src_indices=[i])
        model.connect(f"traj.{names[0]}.timeseries.m", "separation.m_liftoff", src_indices=[0])
        model.connect("design.glom.glom", "separation.glom")
        model.add_constraint("separation.liftoff", equals=0.0, ref=ref_m)
        if objective:
            model.add_objective("design.glom.glom", ref=self.glom_ref)


def design_plan(plan, stages, values: DesignValues):
    """The flight plan with each designed phase's thrust replaced by the design's knots, and each
    phase with drag from geometry given its body."""
    phases = list(plan.phases)
    for d in stages:
        k = np.asarray(values.knots[d.name], dtype=float)
        ph = phases[d.phase]
        phases[d.phase] = replace(ph, thrust_shape=PiecewiseLinearThrust(k, values.t_b[d.name]),
                                  isp=values.isp.get(d.name, d.isp), duration=values.t_b[d.name],
                                  exit_area=values.exit_area.get(d.name, ph.exit_area))
    for k, (_, body) in values.bodies.items():  # drag from the designed vehicle's geometry
        phases[k] = replace(phases[k], body=body)
    return replace(plan, phases=phases)
