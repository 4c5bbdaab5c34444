"""Sphinx extension: the ``lvmdo-study-reference`` directive, the study-file reference generated at
build time from the pydantic schema (rows from :mod:`schema_rows`, this module only renders them
as docutils nodes: one section per TOML table, one table row per field)."""
from __future__ import annotations

import re

import schema_rows
from docutils import nodes
from sphinx.util.docutils import SphinxDirective

COLUMNS = (("field", 14), ("type", 14), ("unit", 7), ("allowed", 16), ("default", 10), ("description", 39))
_ROLE = re.compile(r":[a-z]+:(?=`)")
_CODE = re.compile(r"``([^`]+)``|`([^`]+)`")


def _inline(text: str) -> list[nodes.Node]:
    """Plain text with ``literal`` / `literal` spans as literal nodes (no other markup is parsed)."""
    text = _ROLE.sub("", text)
    out, pos = [], 0
    for m in _CODE.finditer(text):
        if m.start() > pos:
            out.append(nodes.Text(text[pos:m.start()]))
        out.append(nodes.literal(text=m.group(1) or m.group(2)))
        pos = m.end()
    if pos < len(text):
        out.append(nodes.Text(text[pos:]))
    return out


def _entry(*children: nodes.Node) -> nodes.entry:
    entry = nodes.entry()
    entry += nodes.paragraph("", "", *children)
    return entry


def _table(rows: list[schema_rows.FieldRow], refs: dict[str, str]) -> nodes.table:
    table = nodes.table(classes=["lvmdo-study-fields"])
    group = nodes.tgroup(cols=len(COLUMNS))
    table += group
    for _, width in COLUMNS:
        group += nodes.colspec(colwidth=width)
    head = nodes.thead()
    group += head
    hrow = nodes.row()
    for name, _ in COLUMNS:
        hrow += _entry(nodes.Text(name))
    head += hrow
    body = nodes.tbody()
    group += body
    for r in rows:
        row = nodes.row()
        row += _entry(nodes.literal(text=r.name))
        row += _entry(nodes.Text(r.type))
        row += _entry(nodes.Text(r.unit))
        row += _entry(nodes.Text(r.allowed))
        row += _entry(nodes.Text(r.default))
        desc = _inline(r.description)
        if r.table:
            ref = nodes.reference("", "", nodes.literal(text=r.table), refid=refs[r.table])
            desc += [nodes.Text("; see " if desc else "see "), ref]
        row += _entry(*desc)
        body += row
    return table


class StudyReference(SphinxDirective):
    """``.. lvmdo-study-reference::`` (no arguments): every table and field of a study file."""

    has_content = False

    def run(self) -> list[nodes.Node]:
        secs = schema_rows.sections()
        refs = {s.header: nodes.make_id("study-table-" + (s.path or "top")) for s in secs}
        n_fields = sum(len(s.rows) for s in secs)
        intro = nodes.paragraph(text=f"{len(secs)} tables, {n_fields} fields, generated from "
                                     "lvmdo.study.schema.Study when this page was built.")
        out: list[nodes.Node] = [intro]
        for s in secs:
            section = nodes.section(ids=[refs[s.header]])
            section += nodes.title("", "", nodes.literal(text=s.header))
            for para in (p for p in s.doc.split("\n\n") if p.strip()):
                section += nodes.paragraph("", "", *_inline(" ".join(para.split())))
            section += _table(s.rows, refs)
            out.append(section)
        return out


def setup(app):
    app.add_directive("lvmdo-study-reference", StudyReference)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
