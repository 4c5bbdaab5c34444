"""TOML text of Python values: the one writer behind ``--set KEY=VALUE`` strings (DOE cases) and
the recorded ``study.toml`` of a run (lvmdo.reports.study_file).

Written here, not by a TOML library, because of two measurements (Python 3.11, this machine,
2026-12-18). tomli-w (1.8 ms to import) has no public writer of a single inline value and puts
every array on several lines, so ``[5.4, "deg"]`` would take four lines: the ``--set`` strings,
the DOE case labels and the design fingerprints need one-line values. tomlkit writes them, but a
staging run, which loads no OpenMDAO, then pays its import (18-21 ms cold) and its slower document
writes (2.7 ms against 0.5 ms per study.toml): ``lvmdo staging table3_2_2stage_150kg`` was 2.4 %
slower with it (farm-bench A/B, 20 pairs, medians 1.248 vs 1.211 s, one BLAS thread), and staging
must not get slower. The output reads back as the same study (tests/unit/test_study.py,
tests/integration/test_report_rebuild.py round-trip it); tooling-wise it is 60 lines.
"""
from __future__ import annotations

import json
import math
import re

_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def toml_key(k, bare: bool = True) -> str:
    """A TOML key: bare when ``bare`` and it only has bare-key characters, else quoted."""
    k = str(k)
    return k if bare and _BARE.match(k) else json.dumps(k, ensure_ascii=False)


def toml_value(value, bare_keys: bool = False) -> str:
    """``value`` as a TOML inline value (what TOML, and ``--set KEY=<this>``, parse back to
    ``value``); inline-table keys bare where possible if ``bare_keys``, None entries left out."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)  # JSON string escapes are valid TOML escapes
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v, bare_keys) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{toml_key(k, bare_keys)} = {toml_value(v, bare_keys)}"
                               for k, v in value.items() if v is not None) + "}"
    raise TypeError(f"cannot write {type(value).__name__} as a TOML value")
