"""Load a study file: TOML → overrides (``--set a.b=v``) → pydantic validation → checks.

A study is a file path or the name of a shipped example (``lvmdo run taurus_sso``,
:data:`lvmdo.catalog.STUDIES_DIR`); component paths in it may be relative to its directory.
"""
from __future__ import annotations

import copy
from pathlib import Path

import tomllib
from pydantic import ValidationError

from lvmdo.catalog import STUDIES_DIR, read_toml, resolve_study
from lvmdo.errors import StudyError
from lvmdo.study.checks import check_study
from lvmdo.study.errors import study_error_from_validation
from lvmdo.study.schema import Study

#: The example study that ``lvmdo run`` solves when no file is given (studies/, shipped).
DEFAULT_STUDY = "delta3_gto.toml"


def default_study_path() -> Path:
    return STUDIES_DIR / DEFAULT_STUDY


def study_path(ref: str | Path | None) -> Path:
    """The file of a study argument: an existing path, else a shipped example of that name."""
    if ref is None:
        return default_study_path()
    path = Path(ref)
    if not path.exists():
        found = resolve_study(str(ref))
        if found is not None:
            return found
    return path


def parse_override(text: str) -> tuple[list[str], object]:
    """``"staging.payload_mass=[2,\\"t\\"]"`` → (["staging", "payload_mass"], [2, "t"]).

    The value is read as a TOML value; if that fails it is taken as a plain string.
    """
    if "=" not in text:
        raise StudyError("--set", f"'{text}' is not key=value", "dotted.key=value")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key or any(not part for part in key.split(".")):
        raise StudyError("--set", f"'{text}' has an empty key", "dotted.key=value")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    return key.split("."), value


def apply_overrides(data: dict, overrides: list[str]) -> dict:
    """A copy of ``data`` with each ``key=value`` override set (lists indexed as ``phases.1.name``)."""
    data = copy.deepcopy(data)
    for text in overrides:
        path, value = parse_override(text)
        node = data
        for i, part in enumerate(path[:-1]):
            nxt_key = int(part) if isinstance(node, list) and part.isdigit() else part
            try:
                node = node[nxt_key]
            except (KeyError, IndexError, TypeError):
                if isinstance(node, dict):
                    node[part] = {}
                    node = node[part]
                else:
                    raise StudyError(".".join(path[: i + 1]), "no such entry to override") from None
        last = path[-1]
        if isinstance(node, list):
            if not last.isdigit() or int(last) >= len(node):
                raise StudyError(".".join(path), "no such list item to override")
            node[int(last)] = value
        elif isinstance(node, dict):
            node[last] = value
        else:
            raise StudyError(".".join(path), "cannot override inside a value")
    return data


def validate_study(data: dict, study_dirs=()) -> Study:
    """Validate a study dict (already parsed); raises StudyError without file name.

    ``study_dirs``: directories that relative component paths may be relative to (the file's).
    """
    if not isinstance(data, dict):
        raise StudyError("", "a study must be a TOML table")
    try:
        study = Study.model_validate(data, context={"study_dirs": [str(d) for d in study_dirs]})
    except ValidationError as exc:
        raise study_error_from_validation(exc, Study) from None
    check_study(study)
    return study


def study_dirs(path: str | Path) -> list[Path]:
    """The directories of a study file and of its ``[study] base`` chain (nearest first)."""
    out, path = [], Path(path).resolve()
    while path not in out and len(out) < 32:
        out.append(path)
        try:
            meta = read_toml(path).get("study")
        except StudyError:
            break
        base = meta.get("base") if isinstance(meta, dict) else None
        if not isinstance(base, str):
            break
        path = (path.parent / base).resolve()
    return list(dict.fromkeys(p.parent for p in out))
