"""Design of experiments and trade studies over any study (``[study] kind = "doe"``).

:mod:`lvmdo.study.doe_design` expands ``[doe]`` into cases (``--set`` overrides of the base study),
:mod:`lvmdo.doe.cases` runs one, :mod:`lvmdo.doe.runner` runs them through OpenMDAO's DOEDriver
with a SqliteRecorder, :mod:`lvmdo.doe.table` rebuilds the case table from the records;
:mod:`lvmdo.pipeline.doe` ties them to a run directory, ``--resume`` and MPI.
"""
