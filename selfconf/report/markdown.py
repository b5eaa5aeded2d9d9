"""Markdown of the report, at the bottom of ``selfconf.report``: cells, rows, tables and the
``thesis / reproduced (difference)`` comparison cell. Imports nothing of the report but
:func:`~selfconf.report.claims.rel_diff`, so every chapter's verdicts and the report itself can
use it without an import circle.
"""

from __future__ import annotations

from pathlib import Path

from selfconf.report.claims import rel_diff

DASH = "–"


def fmt_value(x: float | None) -> str:
    """A reproduced value: 4 significant digits; ``None`` -> '–'."""
    return DASH if x is None else f"{x:.4g}"


def fmt_thesis(x, nested: bool = False) -> str:
    """A thesis value (number, list or mapping) written compactly, numbers as transcribed."""
    if isinstance(x, dict):
        body = ", ".join(f"{k}: {fmt_thesis(v, nested=True)}" for k, v in x.items())
        return f"{{{body}}}" if nested else body
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(fmt_thesis(v, nested=True) for v in x) + "]"
    if x is None:
        return DASH
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return str(x)
    return str(x) if isinstance(x, int) else f"{x:.6g}"


def compare(thesis: float | None, reproduced: float | None, points: bool = False) -> str:
    """``thesis / reproduced (difference)``: relative difference in %, or, with ``points``, the
    difference in percentage points (for cells that are themselves percentages)."""
    if thesis is None and reproduced is None:
        return DASH
    text = f"{fmt_thesis(thesis)} / {fmt_value(reproduced)}"
    if thesis is None or reproduced is None:
        return text
    if points:
        return f"{text} ({reproduced - thesis:+.1f} pp)"
    if thesis == 0:
        return text
    return f"{text} ({100.0 * rel_diff(reproduced, thesis):+.1f}%)"


def cell(text: object) -> str:
    """A Markdown table cell: '|' escaped, line breaks folded."""
    return " ".join(str(text).split()).replace("|", "\\|")


def row(cells) -> str:
    return "| " + " | ".join(cell(c) for c in cells) + " |"


def table(header, rows) -> list[str]:
    return [row(header), "|" + "---|" * len(header), *(row(r) for r in rows)]


def display_path(path: str | Path) -> str:
    """A path as printed in the report: relative (to the working directory) or its bare name."""
    path = Path(path)
    if not path.is_absolute():
        return path.as_posix()
    try:
        return path.relative_to(Path.cwd()).as_posix()
    except ValueError:
        return path.name
