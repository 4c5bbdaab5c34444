"""Run directories: ``<root>/<study>/<UTC timestamp>/``, created only when a run starts.

A run writes into a hidden ``.<timestamp>.partial`` directory which is renamed to its final
name when the run ends, so an interrupted run never leaves something that looks finished and
no earlier run is overwritten.
"""
from __future__ import annotations

import os
import shutil
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path


def default_reports_root() -> Path:
    return Path(os.environ.get("LVMDO_REPORTS", "reports"))


def _timestamp() -> str:
    return datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")


@contextmanager
def run_directory(root: str | Path, study_name: str):
    """Yield a fresh partial directory; on exit rename it to its final unique name.

    The final path is available as ``path.final`` after the block (attribute on a small holder).
    """
    base = Path(root) / study_name
    base.mkdir(parents=True, exist_ok=True)
    stamp = _timestamp()
    partial = base / f".{stamp}.{os.getpid()}.partial"
    partial.mkdir()
    holder = RunDir(partial)
    try:
        yield holder
    except BaseException:
        holder.finish(base, stamp, failed=True)
        raise
    holder.finish(base, stamp, failed=False)


class RunDir:
    def __init__(self, path: Path):
        self.path = path
        self.final: Path | None = None

    def finish(self, base: Path, stamp: str, failed: bool) -> None:
        if failed and not any(self.path.iterdir()):
            shutil.rmtree(self.path, ignore_errors=True)
            return
        name = stamp + ("-crashed" if failed else "")
        final = base / name
        k = 1
        while final.exists():
            final = base / f"{name}-{k}"
            k += 1
        self.path.rename(final)
        self.final = final
        self.path = final
