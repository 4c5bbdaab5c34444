"""Reference problems with known optima, for checking and benchmarking drivers."""
import dymos as dm
import openmdao.api as om

#: minimum time of the Dymos documentation brachistochrone (10 m x 5 m drop, g = 9.80665), s
BRACHISTOCHRONE_TF = 1.8016


def brachistochrone(num_segments, driver, order=3):
    """The Dymos documentation brachistochrone (Radau), set up with its initial guesses."""
    from dymos.examples.brachistochrone.brachistochrone_ode import BrachistochroneODE  # deferred: only this example

    p = om.Problem(reports=None)
    p.driver = driver
    phase = dm.Phase(ode_class=BrachistochroneODE, transcription=dm.Radau(num_segments=num_segments, order=order))
    p.model.add_subsystem('traj', dm.Trajectory()).add_phase('phase0', phase)
    phase.set_time_options(fix_initial=True, duration_bounds=(0.5, 10.0))
    phase.add_state('x', fix_initial=True, fix_final=True)
    phase.add_state('y', fix_initial=True, fix_final=True)
    phase.add_state('v', fix_initial=True, fix_final=False)
    phase.add_control('theta', continuity=True, rate_continuity=True, units='deg', lower=0.01, upper=179.9)
    phase.add_parameter('g', units='m/s**2', val=9.80665, opt=False)
    phase.add_objective('time', loc='final', scaler=10)
    p.model.linear_solver = om.DirectSolver()
    p.setup(check=False)
    phase.set_time_val(initial=0.0, duration=2.0)
    phase.set_state_val('x', [0.0, 10.0])
    phase.set_state_val('y', [10.0, 5.0])
    phase.set_state_val('v', [0.0, 9.9])
    phase.set_control_val('theta', [5.0, 100.5])
    phase.set_parameter_val('g', 9.80665)
    return p, phase
