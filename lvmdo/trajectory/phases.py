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
from lvmdo.numerics import POLYGON_SIDES
from lvmdo.ode.ascent_ode import AscentODE
from lvmdo.ode.path_terms import AlphaPolygonComp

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
    cd_table: object = None
    atmosphere_table: object = None
    #: the first phase's initial mass is an input (connected from payload + vehicle mass)
    mass_input_initial: bool = False
    #: PathConstraintSpec of the phase (None: none)
    constraints: object = None
    #: the altitude the atmosphere sees: 'spherical' (|r| - earth_radius) or 'geodetic' (WGS-84)
    altitude: str = "spherical"
    #: [environment] density_scale, wind_speed (m/s) and the azimuth it blows toward (rad)
    density_scale: float = 1.0
    wind_speed: float = 0.0
    wind_toward: float = 0.0


def segment_ends(plan, segments: int):
    """Normalised segment ends of a thrust-table phase of fixed duration, or of a
    piecewise-linear thrust phase, with a segment boundary at every knot inside the phase, then
    the longest segments halved until ``segments``.

    The table is a cubic between knots (PCHIP), so each segment's Radau quadrature of T_vac and
    ṁ is exact; with uniform segments the 0.5 s ignition rise alone cost ~1 % of the P80 impulse
    (the first node's zero thrust weighs a whole segment) and left ~1.1 t of unburnt propellant
    on board at AVUM ignition in the Vega LETO study. The piecewise-linear thrust (thesis
    Sec 5.2.1) has its knots at fixed fractions k/n of the phase, whatever its duration.
    """
    shape = getattr(plan, "thrust_shape", None)
    if shape is not None:
        T = 1.0
        ends = list(np.arange(shape.segments + 1) / shape.segments)
    elif plan.table is None or plan.duration is None:
        return None
    else:
        T = plan.duration
        ends = [0.0] + [float(t) for t in plan.table.t if 1e-6 < t < T - 1e-6] + [T]
    while len(ends) - 1 < segments:
        k = int(np.argmax(np.diff(ends)))
        ends.insert(k + 1, 0.5 * (ends[k] + ends[k + 1]))
    return 2.0 * np.asarray(ends) / T - 1.0


def _transcription(settings: PhaseSettings, plan=None):
    ends = segment_ends(plan, settings.segments) if plan is not None else None
    if ends is not None:
        return dm.Radau(num_segments=len(ends) - 1, segment_ends=ends, order=settings.order, compressed=True)
    return dm.Radau(num_segments=settings.segments, order=settings.order, compressed=True)


def unique_path_nodes(transcription) -> np.ndarray:
    """Node indices of a Radau phase without the duplicated segment boundaries.

    In Radau the control inputs are the collocation nodes; the control at a segment's end node
    is its polynomial's extrapolation, tied to the next segment's first value by the control
    continuity constraint. A path constraint g(x, u) at both nodes of an interior boundary is
    then linearly dependent on that continuity constraint (∇g_end − ∇g_start = ∇_u g · the
    continuity rows), so LICQ fails; on Vega LETO the |u| = 1 multipliers grew to ~6e4 and
    IPOPT's dual infeasibility stalled. The end node of every segment but the last is dropped
    (the same state and, by continuity, the same control as the next segment's first node).
    """
    transcription.init_grid()
    grid = transcription.grid_data
    ends = grid.subset_node_indices["segment_ends"]
    drop = ends[1:-1:2]  # end nodes of segments 0 .. K-2
    return np.setdiff1d(np.arange(grid.num_nodes), drop)


def add_unique_path_constraint(phase, name: str, width: int = 1, **bounds):
    """A path constraint on ODE output ``name`` (``width`` values per node) at
    :func:`unique_path_nodes`."""
    idx = node_value_indices(unique_path_nodes(phase.options["transcription"]), width)
    phase.add_timeseries_output(name)
    phase.add_constraint(f"timeseries.{name}", indices=idx, flat_indices=True, **bounds)


def node_value_indices(nodes, width: int) -> np.ndarray:
    """Flat indices of ``width`` values at each of ``nodes`` in a (num_nodes, width) output."""
    return (width * np.asarray(nodes)[:, None] + np.arange(width)[None, :]).ravel()


