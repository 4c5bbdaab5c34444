"""Terminal output: per-iteration progress lines and the final summary tables (rich)."""
from __future__ import annotations

import sys

from rich.console import Console
from rich.table import Table

_err = Console(stderr=True, highlight=False)


def progress_printer():
    """A callback for driver iterations: prints iteration, objective, infeasibility, step."""
    state = {"header": False}

    def show(info: dict) -> None:
        if not state["header"]:
            _err.print("[bold] iter     objective      inf_pr      inf_du    step[/bold]")
            state["header"] = True
        nan = float("nan")
        _err.print(f"{info.get('iteration', 0):5d}  {info.get('objective', nan):12.6g}  "
                   f"{info.get('inf_pr', nan):10.3e}  {info.get('inf_du', nan):10.3e}  {info.get('step', nan):6.3g}")

    return show


def print_summary(result) -> None:
    console = Console(file=sys.stderr, highlight=False, width=max(Console(file=sys.stderr).width, 140))
    for title, columns, rows in result.data.get("tables", []):
        table = Table(title=title, title_justify="left")
        for c in columns:
            table.add_column(c, justify="right")
        for row in rows:
            table.add_row(*[f"{v:.6g}" if isinstance(v, float) else str(v) for v in row])
        console.print(table)
    status = result.status
    style = "green" if result.converged else "bold red"
    label = status.upper().replace("_", " ")
    console.print(f"status: [{style}]{label}[/{style}]")


def format_catalog(sections) -> str:
    """Plain text of ``lvmdo list``: per section (title, how a study uses it, entries) one line an entry."""
    lines = []
    for title, usage, entries in sections:
        lines.append(f"{title} ({usage}):")
        w = max((len(e.name) for e in entries), default=0)
        k = max((len(e.kind) for e in entries), default=0)
        lines += [f"  {e.name:<{w}}  {e.kind:<{k}}  {e.description}".rstrip() for e in entries]
        lines.append("")
    return "\n".join(lines).rstrip()
