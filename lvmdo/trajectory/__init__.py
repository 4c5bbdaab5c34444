"""Trajectory builders (thesis Ch. 4): the Dymos problem of a study (:mod:`~lvmdo.trajectory.builder`,
:mod:`~lvmdo.trajectory.phases`, :mod:`~lvmdo.trajectory.targets`, :mod:`~lvmdo.trajectory.heat_load`),
its numpy dynamics (:mod:`~lvmdo.trajectory.dynamics`), the initial guess (:mod:`~lvmdo.trajectory.guess`,
:mod:`~lvmdo.trajectory.guidance`), the solve strategies (:mod:`~lvmdo.trajectory.strategy`,
:mod:`~lvmdo.trajectory.refine`) and warm starts from a solved neighbour (:mod:`~lvmdo.trajectory.warm`).
Nothing is imported here: import the module that defines a name."""
