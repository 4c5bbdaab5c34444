"""Small factories that build one Dymos phase: a burn or a coast (thesis Sec 4.1.3–4.1.4).

States r, v (ECI, 3 each) and m; the thrust direction u is a unit-vector control with the
path constraint |u| = 1 (Eq 4.36). A unit vector (rather than two steering angles) keeps the
problem free of angle wrap-around and singular points; a prototype with angles converged to a
worse local optimum (7316 kg instead of 7529.7 kg on Delta III).
"""
from __future__ import annotations

from dataclasses import dataclass

import dymos as dm
import numpy as np

from lvmdo.constants import R_EQUATOR
from lvmdo.ode.ascent_ode import AscentODE

#: State scaling (ref = defect_ref): a unit of r is an Earth radius, of v a km/s.
R_REF = R_EQUATOR
V_REF = 1.0e3


@dataclass(frozen=True)
class PhaseSettings:
    """What a factory needs besides the flight plan: models, mesh, scaling, bounds."""

    segments: int
    order: int
    atmosphere: str
    gravity: str
    aero: bool
    rho0: float
    scale_height: float
    thrust_model: str
    earth_radius: float
    mass_ref: float
    cd: float
    s_ref: float


def _transcription(settings: PhaseSettings):
    return dm.Radau(num_segments=settings.segments, order=settings.order, compressed=True)


def _ode_kwargs(settings: PhaseSettings, aero: bool) -> dict:
    return dict(
        atmosphere=settings.atmosphere,
        gravity=settings.gravity,
        aero=aero,
        thrust_model=settings.thrust_model,
        earth_radius=settings.earth_radius,
        exp_rho0=settings.rho0,
        exp_scale_height=settings.scale_height,
    )


def _add_states(phase, first: bool, settings: PhaseSettings, m_bounds):
    bound_r, bound_v = 2.0 * R_EQUATOR, 10.0e3  # Eqs 4.75–4.76 (v bound widened for GTO/escape by caller if needed)
    phase.add_state("r", shape=(3,), units="m", rate_source="v", fix_initial=first,
                    lower=-bound_r, upper=bound_r, ref=R_REF, defect_ref=R_REF)
    phase.add_state("v", shape=(3,), units="m/s", rate_source="v_dot", fix_initial=first,
                    lower=-bound_v, upper=bound_v, ref=V_REF, defect_ref=V_REF)
    lo, hi = m_bounds
    phase.add_state("m", units="kg", rate_source="m_dot", fix_initial=first,
                    lower=lo, upper=hi, ref=settings.mass_ref, defect_ref=settings.mass_ref)


def _add_vehicle_parameters(phase, plan, settings: PhaseSettings, aero: bool):
    phase.add_parameter("thrust_vac", val=plan.thrust_vac, units="N", opt=False, static_target=False)
    phase.add_parameter("isp", val=plan.isp, units="s", opt=False, static_target=False)
    phase.add_parameter("exit_area", val=plan.exit_area, units="m**2", opt=False, static_target=False)
    if aero:
        phase.add_parameter("cd", val=settings.cd, units=None, opt=False, static_target=False)
        phase.add_parameter("s_ref", val=settings.s_ref, units="m**2", opt=False, static_target=False)


def _set_time(phase, plan, first: bool):
    refs = {} if first else {"initial_ref": 100.0}
    if plan.duration is not None:
        phase.set_time_options(fix_initial=first, fix_duration=True, units="s", **refs)
    else:
        lo, hi = plan.duration_bounds
        phase.set_time_options(fix_initial=first, duration_bounds=(max(lo, 1e-3), hi), units="s",
                               duration_ref=100.0, **refs)


def burn_phase(plan, settings: PhaseSettings, first: bool, aero: bool, m_bounds) -> dm.Phase:
    """A powered phase: constant thrust and mass flow, steering u optimized."""
    phase = dm.Phase(ode_class=AscentODE, ode_init_kwargs=_ode_kwargs(settings, aero),
                     transcription=_transcription(settings))
    _set_time(phase, plan, first)
    _add_states(phase, first, settings, m_bounds)
    phase.add_control("u", shape=(3,), units=None, opt=True, lower=-1.0, upper=1.0,
                      continuity=True, rate_continuity=False)
    phase.add_path_constraint("u_norm", equals=1.0)
    _add_vehicle_parameters(phase, plan, settings, aero)
    _add_timeseries(phase, aero)
    return phase


def coast_phase(plan, settings: PhaseSettings, first: bool, aero: bool, m_bounds) -> dm.Phase:
    """An unpowered phase: no thrust, u is a fixed (irrelevant) parameter."""
    phase = dm.Phase(ode_class=AscentODE, ode_init_kwargs=_ode_kwargs(settings, aero),
                     transcription=_transcription(settings))
    _set_time(phase, plan, first)
    _add_states(phase, first, settings, m_bounds)
    phase.add_parameter("u", val=np.array([1.0, 0.0, 0.0]), units=None, opt=False, static_target=False)
    _add_vehicle_parameters(phase, plan, settings, aero)
    _add_timeseries(phase, aero)
    return phase


def _add_timeseries(phase, aero: bool):
    for name in ("h", "v_rel_mag", "mach", "q", "heat_flux", "axial_accel", "alpha", "q_alpha", "thrust", "rho"):
        phase.add_timeseries_output(name)


def make_phase(plan, settings: PhaseSettings, first: bool, aero: bool, m_bounds) -> dm.Phase:
    factory = coast_phase if plan.is_coast else burn_phase
    return factory(plan, settings, first, aero, m_bounds)
