"""``report.html``: one self-contained page per run directory, beside ``report.md``.

The page holds everything a reader needs without the run directory: figures embedded as
base64 PNG, the report's tables, the solver status (a red **NOT CONVERGED** banner with the
status, message and largest constraint violation when the run did not converge), the study
file the run recorded (``study.toml``) and links to the run's other files (the N2 diagram when
the run wrote one, the CSV/xlsx tables), which are relative and work when the page sits in its
run directory.

Interface (generic over sections; every study kind uses it the same way)

* :class:`Section` ``(title, html, id=None)`` — one titled block of the page (already HTML).
* :func:`markdown_sections` ``(md_text, base_dir)`` — a kind's ``report.md`` split at its
  ``## `` headings into sections (CommonMark + GFM tables via markdown-it, which rich already
  depends on); ``![alt](plots/x.png)`` images become ``data:`` URIs read from ``base_dir``.
  Text before the first ``## `` (title, banner, description) is the page header.
* :func:`status_section`, :func:`inputs_section`, :func:`files_section` — the parts every
  run has, from ``summary.json``'s dict and the run directory.
* :func:`table_section` ``(title, columns, rows)`` — a section from rows, for kinds whose data
  is not in their markdown (e.g. a DOE case table).
* :func:`render_page` ``(title, sections) -> str`` and :func:`write_html_report`
  ``(run_dir, summary, extra_sections=()) -> Path``: status + the markdown's sections +
  ``extra_sections`` + inputs + files, written to ``run_dir/report.html``.

A kind's ``write_report`` calls :func:`write_html_report` after writing ``report.md`` (and its
plots); a later kind adds what its markdown lacks through ``extra_sections``.  No matplotlib.
"""
from __future__ import annotations

import base64
import html
import re
from dataclasses import dataclass
from pathlib import Path

from markdown_it import MarkdownIt

from lvmdo.writers import finite_number as _num

__all__ = ["Section", "markdown_sections", "status_section", "inputs_section", "files_section",
           "table_section", "render_page", "write_html_report"]

_MIME = {".png": "image/png", ".svg": "image/svg+xml", ".jpg": "image/jpeg", ".jpeg": "image/jpeg"}


@dataclass
class Section:
    title: str
    html: str
    id: str | None = None

    @property
    def anchor(self) -> str:
        return self.id or re.sub(r"[^a-z0-9]+", "-", self.title.lower()).strip("-") or "section"


def _markdown(base_dir: Path):
    md = MarkdownIt("commonmark").enable("table")

    def image(renderer, tokens, idx, options, env):
        tok = tokens[idx]
        src = tok.attrs.get("src", "")
        alt = html.escape(renderer.renderInlineAsText(tok.children or [], options, env))
        return _figure(base_dir, str(src), alt)

    md.add_render_rule("image", image)
    return md


def _figure(base_dir: Path, src: str, alt: str) -> str:
    """An ``<img>`` with the file embedded; a visible error (and no image) if it is missing."""
    if src.startswith(("data:", "http://", "https://")):
        return f'<img src="{html.escape(src)}" alt="{alt}">'
    path = Path(base_dir) / src
    mime = _MIME.get(path.suffix.lower())
    try:
        data = path.read_bytes()
    except OSError:
        return f'<span class="missing">missing figure: {html.escape(src)}</span>'
    if mime is None:
        return f'<a href="{html.escape(src)}">{alt or html.escape(src)}</a>'
    b64 = base64.b64encode(data).decode("ascii")
    return f'<img src="data:{mime};base64,{b64}" alt="{alt}" title="{alt}" loading="eager">'


def markdown_sections(md_text: str, base_dir) -> tuple[str, list[Section]]:
    """``(header_html, sections)`` of a markdown report split at ``## `` headings."""
    md = _markdown(Path(base_dir))
    parts = re.split(r"^## +(.+?)\s*$", md_text, flags=re.M)
    header = md.render(parts[0])
    sections = [Section(title.strip(), md.render(body)) for title, body in zip(parts[1::2], parts[2::2])]
    return header, sections




def status_section(summary: dict) -> Section:
    """Status banner: green for optimal/acceptable, red NOT CONVERGED otherwise (with the
    optimizer's message, iterations and largest constraint violation when recorded)."""
    status = str(summary.get("status", "unknown"))
    ok = status in ("optimal", "acceptable")
    nlp = summary.get("nlp") if isinstance(summary.get("nlp"), dict) else {}
    rows = [("status", status)]
    for key, label in (("iterations", "iterations"), ("max_violation", "max constraint violation"),
                       ("message", "message"), ("wall_time", "solve wall time [s]")):
        v = nlp.get(key, summary.get(key))
        if v is not None and v != "":
            rows.append((label, f"{v:.6g}" if _num(v) is not None and not isinstance(v, int) else str(v)))
    errors = summary.get("report_errors") or []
    label = status.upper().replace("_", " ")
    if not ok:
        label = f"NOT CONVERGED — status {status}" if status != "failed" else "FAILED — status failed"
    cls = "ok" if ok else "bad"
    body = [f'<div class="banner {cls}" id="status-banner">{html.escape(label)}</div>',
            "<table class=\"kv\">" + "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>"
                                             for k, v in rows) + "</table>"]
    for err in errors:
        body.append(f'<div class="banner bad">report incomplete: {html.escape(str(err))}</div>')
    return Section("Solver status", "\n".join(body), id="status")


