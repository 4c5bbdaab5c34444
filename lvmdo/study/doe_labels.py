"""What a DOE plot calls its factors and numbers, and the derived x axes of ``[doe.plot] x_axis``.

Labels: a factor key of the study schema (``target.inc``) by its name in words ("target
inclination"), a case-table number (``payload_mass``) likewise with its unit ("payload mass
[kg]"), a linked factor's own label as written, underscores as spaces and a trailing unit
(``apogee_km``) as the unit ("apogee [km]"). A curve or a panel is labelled by its factor's
name and value as written, with its unit: ``target.inc = [5.4, "deg"]`` -> "target inclination
5.4°".

Derived x axes (``x_axis``, a launcher user's manual plots payload against the orbit's altitude,
not its semi-major axis): computed from each case's validated target orbit (SI, whether the
elements are factors or come from the base study), in km, with the equatorial radius
R_E = 6378.137 km (:data:`lvmdo.constants.R_EQUATOR`, WGS-84):

- ``altitude``: a - R_E, the altitude of a circular orbit (needs target.a);
- ``perigee_altitude``: a (1 - e) - R_E (needs target.a and target.e);
- ``apogee_altitude``: a (1 + e) - R_E (needs target.a and target.e).
"""
from __future__ import annotations

import json
import math

from lvmdo.constants import R_EQUATOR

#: dotted study key or case-table number -> its name on a plot
NAMES = {
    "target.a": "target semi-major axis",
    "target.e": "target eccentricity",
    "target.inc": "target inclination",
    "target.raan": "target right ascension of the ascending node",
    "target.argp": "target argument of perigee",
    "target.perigee_altitude": "target perigee altitude",
    "target.apogee_altitude": "target apogee altitude",
    "vehicle.payload_mass": "payload mass",
    "objective.plsf_bounds": "payload scaling factor bounds",
    "staging.isp": "specific impulse",
    "staging.structural_ratio": "structural ratio",
    "staging.payload_mass": "payload mass",
    "staging.delta_v": "mission delta-V",
    "solve.transfer_injection": "transfer injection",
    "design.payload_mass": "payload mass",
    "design.approach": "design approach",
    "objective": "objective",
    "glom": "gross lift-off mass",
    "payload_mass": "payload mass",
    "final_mass": "final mass",
    "iterations": "optimizer iterations",
}
#: units of the case table's numbers (lvmdo.doe.cases.NUMERIC; the objective's depends on the study)
NUMBER_UNITS = {"glom": "kg", "payload_mass": "kg", "final_mass": "kg"}
#: units recognized at the end of a linked factor's label (``apogee_km``)
_LABEL_UNITS = ("km", "m", "kg", "t", "s", "deg", "kN", "N")
_SYMBOLS = {"deg": "°"}

#: x_axis value -> (axis label, km from a case's target orbit (a [m], e) or None for "value")
DERIVED_AXES = {
    "value": None,
    "altitude": ("altitude a - R_E [km]", lambda a, e: (a - R_EQUATOR) / 1e3),
    "perigee_altitude": ("perigee altitude [km]", lambda a, e: (a * (1.0 - e) - R_EQUATOR) / 1e3),
    "apogee_altitude": ("apogee altitude [km]", lambda a, e: (a * (1.0 + e) - R_EQUATOR) / 1e3),
}
#: the target elements each derived axis needs
NEEDS = {"altitude": ("a",), "perigee_altitude": ("a", "e"), "apogee_altitude": ("a", "e")}


def name_and_unit(key: str) -> tuple[str, str | None]:
    """The words for ``key`` and the unit its label ends in (None: none known)."""
    if key in NAMES:
        return NAMES[key], NUMBER_UNITS.get(key)
    parts = key.split(".")
    base = ".".join(parts[:-1])
    if base in NAMES and parts[-1] == "*":  # staging.isp.* : every stage the same
        return f"{NAMES[base]} (every stage)", None
    if base in NAMES and parts[-1].isdigit():  # staging.structural_ratio.1 : stage 2
        return f"{NAMES[base]} of stage {int(parts[-1]) + 1}", None
    if len(parts) == 1:  # a linked factor's label
        words = key.split("_")
        if len(words) > 1 and words[-1] in _LABEL_UNITS:
            return " ".join(words[:-1]), words[-1]
        return " ".join(words), None
    return key, None


def _with_unit(text: str, unit: str | None) -> str:
    if not unit:
        return text
    return f"{text}{_SYMBOLS[unit]}" if unit in _SYMBOLS else f"{text} {unit}"


def _number_text(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def axis_label(key: str, unit: str | None = None) -> str:
    """``key``'s name and unit (``unit``: the factor's unit as written, else the known one):
    "target semi-major axis [km]", "payload mass [kg]", "apogee [km]"."""
    name, known = name_and_unit(key)
    unit = unit or known
    return f"{name} [{unit}]" if unit else name


def value_label(key: str, value) -> str:
    """A curve's or a panel's label: ``key``'s name and ``value`` as written with its unit
    (``[5.4, "deg"]`` -> "target inclination 5.4°", ``2`` for ``stages`` -> "stages 2")."""
    name, known = name_and_unit(key)
    unit = known
    if isinstance(value, list) and len(value) == 2 and isinstance(value[1], str):
        value, unit = value
    if isinstance(value, list):
        text = "[" + ", ".join(_number_text(v) for v in value) + "]"
    elif isinstance(value, (dict, tuple)):
        text = json.dumps(value)
    else:
        text = _number_text(value)
    return f"{name} {_with_unit(text, unit)}"


def derived_x(axis: str, target) -> float | None:
    """The ``axis`` value (km) of a case whose validated target orbit is ``target`` (a
    :class:`lvmdo.study.schema.TargetSpec`, SI), or None if it lacks an element the axis needs."""
    _, f = DERIVED_AXES[axis]
    if target is None or any(getattr(target, k, None) is None for k in NEEDS[axis]):
        return None
    value = f(float(target.a), float(target.e) if target.e is not None else 0.0)
    return value if math.isfinite(value) else None
