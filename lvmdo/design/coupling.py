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

from lvmdo.mass.separation import SeparationMassComp
from lvmdo.mass.sizing_comp import GlomComp, StageMassComp
from lvmdo.propulsion.thrust_shape import PiecewiseLinearThrust
from lvmdo.propulsion.thrust_shape_comp import EqualBurnTimeComp, ThrustShapeComp
from lvmdo.trajectory.builder import mass_ref
from lvmdo.vehicle.design import DesignValues, fixed_items, glom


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
            design.connect(f"{d.name}.shape.propellant_mass", f"propellant.m_p_{i}")
        design.add_subsystem("mass", StageMassComp(models=[d.model for d in self.stages]))
        design.connect("propellant.m_p", "mass.propellant_mass")
        items = fixed_items(self.study, self.stages)
        design.add_subsystem("glom", GlomComp(num_stages=n, items=list(items)))
        design.connect("mass.stage_mass", "glom.stage_mass")
        for item, value in items.items():
            design.set_input_defaults(f"glom.mass_{item}", value, units="kg")

    def add_post(self, model, names, plan, objective: bool = True) -> None:
        """The design's connections and constraints into the trajectory and, if ``objective``,
        the objective min GLOM."""
        ref_m = mass_ref(plan)
        for d in self.stages:
            phase = names[d.phase]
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
        for g, group in enumerate(self.study.design.equal_burn_times):  # Sec 5.2.3 item 5
            name = f"equal_burn_times_{g}"
            model.add_subsystem(name, EqualBurnTimeComp(stages=list(group)))
            for st in group:
                model.connect(f"design.{st}.dv.burn_time", f"{name}.burn_time_{st}")
            model.add_constraint(f"{name}.burn_time_difference", equals=0.0, ref=10.0)
        seps = [(names[k], plan.phases[k].drop_mass - sum(
            self.by_name[s].structural_mass(self.values.m_p[s]) for s in dropped), dropped)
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
    """The flight plan with each designed phase's thrust replaced by the design's knots."""
    phases = list(plan.phases)
    for d in stages:
        k = np.asarray(values.knots[d.name], dtype=float)
        ph = phases[d.phase]
        phases[d.phase] = replace(ph, thrust_shape=PiecewiseLinearThrust(k, values.t_b[d.name]), isp=d.isp,
                                  duration=values.t_b[d.name])
    return replace(plan, phases=phases)