#: path-constraint scaling (ref) of each constrained ODE output, SI units
_PATH_REFS = {"alpha": 0.1, "q_alpha": 1.0e3, "q": 1.0e4, "axial_accel": 10.0, "heat_flux": 1.0e3}
_POLYGON = {"alpha": "alpha_proj", "q_alpha": "q_alpha_proj"}
_PATH_FIELDS = {"alpha_max": "alpha", "q_alpha_max": "q_alpha", "q_max": "q",
                "axial_accel_max": "axial_accel", "heat_flux_max": "heat_flux"}


def _ode_kwargs(settings: PhaseSettings, aero: bool, plan=None) -> dict:
    extra = {}
    if plan is not None and plan.table is not None:
        extra.update(thrust_table=plan.table, thrust_units=plan.table_units)
    if plan is not None and getattr(plan, "thrust_shape", None) is not None:
        extra["thrust_knots"] = plan.thrust_shape.segments
    if plan is not None and getattr(plan, "body", None) is not None and aero:
        extra.update(body=plan.body, jet_on=not plan.is_coast)
    elif settings.cd_table is not None:
        extra["cd_table"] = settings.cd_table
    if settings.atmosphere_table is not None:
        extra["atmosphere_table"] = settings.atmosphere_table
    return dict(
        **extra,
        atmosphere=settings.atmosphere,
        gravity=settings.gravity,
        aero=aero,
        thrust_model=settings.thrust_model,
        earth_radius=settings.earth_radius,
        altitude=settings.altitude,
        exp_rho0=settings.rho0,
        exp_scale_height=settings.scale_height,
        density_scale=settings.density_scale,
        wind_speed=settings.wind_speed,
        wind_toward=settings.wind_toward,
        alpha_limits=_has_alpha_limits(settings.constraints, coast=plan is not None and plan.is_coast),
        extra_outputs=False,
    )


def _has_alpha_limits(spec, coast: bool) -> bool:
    """Whether the phase constrains α or q α (its ODE then computes the polygon terms)."""
    return (not coast and spec is not None
            and any(getattr(spec, f) is not None for f, out in _PATH_FIELDS.items() if out in _POLYGON))


def _add_states(phase, first: bool, settings: PhaseSettings, m_bounds):
    bound_r, bound_v = 2.0 * R_EQUATOR, 10.0e3  # Eqs 4.75–4.76 (v bound widened for GTO/escape by caller if needed)
    phase.add_state("r", shape=(3,), units="m", rate_source="v", fix_initial=first,
                    lower=-bound_r, upper=bound_r, ref=R_REF, defect_ref=R_REF)
    phase.add_state("v", shape=(3,), units="m/s", rate_source="v_dot", fix_initial=first,
                    lower=-bound_v, upper=bound_v, ref=V_REF, defect_ref=V_REF)
    lo, hi = m_bounds
    fix_m = first and not settings.mass_input_initial  # free lift-off mass: constrained by the builder
    phase.add_state("m", units="kg", rate_source="m_dot", fix_initial=fix_m,
                    lower=lo, upper=hi, ref=settings.mass_ref, defect_ref=settings.mass_ref)


def _add_vehicle_parameters(phase, plan, settings: PhaseSettings, aero: bool):
    shape = getattr(plan, "thrust_shape", None)
    if shape is not None:  # designed solid stage: T_vac knots (Sec 5.2.1), a design input of the phase
        phase.add_parameter("thrust_knots", val=shape.knots, shape=(shape.segments + 1,), units="N",
                            opt=False, static_target=True)
    elif plan.table is None:
        phase.add_parameter("thrust_vac", val=plan.thrust_vac, units="N", opt=False, static_target=False)
    phase.add_parameter("isp", val=plan.isp, units="s", opt=False, static_target=False)
    phase.add_parameter("exit_area", val=plan.exit_area, units="m**2", opt=False, static_target=False)
    body = getattr(plan, "body", None)
    if aero and body is not None:  # drag from geometry: the designed body (section lengths, diameters)
        phase.add_parameter("body_geometry", val=np.asarray(body.values()[:-1]), shape=(len(body.values()) - 1,),
                            units="m", opt=False, static_target=True)
        return
    if aero and settings.cd_table is None:
        phase.add_parameter("cd", val=settings.cd, units=None, opt=False, static_target=False)
    if aero:
        phase.add_parameter("s_ref", val=settings.s_ref, units="m**2", opt=False, static_target=False)


