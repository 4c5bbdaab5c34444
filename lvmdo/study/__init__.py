"""Study files: schema (:mod:`~lvmdo.study.schema`), reading and validation (:mod:`~lvmdo.study.loader`,
:mod:`~lvmdo.study.checks`), and :func:`~lvmdo.study.load.load_study`: read, override, validate, expand a DOE.

Names are resolved lazily (PEP 562), like :mod:`lvmdo.ode`: the schema modules sit below the vehicle
description that the checks read, so importing ``lvmdo.study.schema`` must not run the loader.
Inside lvmdo, modules import from the defining module.
"""
import importlib

_EXPORTS = {
    'Study': 'lvmdo.study.schema',
    'load_study': 'lvmdo.study.load',
    'validate_study': 'lvmdo.study.loader',
    'default_study_path': 'lvmdo.study.loader',
    'apply_overrides': 'lvmdo.study.loader',
}

__all__ = list(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'lvmdo.study' has no attribute {name!r}")
