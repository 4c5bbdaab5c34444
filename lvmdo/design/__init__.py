"""Vehicle design disciplines (thesis Ch. 5): thrust shape, sizing, GLOM, ideal cross-check, 4SLV.

OpenMDAO components (exact sparse partials, complex-step safe; units on every variable):

=========================  =====================================================================
component                  module / role
=========================  =====================================================================
ThrustShapeComp            propulsion.thrust_shape_comp: piecewise-linear thrust of one solid motor (Sec 5.2.1)
ConstantThrustComp         propulsion.thrust_shape_comp: decoupled approach, T and ṁ from m_p and t_b (Eqs 5.1-5.2)
EqualBurnTimeComp          propulsion.thrust_shape_comp: t_b,i − t_b,first = 0 (Taurus, Sec 5.2.3 item 5)
StageMassComp              mass.sizing_comp: m_s and m_stage from m_p, one StructuralMassModel per stage
GlomComp                   mass.sizing_comp: GLOM = Σ stage masses + fixed items
VehicleDesignGroup         group: the above wired for N designed stages (+ an om.MuxComp)
=========================  =====================================================================

Vocabulary (name, shape, units — description). n = segments of a stage, N = designed stages.

ThrustShapeComp(n_segments=n, t_max_design, thrust_ratio, slope_lower=0.02, slope_upper=0.005,
ks_rho=200, thrust_scale)

- in  ``thrust_initial``   (1,)  N     initial vacuum thrust T_i
- in  ``slopes``           (n,)  N/s   slope of each of the n evenly spaced segments (n ≥ 1 only)
- in  ``burn_time``        (1,)  s     burn time t_b
- in  ``isp``              (1,)  s     vacuum specific impulse
- out ``knots``            (max(n,1)+1,) N  vacuum thrust at fractions linspace(0, 1, ·) of t_b
  (n = 0: [T_i, T_i]); the trajectory interpolates them linearly (:func:`thrust_shape.thrust_at`)
- out ``impulse``          (1,)  N*s   ∫ T dt (exact trapezoid)
- out ``propellant_mass``  (1,)  kg    I / (Isp g0)
- out ``thrust_avg``       (1,)  N     I / t_b
- out ``thrust_max_ks``, ``thrust_min_ks``  (1,) N  smooth (KS) max / min of the knots
- out ``slope_margin_lo``  (n,)  N/s   s_m + slope_lower T_max,d  (≥ 0, Eq 5.7)
- out ``slope_margin_hi``  (n,)  N/s   s_m − slope_upper T_max,d  (≤ 0, Eq 5.7)
- out ``tr_margin``        ((n+1)n,) N  T_j − TR T_k, all ordered pairs j ≠ k (≤ 0, Eq 5.3)
- Eqs 5.5 / 5.8 (knots ≤ T_max): an upper bound on ``knots``. Slope limits are best imposed as
  desvar bounds: :func:`thrust_shape.slope_bounds`.

ConstantThrustComp(num_stages=N): in ``propellant_mass`` (N,) kg, ``burn_time`` (N,) s, ``isp``
(N,) s; out ``mass_flow`` (N,) kg/s, ``thrust`` (N,) N.

EqualBurnTimeComp(stages=[a, b, …]): in ``burn_time_<a>`` … (1,) s; out
``burn_time_difference`` (len−1,) s (= 0).

StageMassComp(models=[…], included_mass=None): in ``propellant_mass`` (N,) kg; out
``structural_mass`` (N,) kg, ``stage_mass`` (N,) kg = m_p + m_s, ``separation_mass`` (N,) kg =
m_s − included_mass (dropped at the stage's separation when e.g. the fairing inside ε2 leaves at
its own event). Models: ``sizing.StructuralRatio(ε)`` (Eq 3.12),
``sizing.PowerLawMER(a, b, c)``, anything with ``mass(m_p) -> (m_s, dm_s/dm_p)``.

The trajectory side reads the knots through the ODE option ``thrust_knots`` (phase parameter
``thrust_knots``, :mod:`lvmdo.propulsion.thrust_shape`), wired by :mod:`lvmdo.design.coupling`.

GlomComp(num_stages=N, items=[…]): in ``stage_mass`` (N,) kg, ``mass_<item>`` (1,) kg; out
``glom`` (1,) kg. Vega (Table 5.12): items avum = 1265 kg, payload = 1488 kg; the 540 kg fairing
is inside stage 2 through ε2 = (2486 + 540)/26300 (:data:`sizing.VEGA_STRUCTURAL_RATIOS`).

VehicleDesignGroup(stages=[DesignedStage…], items={…}, equal_burn_time=[…]): promoted inputs
``<stage>_thrust_initial``, ``<stage>_slopes``, ``<stage>_burn_time``, ``<stage>_isp``,
``mass_<item>``; promoted outputs ``glom``, ``stage_mass``, ``structural_mass``, ``separation_mass``,
``burn_time_difference``; per stage ``thrust_<stage>.<output of ThrustShapeComp>``.

Functions (plain Python):

- :func:`ideal.ideal_cross_check` — Tables 5.9–5.11: ΔV split of a vehicle, the ideal Lagrange
  staging with the same ΔV (dropping the same items with each stage), deviations (ideal −
  actual)/ideal %.
- :func:`vehicle.staging_stack` — a design study's fixed items on its designed stages' staging
  stack by drop event (drop masses per stage, the stack's payload, items gone before the first
  designed burn); used by the reference staging, the decoupled loop and ``lvmdo compare``.
- :func:`profile_compare.compare_thrust_profile` — designed knots vs a motor's thrust table on
  normalised time (impulse, T_avg, max, TR, RMS, shape RMS, correlation), for Figs 5.26–5.32.
- :func:`serial_equivalent.serial_equivalent` / :func:`serial_equivalent.parallel_from_serial` —
  Delta III ↔ 4SLV (Table 5.1) and the optimised 4SLV → 2SLV boosters + core (Table 5.2).

Nothing is imported here: the components need ``openmdao.api``, which imports matplotlib, and
the plain functions (``ideal``, ``serial_equivalent``) should stay importable without it (as
:mod:`lvmdo.staging`). Import the modules, e.g. ``from lvmdo.propulsion.thrust_shape_comp import
ThrustShapeComp``.
"""
