"""Study files: schema, loading with overrides, cross-field checks."""
from lvmdo.study.loader import load_study, validate_study, default_study_path, apply_overrides
from lvmdo.study.schema import Study

__all__ = ["Study", "load_study", "validate_study", "default_study_path", "apply_overrides"]
