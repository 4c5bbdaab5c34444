"""Test session setup: OpenMDAO writes nothing into the working tree, MPI is not loaded."""
import os
import tempfile

os.environ.setdefault("OPENMDAO_USE_MPI", "0")
os.environ["OPENMDAO_REPORTS"] = "0"
_WORKDIR = tempfile.mkdtemp(prefix="lvmdo-tests-")
os.environ["OPENMDAO_WORKDIR"] = _WORKDIR
# the coloring cache of this test session starts empty (runs inside the session may share it)
os.environ["LVMDO_CACHE"] = os.path.join(_WORKDIR, "cache")
