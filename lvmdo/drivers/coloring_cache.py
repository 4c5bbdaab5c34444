"""Reuse total-derivative colorings across runs of the same model structure.

Computing the total sparsity and coloring of a Dymos problem costs seconds (Delta III: ~3 s of
a ~12 s solve) and depends only on the model's structure, not on its numbers. The cache key
hashes everything the sparsity can depend on: lvmdo's own source, the OpenMDAO and Dymos
versions, every system's path and class, every variable's name and size, and the driver's
design variables and responses, and every component's declared partials (which (output, input)
pairs, and their rows/cols: two models with the same variables can differ in sparsity, e.g. the
fused ODE with an exponential atmosphere, whose speed of sound does not depend on r, and with
US76). Values (masses, thrusts, targets) are not in the key, so
what-if runs and sweeps reuse the coloring. Set ``LVMDO_NO_COLORING_CACHE=1`` to disable.
"""
from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
from functools import lru_cache
from pathlib import Path

import dymos
import numpy as np
import openmdao
from openmdao.core.component import Component

from lvmdo import upstream

#: depth of :func:`read_only` blocks in progress: while > 0, :func:`store` writes nothing
_read_only_depth = 0


def cache_dir() -> Path:
    root = os.environ.get("LVMDO_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "lvmdo")
    return Path(root) / "coloring"


def enabled() -> bool:
    return os.environ.get("LVMDO_NO_COLORING_CACHE", "") in ("", "0")


@lru_cache(maxsize=1)
def _source_hash() -> str:
    h = hashlib.sha256()
    base = Path(__file__).resolve().parent.parent  # the lvmdo package
    for path in sorted(base.rglob("*.py")):
        h.update(str(path.relative_to(base)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def structure_key(prob) -> str:
    """Hash of the model structure; call after ``prob.final_setup()``."""
    h = hashlib.sha256()
    h.update(_source_hash().encode())
    h.update(f"openmdao {openmdao.__version__} dymos {dymos.__version__}".encode())
    # a coloring found with lvmdo.upstream's structural sparsity is not reused by a run with the
    # speed-ups off (LVMDO_NO_SPEEDUPS=1 computes OpenMDAO's own)
    h.update(f"speedups {upstream.applicable()}".encode())
    for system in prob.model.system_iter(include_self=True, recurse=True):
        h.update(f"{system.pathname}:{type(system).__name__}".encode())
    for system in prob.model.system_iter(include_self=False, recurse=True, typ=Component):
        for (of, wrt), meta in sorted(system._subjacs_info.items()):
            h.update(f"jac:{of}:{wrt}:{meta.get('shape')}:{meta.get('diagonal')}".encode())
            for k in ("rows", "cols"):
                idx = meta.get(k)
                if idx is not None:
                    h.update(np.ascontiguousarray(idx, dtype=np.int64).tobytes())
    for io in ("input", "output"):
        for name, meta in prob.model._var_allprocs_abs2meta[io].items():
            h.update(f"{io}:{name}:{meta['size']}".encode())
    driver = prob.driver
    for name, meta in driver._designvars.items():
        h.update(f"dv:{name}:{meta['size']}:{meta.get('indices')}".encode())
    for name, meta in driver._responses.items():
        h.update(f"resp:{name}:{meta['size']}:{meta.get('type')}:{meta.get('linear')}:{meta.get('indices')}".encode())
    return h.hexdigest()[:32]


def use_cached(prob) -> tuple[str, bool]:
    """Point the driver at a cached coloring if one exists; returns (key, hit)."""
    prob.final_setup()
    key = structure_key(prob)
    path = cache_dir() / f"{key}.pkl"
    if enabled() and path.is_file():
        prob.driver.use_fixed_coloring(str(path))
        return key, True
    return key, False


@contextlib.contextmanager
def read_only():
    """A block in which cached colorings are used but none is stored (``lvmdo.api.solve``
    without a run directory writes nothing, the cache included)."""
    global _read_only_depth
    _read_only_depth += 1
    try:
        yield
    finally:
        _read_only_depth -= 1


def own_coloring(prob, search_root: Path) -> Path | None:
    """The total coloring ``prob`` computed: the one in its own output directory
    (``{name}_out/coloring_files``), else one under ``search_root`` in a directory of its name. Never
    another problem's: a design's constant-thrust first step leaves its coloring beside the design's
    own in the same run directory, and the first of them by path was once cached under the design's
    key (the Vega-class architecture cases then failed with OpenMDAO's InvalidColoringError)."""
    try:
        own = Path(prob.get_coloring_dir("output")) / "total_coloring.pkl"
    except (AttributeError, TypeError, ValueError):
        own = None
    if own is not None and own.is_file():
        return own
    name = f"{prob._name}_out"
    found = sorted(p for p in Path(search_root).rglob("total_coloring.pkl") if name in p.parts)
    return found[0] if found else None


def store(prob, key: str, search_root: Path) -> Path | None:
    """Copy the coloring the run computed into the cache (atomic rename); nothing inside
    :func:`read_only`."""
    if not enabled() or _read_only_depth > 0:
        return None
    found = own_coloring(prob, search_root)
    if found is None:
        return None
    target = cache_dir() / f"{key}.pkl"
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_suffix(f".{os.getpid()}.tmp")
    shutil.copyfile(found, tmp)
    os.replace(tmp, target)
    return target
