"""lvmdo — conceptual design of multistage launch vehicles on OpenMDAO + Dymos.

The Python API is :mod:`lvmdo.api` (``from lvmdo import api``); its main names are also
reachable here (``lvmdo.load_study``, ``lvmdo.solve``, ...). They are imported on first use
(PEP 562), so that ``import lvmdo`` (and ``lvmdo staging``) does not import OpenMDAO.
"""
import importlib

from lvmdo._version import __version__

#: names of lvmdo.api re-exported here, imported on first access
_API_NAMES = ("load_study", "solve", "run", "build_model", "make_driver", "Model", "Result", "Study", "StudyError")

__all__ = ["__version__", "api", *_API_NAMES]


def __getattr__(name):
    if name == "api":
        return importlib.import_module("lvmdo.api")
    if name in _API_NAMES:
        return getattr(importlib.import_module("lvmdo.api"), name)
    raise AttributeError(f"module 'lvmdo' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | {"api", *_API_NAMES})
