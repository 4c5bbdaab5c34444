"""Result of an :class:`~lvmdo.drivers.IpoptDriver` run and the IPOPT status classification."""
from openmdao.core.driver import DriverResult

# IPOPT ApplicationReturnStatus codes (IpReturnCodes_inc.h, Ipopt 3.14)
_IPOPT_CODES = {
    0: 'Solve_Succeeded', 1: 'Solved_To_Acceptable_Level', 2: 'Infeasible_Problem_Detected',
    3: 'Search_Direction_Becomes_Too_Small', 4: 'Diverging_Iterates', 5: 'User_Requested_Stop',
    6: 'Feasible_Point_Found', -1: 'Maximum_Iterations_Exceeded', -2: 'Restoration_Failed',
    -3: 'Error_In_Step_Computation', -4: 'Maximum_CpuTime_Exceeded',
    -5: 'Maximum_WallTime_Exceeded', -10: 'Not_Enough_Degrees_Of_Freedom',
    -11: 'Invalid_Problem_Definition', -12: 'Invalid_Option', -13: 'Invalid_Number_Detected',
    -100: 'Unrecoverable_Exception', -101: 'NonIpopt_Exception_Thrown',
    -102: 'Insufficient_Memory', -199: 'Internal_Error',
}

OPTIMAL = 'optimal'
ACCEPTABLE = 'acceptable'
NOT_CONVERGED = 'not_converged'
INTERRUPTED = 'interrupted'
FAILED = 'failed'


def classify_status(code):
    """Map an IPOPT return code to optimal/acceptable/not_converged/interrupted/failed."""
    if code == 0:
        return OPTIMAL
    if code == 1:
        return ACCEPTABLE
    if code in (-1, -4, -5, 3, 6):  # ran out of budget or stalled, no error
        return NOT_CONVERGED
    if code == 5:
        return INTERRUPTED
    return FAILED


def ipopt_code_name(code):
    """IPOPT's symbolic name of a return code ('Unknown' if not known)."""
    return _IPOPT_CODES.get(code, 'Unknown')


class IpoptResult(DriverResult):
    """DriverResult plus what IPOPT reports.

    Attributes (besides DriverResult's runtime, iter_count, model_evals, ... , success)
    ---------------------------------------------------------------------------------
    status : str
        'optimal', 'acceptable', 'not_converged', 'interrupted' or 'failed'
        ('not_run' before a run). ``success`` is True only for optimal/acceptable.
    ipopt_status : int or None
        Raw IPOPT return code (None if the solve was interrupted by Ctrl-C).
    ipopt_message : str
        IPOPT's status message (or a note on the interruption).
    objective : float
        Final objective, model units.
    objective_scaled : float
        Final objective as IPOPT saw it (driver scaling).
    max_constraint_violation : float
        Largest violation of a constraint bound at the final point, driver-scaled.
    multipliers : dict
        Constraint name -> IPOPT multipliers (driver-scaled; IPOPT convention
        L = f + lambda^T g, so lambda > 0 at an active upper bound, < 0 at an active lower one).
    bound_multipliers : dict
        Design variable name -> (z_L, z_U), IPOPT's multipliers of its lower and upper bounds
        (driver-scaled, >= 0; 0 where the bound is infinite). With ``multipliers``, what a
        later solve needs for an IPOPT warm start (``IpoptDriver.warm_start``).
    wall_time : float
        Seconds spent inside IPOPT's solve (callbacks included).
    timing : dict
        Seconds and call counts: 'model', 'totals', 'extract', 'ipopt_iterations'.
    best_feasible_iteration : int or None
        With status not_converged: the iteration whose point was kept instead of the last one
        (option ``best_feasible_tol``), else None.
    """

    def __init__(self, driver):
        super().__init__(driver)
        self._reset_extra()

    def _reset_extra(self):
        self.status = 'not_run'
        self.ipopt_status = None
        self.ipopt_message = ''
        self.objective = float('nan')
        self.objective_scaled = float('nan')
        self.max_constraint_violation = float('nan')
        self.multipliers = {}
        self.bound_multipliers = {}
        self.wall_time = 0.0
        self.best_feasible_iteration = None
        self.timing = {}

    def reset(self):
        """Set all attributes back to their not-run values."""
        super().reset()
        self._reset_extra()

    def __repr__(self):
        return (super().__repr__() +
                f'\n  status      : {self.status} (IPOPT {self.ipopt_status}: '
                f'{ipopt_code_name(self.ipopt_status)})'
                f'\n  objective   : {self.objective!r}'
                f'\n  max viol    : {self.max_constraint_violation:.3e}')
