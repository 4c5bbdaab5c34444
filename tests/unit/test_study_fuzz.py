"""Fuzz the study loader: random documents end in a Study or a one-line StudyError, never a traceback."""
import tomllib
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lvmdo.errors import StudyError
from lvmdo.study import validate_study
from lvmdo.study.loader import apply_overrides

KEYS = ["study", "name", "kind", "staging", "payload_mass", "isp", "structural_ratio", "delta_v", "mission",
        "vehicle", "stages", "phases", "target", "launch", "latitude", "burn", "duration", "a", "e", "inc",
        "driver", "sweeps", "parallel", "x", "count", "thrust"]
scalars = st.one_of(
    st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
    st.text(max_size=8), st.sampled_from(["staging", "trajectory", "kg", "deg", "m/s", "t"]),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.tuples(inner, st.sampled_from(["kg", "s", "deg", "m", "furlong", ""])).map(list),
        st.dictionaries(st.sampled_from(KEYS), inner, max_size=5),
    ),
    max_leaves=20,
)
documents = st.dictionaries(st.sampled_from(KEYS), values, max_size=6)


def _ok_or_study_error(data):
    try:
        validate_study(data)
    except StudyError as exc:
        assert "\n" not in exc.one_line()


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(documents)
def test_random_documents(data):
    _ok_or_study_error(data)


@settings(max_examples=200, deadline=None)
@given(st.dictionaries(st.sampled_from(["payload_mass", "isp", "structural_ratio", "delta_v", "sweeps", "mission"]),
                       values, max_size=4))
def test_random_staging_tables(staging):
    _ok_or_study_error({"study": {"name": "f", "kind": "staging"}, "staging": staging})


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=200))
def test_random_text(text):
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        return
    _ok_or_study_error(data)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.text(max_size=30), max_size=3))
def test_random_overrides(overrides):
    base = {"study": {"name": "f", "kind": "staging"}, "staging": {"payload_mass": 1.0, "phases": [1, 2]}}
    try:
        _ok_or_study_error(apply_overrides(base, overrides))
    except StudyError:
        pass
