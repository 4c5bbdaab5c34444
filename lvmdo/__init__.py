"""lvmdo — conceptual design of multistage launch vehicles on OpenMDAO + Dymos.

The Python API is :mod:`lvmdo.api` (``from lvmdo import api``); its main names are also
reachable here (``lvmdo.load_study``, ``lvmdo.solve``, ...). They are imported on first use
(PEP 562), so that ``import lvmdo`` (and ``lvmdo staging``) does not import OpenMDAO.
"""
from lvmdo._lazy import lazy_exports
from lvmdo._version import __version__

#: names of lvmdo.api re-exported here, imported on first access
_API_NAMES = ("load_study", "solve", "run", "build_model", "make_driver", "Model", "Result", "Study", "StudyError")

__all__ = ["__version__", "api", *_API_NAMES]

__getattr__, __dir__ = lazy_exports(__name__, {"api": "lvmdo.api", **dict.fromkeys(_API_NAMES, "lvmdo.api")})
