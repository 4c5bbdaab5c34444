"""The manual's study-file reference (docs/_ext/schema_rows.py, rendered by the Sphinx extension
docs/_ext/lvmdo_studyref.py) covers every field of every schema model, with the units, ranges,
choices and descriptions of the code.

Each check counts independently of the generator's walk over ``model_fields``: pydantic's own JSON
schema of :class:`lvmdo.study.schema.Study` (fields, ranges, enums, descriptions) and the source text
of the schema modules (the unit argument of every ``Quantity`` / ``QuantityList`` / ``OrderedPair``).
"""
from __future__ import annotations

import ast
import importlib.util
import inspect
import math
import sys
from pathlib import Path

import pytest

import lvmdo.study.architecture_spec
import lvmdo.study.design_spec
import lvmdo.study.dispersion_spec
import lvmdo.study.motor_spec
import lvmdo.study.schema
import lvmdo.study.sensitivity_spec
from lvmdo.study.fields import StrictModel
from lvmdo.study.schema import Study

#: the repository root, wherever under tests/ this file sits
ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())
SCHEMA_MODULES = (lvmdo.study.schema, lvmdo.study.design_spec, lvmdo.study.sensitivity_spec,
                  lvmdo.study.motor_spec, lvmdo.study.architecture_spec, lvmdo.study.dispersion_spec)


def _load_generator():
    spec = importlib.util.spec_from_file_location("schema_rows", ROOT / "docs" / "_ext" / "schema_rows.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module   # its dataclasses look their module up while being defined
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def sections():
    return _load_generator().sections(Study)


@pytest.fixture(scope="module")
def json_fields():
    """(model name, field name) -> JSON-schema property, every model reachable from Study once."""
    schema = Study.model_json_schema()
    defs = schema["$defs"]
    out, seen = {}, set()

    def refs(node):
        if isinstance(node, dict):
            if "$ref" in node:
                yield node["$ref"].rsplit("/", 1)[-1]
            for value in node.values():
                yield from refs(value)
        elif isinstance(node, list):
            for value in node:
                yield from refs(value)

    def walk(name, node):
        for field, prop in node.get("properties", {}).items():
            out[(name, field)] = prop
            for ref in refs(prop):
                if ref not in seen:
                    seen.add(ref)
                    walk(ref, defs[ref])

    walk("Study", schema)
    return out


def _rows(sections):
    return {(s.model.__name__, r.name): r for s in sections for r in s.rows}


def test_every_field_of_every_model_is_in_the_reference(sections, json_fields):
    rows = _rows(sections)
    # pydantic's JSON schema is the independent count: 173 fields in 27 tables on this tree
    assert set(rows) == set(json_fields)
    assert sum(len(s.rows) for s in sections) == len(json_fields)
    headers = [s.header for s in sections]
    assert len(headers) == len(set(headers))
    # every table model the schema modules define is reachable (none forgotten by the walk)
    defined = {c.__name__ for m in SCHEMA_MODULES for _, c in inspect.getmembers(m, inspect.isclass)
               if issubclass(c, StrictModel) and c is not StrictModel and c.__module__ == m.__name__}
    assert defined == {s.model.__name__ for s in sections}


def test_units_are_the_ones_written_in_the_schema_source(sections):
    """The unit of every quantity field, read from the source text (first argument of the call)."""
    written = {}
    for module in SCHEMA_MODULES:
        tree = ast.parse(Path(module.__file__).read_text())
        for cls in (n for n in tree.body if isinstance(n, ast.ClassDef)):
            for stmt in (s for s in cls.body if isinstance(s, ast.AnnAssign)):
                calls = [c for c in ast.walk(stmt.annotation) if isinstance(c, ast.Call)
                         and getattr(c.func, "id", "") in ("Quantity", "QuantityList", "OrderedPair")]
                if calls:
                    unit = calls[0].args[0].value
                    written[(cls.name, stmt.target.id)] = unit if unit is not None else "1"
    rows = _rows(sections)
    assert {k: r.unit for k, r in rows.items() if r.unit} == written
    assert len(written) > 80   # 88 quantity fields on this tree: the AST walk found them


_SIGNS = {"gt": ">", "exclusiveMinimum": ">", "ge": "≥", "minimum": "≥",
          "lt": "<", "exclusiveMaximum": "<", "le": "≤", "maximum": "≤"}


def _bounds(prop, each=False):
    """(sign, value, each-item) of every numeric bound of a JSON-schema property."""
    for key, sign in _SIGNS.items():
        if key in prop:
            yield sign, prop[key], each
    for member in prop.get("anyOf", []):
        yield from _bounds(member, each)
    if isinstance(prop.get("items"), dict):
        yield from _bounds(prop["items"], True)


def test_ranges_choices_and_descriptions_match_the_json_schema(sections, json_fields):
    rows = _rows(sections)
    n_bounds = 0
    for key, prop in json_fields.items():
        row = rows[key]
        for sign, value, each in _bounds(prop):
            text = ("each item " if each else "") + f"{sign} {value:g}"
            assert text in row.allowed, (key, text, row.allowed)
            n_bounds += 1
        for member in [prop, *prop.get("anyOf", [])]:
            for choice in member.get("enum", []):
                assert f'"{choice}"' in row.type, (key, choice, row.type)
        described = [m["description"] for m in [prop, *prop.get("anyOf", [])] if "description" in m]
        if described:
            assert row.description == described[0], key
    assert n_bounds > 100, n_bounds   # 129 numeric bounds on this tree: the walk found them


def test_a_few_rows_read_as_the_schema_says(sections):
    """Spot checks written from the schema source by hand (units, degrees, defaults, tables)."""
    rows = {(s.header, r.name): r for s in sections for r in s.rows}
    lat = rows[("[launch]", "latitude")]
    assert (lat.type, lat.unit, lat.default) == ("quantity", "rad", "required")
    assert lat.allowed == "≥ -1.5708 (-90°); ≤ 1.5708 (90°)"
    fpa = rows[("[vehicle.budget]", "entry_flight_path_angle")]
    assert fpa.default == f"{-math.radians(3):g} (-3°)"   # -0.05235987755982989 rad in the schema
    slope = rows[("[[design.stages]]", "slope_bounds")]
    assert (slope.type, slope.unit, slope.default) == ("[lower, upper]", "1/s", "[-0.02, 0.005]")
    assert slope.allowed == "lower ≤ upper"                 # OrderedPair(..., allow_equal=True)
    assert rows[("[[phases]]", "duration_bounds")].allowed == "lower < upper; each item ≥ 0"
    assert rows[("(top level)", "phases")].table == "[[phases]]"
    assert rows[("(top level)", "reference")].table == "[reference.<key>]"
    assert rows[("[solve]", "strategy")].type.startswith('one of "direct", "relax_then_constrain"')