def table_section(title: str, columns, rows, fmt: str = ".6g", id: str | None = None) -> Section:
    def cell(v):
        return format(float(v), fmt) if isinstance(v, float) else str(v)

    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in columns)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(cell(v))}</td>" for v in row) + "</tr>" for row in rows)
    return Section(title, f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>", id=id)


def inputs_section(run_dir) -> Section:
    """The study file recorded in the run directory (resolved: base merged, overrides applied)."""
    path = Path(run_dir) / "study.toml"
    if path.is_file():
        text = path.read_text(encoding="utf-8")
        n = len(text.splitlines())
        body = f'<p>Recorded as <a href="study.toml">study.toml</a>; rerun with <code>lvmdo run study.toml</code>.</p>' \
               f"<details><summary>study.toml ({n} lines)</summary><pre>{html.escape(text)}</pre></details>"
    else:
        body = "<p>This run directory has no <code>study.toml</code>.</p>"
    return Section("Study inputs", body, id="study-inputs")


def _n2_files(run_dir: Path) -> list[Path]:
    return sorted(p for p in run_dir.rglob("*.html") if "n2" in p.name.lower())


def files_section(run_dir) -> Section:
    """Links to the N2 diagram (if the run wrote one) and the run's data files."""
    run_dir = Path(run_dir)
    items = []
    n2 = _n2_files(run_dir)
    for p in n2:
        rel = p.relative_to(run_dir).as_posix()
        items.append(f'<li><a class="n2" href="{html.escape(rel)}">N2 diagram ({html.escape(rel)})</a></li>')
    if not n2:
        items.append("<li>no N2 diagram in this run (<code>lvmdo n2 STUDY</code> writes one)</li>")
    for p in sorted(run_dir.iterdir()):
        if p.is_file() and p.suffix in (".json", ".csv", ".xlsx", ".md", ".toml", ".db"):
            items.append(f'<li><a href="{html.escape(p.name)}">{html.escape(p.name)}</a></li>')
    return Section("Run directory", "<ul>" + "".join(items) + "</ul>", id="run-directory")


_CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;margin:0;color:#1b1f24;background:#fff}
main{max-width:1100px;margin:0 auto;padding:1em 2em 3em}
nav{background:#f3f4f6;padding:.5em 2em;font-size:.9em;position:sticky;top:0;border-bottom:1px solid #ddd}
nav a{margin-right:1.1em;color:#1f4e9c;text-decoration:none}
h1{font-size:1.6em}h2{border-bottom:1px solid #ddd;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.88em}
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:right}th{background:#f3f4f6}
td:first-child,th:first-child{text-align:left}
img{max-width:100%;height:auto;display:block;margin:.5em 0;border:1px solid #eee}
pre{background:#f6f8fa;padding:.8em;overflow:auto;font-size:.85em}
code{background:#f3f4f6;padding:0 .2em}
blockquote{border-left:4px solid #c62828;margin:0;padding:.2em 1em;background:#fdecea}
.banner{padding:.6em 1em;font-weight:bold;font-size:1.1em;border-radius:4px;margin:.4em 0}
.banner.ok{background:#e6f4ea;color:#1e6b34}.banner.bad{background:#fdecea;color:#b71c1c}
.missing{color:#b71c1c;font-weight:bold}
table.kv td{text-align:left}
"""


def render_page(title: str, sections, header_html: str = "") -> str:
    nav = "".join(f'<a href="#{s.anchor}">{html.escape(s.title)}</a>' for s in sections)
    body = "\n".join(f'<section id="{s.anchor}"><h2>{html.escape(s.title)}</h2>\n{s.html}\n</section>'
                     for s in sections)
    head = header_html or f"<h1>{html.escape(title)}</h1>"
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{html.escape(title)}</title><style>{_CSS}</style></head>\n"
            f"<body><nav>{nav}</nav><main>\n{head}\n{body}\n</main></body></html>\n")


def write_html_report(run_dir, summary: dict, extra_sections=(), title: str | None = None) -> Path:
    """Write ``run_dir/report.html`` from ``report.md``, ``summary`` and the run directory."""
    run_dir = Path(run_dir)
    md_path = run_dir / "report.md"
    header, sections = ("", [])
    if md_path.is_file():
        header, sections = markdown_sections(md_path.read_text(encoding="utf-8"), run_dir)
    title = title or f"lvmdo {summary.get('kind', '')} study {summary.get('study', run_dir.name)}".replace("  ", " ")
    page = render_page(title, [status_section(summary), *sections, *extra_sections, inputs_section(run_dir),
                               files_section(run_dir)], header)
    path = run_dir / "report.html"
    path.write_text(page, encoding="utf-8")
    return path
