"""Lazy re-exports of a package's names (PEP 562), for the packages whose ``__init__`` must not
import their modules: ``lvmdo`` (its API imports OpenMDAO), ``lvmdo.study`` (the schema sits below
the loader), ``lvmdo.drivers`` and ``lvmdo.ode`` (their names without OpenMDAO's import cost)."""
from __future__ import annotations

import importlib


def lazy_exports(package: str, exports: dict[str, str]):
    """``(__getattr__, __dir__)`` for ``package``: ``exports`` maps a name to the module that
    defines it (a module's own name maps to itself: ``{"api": "lvmdo.api"}`` gives the module)."""

    def __getattr__(name):
        if name in exports:
            module = importlib.import_module(exports[name])
            return module if exports[name] == f"{package}.{name}" else getattr(module, name)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__():
        return sorted(set(vars(importlib.import_module(package))) | set(exports))

    return __getattr__, __dir__
