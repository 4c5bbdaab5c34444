"""Mass budgets (thesis Sec. 4.1.1.2: upper-stage propellant budget)."""
from lvmdo.mass.budget import (UpperStageBudgetComp, corrections_propellant, deorbit_dv_circular,
                               deorbit_dv_elliptical, deorbit_propellant, lower_stage_dv,
                               upper_stage_budget)

__all__ = ["UpperStageBudgetComp", "corrections_propellant", "deorbit_dv_circular",
           "deorbit_dv_elliptical", "deorbit_propellant", "lower_stage_dv", "upper_stage_budget"]
