"""The run's ``cases.db``: an OpenMDAO ``SqliteRecorder`` that records the optimization history
(design variables, objective and constraints at every driver iteration: the driver's default
recording options) and not what no lvmdo code reads back.

What the plain ``SqliteRecorder`` adds to a Delta III run, measured under cProfile on the 2
shared cores (load ~5): 2.0 s in sqlite commits, of 2.8 s of recorder time.  It writes the
options of every system and solver of the model (72 transactions) before the first iteration,
the model's N2 viewer data at each ``final_setup``, and each of its ~120 transactions (the 15
``CREATE TABLE`` alone autocommit one by one) waits for an fsync, 22 ms each on this disk.  Here:

* no model metadata (system and solver options) and no viewer data: ``lvmdo n2`` writes the
  model's N2 diagram when it is wanted;
* the connection runs with ``journal_mode=WAL`` and ``synchronous=OFF`` from its first
  statement: every iteration is still its own committed transaction, so a killed run keeps
  the iterations before it (only an operating-system crash can lose the last ones), but no
  commit waits for the disk;
* no ``gc.collect()`` at shutdown (0.2 s on a run's heap): the connection is closed explicitly.

``CaseReader`` reads the file as before (``list_cases("driver")``, ``get_case``, ...).
"""
from __future__ import annotations

import sqlite3
from pathlib import Path

import openmdao.api as om
from openmdao.recorders import sqlite_recorder

__all__ = ["history_recorder"]


def _fast_connect(*args, **kwargs) -> sqlite3.Connection:
    con = sqlite3.connect(*args, **kwargs)
    con.execute("PRAGMA journal_mode=WAL")
    con.execute("PRAGMA synchronous=OFF")
    return con


class _FastSqlite3:
    """Stands in for the ``sqlite3`` module inside OpenMDAO's recorder while it opens its
    database (so that the pragmas precede the table creation); everything else is sqlite3's."""

    connect = staticmethod(_fast_connect)

    def __getattr__(self, name):
        return getattr(sqlite3, name)


def history_recorder(path: str | Path):
    """A recorder for ``driver.add_recorder`` writing the optimization history into ``path``."""
    class HistoryRecorder(om.SqliteRecorder):
        def _initialize_database(self, comm):
            module_sqlite3 = getattr(sqlite_recorder, "sqlite3", None)
            sqlite_recorder.sqlite3 = _FastSqlite3()
            try:
                super()._initialize_database(comm)
            finally:
                sqlite_recorder.sqlite3 = module_sqlite3

        def record_metadata_system(self, system, run_number=None):
            pass

        def record_metadata_solver(self, solver, run_number=None):
            pass

        def shutdown(self):
            for con in {self.connection, self.metadata_connection} - {None}:
                con.close()
            self.connection = self.metadata_connection = None

    return HistoryRecorder(str(Path(path)), record_viewer_data=False)
