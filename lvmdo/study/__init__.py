"""Study files: schema (:mod:`~lvmdo.study.schema`), reading and validation (:mod:`~lvmdo.study.loader`,
:mod:`~lvmdo.study.checks`), and :func:`~lvmdo.study.load.load_study`: read, override, validate, expand a DOE.

Names are resolved lazily (PEP 562), like :mod:`lvmdo.ode`: the schema modules sit below the vehicle
description that the checks read, so importing ``lvmdo.study.schema`` must not run the loader.
Inside lvmdo, modules import from the defining module.
"""
from lvmdo._lazy import lazy_exports

_EXPORTS = {
    'Study': 'lvmdo.study.schema',
    'load_study': 'lvmdo.study.load',
    'validate_study': 'lvmdo.study.loader',
    'default_study_path': 'lvmdo.study.loader',
    'apply_overrides': 'lvmdo.study.loader',
}

__all__ = list(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
