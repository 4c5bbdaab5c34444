"""Solution strategies named in the study file (``[solve] strategy``) and mesh refinement.

* ``direct``: one NLP solve from the automatic guess (Delta III, Vega LETO, Taurus).
* the thesis's two-step strategy for two-burn missions (Sec 4.3.5, solve to the transfer
  orbit first) is not implemented yet; the schema accepts only ``direct``.

``[solve] refine_iterations`` > 0 runs Dymos grid refinement (``dymos.run_problem`` with the
hp method, ``refine_tolerance``) after the solve; the error estimate of every phase is kept
for the report.
"""
from __future__ import annotations


def run_strategy(study, tp):
    """Run the driver as the study's strategy says; returns what ``prob.run_driver`` returns."""
    prob = tp.prob
    if study.solve.refine_iterations > 0:
        import dymos as dm

        for name in tp.phase_names:
            tp.phase(name).set_refine_options(refine=True, tol=study.solve.refine_tolerance)
        return dm.run_problem(prob, run_driver=True, simulate=False, restart=None,
                              refine_method="hp", refine_iteration_limit=study.solve.refine_iterations)
    return prob.run_driver()
