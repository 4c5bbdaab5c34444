"""Reports of a run directory: markdown, HTML, plots and tables per study kind (``<kind>_report``),
the run directory itself (:mod:`~lvmdo.reports.rundir`) and the plot workers
(:mod:`~lvmdo.reports.render`). Nothing is imported here: import the module that defines a name."""
