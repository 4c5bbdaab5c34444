""":func:`load_study`: read a study file, apply ``--set`` overrides, validate it and expand a DOE
(:mod:`lvmdo.study.doe_design`, which validates its cases with :mod:`lvmdo.study.loader`)."""
from __future__ import annotations

from pathlib import Path

from lvmdo.catalog import read_study_dict
from lvmdo.errors import StudyError
from lvmdo.study.loader import apply_overrides, study_dirs, study_path, validate_study
from lvmdo.study.schema import Study


def load_study(path: str | Path | None = None, overrides: list[str] | None = None) -> Study:
    """Read, override and validate a study file; every error is a one-line StudyError."""
    path = study_path(path)
    data = read_study_dict(path)
    try:
        study = validate_study(apply_overrides(data, overrides or []), study_dirs(path))
        if study.study.kind in ("doe", "architecture", "dispersion"):  # every case validated before anything runs
            # deferred: DOE, architecture and dispersion studies only (their expansions; a staging run skips them)
            from lvmdo.study.architecture_design import attach_cases

            attach_cases(study, path, apply_overrides(data, overrides or []))
        return study
    except StudyError as exc:
        raise exc.with_file(str(path)) from None