def _set_time(phase, plan, first: bool):
    refs = {} if first else {"initial_ref": 100.0}
    if plan.table is not None:  # thrust table read at the time since ignition (= phase start)
        refs["time_phase_targets"] = ["t_phase"]
    if getattr(plan, "thrust_shape", None) is not None:  # knots at t_phase / t_duration = k/n
        refs.update(time_phase_targets=["t_phase"], t_duration_targets=["t_duration"])
    if plan.duration is not None:
        phase.set_time_options(fix_initial=first, fix_duration=True, units="s", **refs)
    else:
        lo, hi = plan.duration_bounds
        phase.set_time_options(fix_initial=first, duration_bounds=(max(lo, 1e-3), hi), units="s",
                               duration_ref=100.0, **refs)


def burn_phase(plan, settings: PhaseSettings, first: bool, aero: bool, m_bounds) -> dm.Phase:
    """A powered phase: constant thrust and mass flow, steering u optimized."""
    phase = dm.Phase(ode_class=AscentODE, ode_init_kwargs=_ode_kwargs(settings, aero, plan),
                     transcription=_transcription(settings, plan))
    _set_time(phase, plan, first)
    _add_states(phase, first, settings, m_bounds)
    phase.add_control("u", shape=(3,), units=None, opt=True, lower=-1.0, upper=1.0,
                      continuity=True, rate_continuity=False)
    add_unique_path_constraint(phase, "u_norm", equals=1.0)
    _add_vehicle_parameters(phase, plan, settings, aero)
    _add_timeseries(phase, aero)
    _add_path_constraints(phase, settings.constraints, coast=False)
    return phase


def _add_path_constraints(phase, spec, coast: bool):
    """|alpha|, |q alpha|, q, axial acceleration, heat flux ≤ their maxima (Eqs 4.80–4.83).

    The angle of attack is the total angle (≥ 0), so |x| ≤ max is an upper bound; in a coast the
    thrust direction is not a control and alpha / q alpha are not constrained.
    """
    if spec is None:
        return
    for field_name, output in _PATH_FIELDS.items():
        limit = getattr(spec, field_name)
        if limit is None or (coast and output in ("alpha", "q_alpha")):
            continue
        if output in _POLYGON:  # inscribed polygons, linear in u (lvmdo.ode.path_terms)
            name = _POLYGON[output]
            b = AlphaPolygonComp.bound(np.sin(limit) if output == "alpha" else limit)
            add_unique_path_constraint(phase, name, width=POLYGON_SIDES // 2, lower=-b, upper=b,
                                       ref=_PATH_REFS[output])
        else:
            add_unique_path_constraint(phase, output, upper=limit, ref=_PATH_REFS[output])


def coast_phase(plan, settings: PhaseSettings, first: bool, aero: bool, m_bounds) -> dm.Phase:
    """An unpowered phase: no thrust, u is a fixed (irrelevant) parameter."""
    phase = dm.Phase(ode_class=AscentODE, ode_init_kwargs=_ode_kwargs(settings, aero, plan),
                     transcription=_transcription(settings, plan))
    _set_time(phase, plan, first)
    _add_states(phase, first, settings, m_bounds)
    # u is a fixed control, not a (3,) parameter: Dymos's grid-refinement error estimate
    # (error_estimation.eval_ode_on_grid) cannot set a vector parameter with static_target=False
    phase.add_control("u", shape=(3,), units=None, opt=False, val=np.array([1.0, 0.0, 0.0]))
    _add_vehicle_parameters(phase, plan, settings, aero)
    _add_timeseries(phase, aero)
    _add_path_constraints(phase, settings.constraints, coast=True)
    return phase


def _add_timeseries(phase, aero: bool):
    for name in ("h", "v_rel_mag", "mach", "q", "heat_flux", "axial_accel", "alpha", "q_alpha", "thrust", "rho"):
        phase.add_timeseries_output(name)


def make_phase(plan, settings: PhaseSettings, first: bool, aero: bool, m_bounds) -> dm.Phase:
    factory = coast_phase if plan.is_coast else burn_phase
    return factory(plan, settings, first, aero, m_bounds)
