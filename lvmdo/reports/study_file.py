"""The resolved study of a run, recorded as ``study.toml`` in its run directory.

"Resolved" means what the run actually solved: ``[study] base`` merged, ``--set`` overrides
applied, every quantity in SI (angles in rad) as a bare number.  The file is valid input:
``lvmdo run reports/<study>/<stamp>/study.toml`` solves the same study again, and
``lvmdo report RUN_DIR`` reads it back instead of the (possibly edited) original.
"""
from __future__ import annotations

from pathlib import Path

from lvmdo.study.load import load_study
from lvmdo.study.toml_text import toml_key, toml_value

__all__ = ["STUDY_FILE", "dumps_toml", "write_study_file", "read_study_file"]

STUDY_FILE = "study.toml"


def _is_table_array(v) -> bool:
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def _emit(table: dict, path: list[str], out: list[str]) -> None:
    scalars = {k: v for k, v in table.items() if v is not None and not isinstance(v, dict) and not _is_table_array(v)}
    for k, v in scalars.items():
        out.append(f"{toml_key(k)} = {toml_value(v, bare_keys=True)}")
    for k, v in table.items():
        if isinstance(v, dict):
            sub = path + [toml_key(k)]
            out += ["", f"[{'.'.join(sub)}]"]
            _emit(v, sub, out)
        elif _is_table_array(v):
            sub = path + [toml_key(k)]
            for item in v:
                out += ["", f"[[{'.'.join(sub)}]]"]
                _emit(item, sub, out)


def dumps_toml(data: dict, header: str = "") -> str:
    """A TOML document of ``data`` (None values left out: TOML has no null)."""
    out = [f"# {line}" if line else "#" for line in header.splitlines()]
    _emit(data, [], out)
    return "\n".join(out).lstrip("\n") + "\n"


def write_study_file(study, run_dir) -> Path:
    """Write the resolved study (a validated :class:`lvmdo.study.Study`) to ``run_dir/study.toml``.

    Only the fields the study sets (``exclude_unset``): a default written out would read back as
    given, and :mod:`lvmdo.study.usage` rejects a given field the study does not use (the staging
    study's default [driver], an exponential-atmosphere study's NRLMSISE-00 f107, ...); the
    defaults, and a motor file's values, are filled again when the file is loaded."""
    data = study.model_dump(mode="python", exclude_unset=True)
    header = ("Resolved study of this run (written by lvmdo): base merged, --set overrides applied,\n"
              "every quantity in SI units (angles in rad). Valid input for `lvmdo run`.")
    path = Path(run_dir) / STUDY_FILE
    path.write_text(dumps_toml(data, header), encoding="utf-8")
    return path


def read_study_file(run_dir):
    """The study recorded in ``run_dir`` (validated again), or None if the run has none."""
    path = Path(run_dir) / STUDY_FILE
    if not path.is_file():
        return None


    return load_study(path)
