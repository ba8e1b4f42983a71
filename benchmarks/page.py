"""The benchmark page's measured tables, written by the benchmarks themselves.

``docs/benchmark.md`` holds the prose (what is measured, why it costs what it
costs); each benchmark script's numbers go between a pair of markers::

    <!-- bench:NAME -->
    ... replaced by the last run of the script ...
    <!-- /bench:NAME -->

:func:`publish` prints a section's Markdown and replaces the text between its
markers with it, headed by the machine and the date of the run, so that
``make bench`` leaves the page saying what this checkout measures here. A
page without the section's markers is an error (the prose decides where a
table goes, not the script).
"""

from __future__ import annotations

import datetime as _dt
import os
import platform
import re
from collections.abc import Sequence
from pathlib import Path

__all__ = ["PAGE", "machine", "publish", "table"]

PAGE = Path(__file__).resolve().parents[1] / "docs" / "benchmark.md"


def machine() -> str:
    """The CPU model, its count of logical CPUs and the date: what a number was measured on."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} logical CPUs, {_dt.date.today().isoformat()}"


def table(header: Sequence[str], rows: Sequence[Sequence[object]], align: str = "") -> list[str]:
    """A Markdown table: ``align`` one character a column (``l`` or ``r``;
    default: the first left, the others right)."""
    align = align or "l" + "r" * (len(header) - 1)
    rule = "|".join("---" if a == "l" else "---:" for a in align)
    lines = ["| " + " | ".join(header) + " |", f"|{rule}|"]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return lines


def publish(section: str, lines: Sequence[str], *, write: bool = True, page: Path = PAGE) -> str:
    """Print ``lines`` (Markdown) and, with ``write``, put them in ``page``
    between the markers of ``section``, under a line naming the machine.
    Returns the new page text (the old one when not written). Raises
    ``SystemExit`` naming the section when the page lacks its markers."""
    body = "\n".join(lines).strip("\n")
    print(body)
    text = page.read_text(encoding="utf-8")
    if not write:
        return text
    start, end = f"<!-- bench:{section} -->", f"<!-- /bench:{section} -->"
    pattern = re.compile(re.escape(start) + r"\n.*?" + re.escape(end), re.DOTALL)
    if len(pattern.findall(text)) != 1:
        raise SystemExit(
            f"{page}: no single pair of markers {start} ... {end}; add them where the "
            f"{section!r} table belongs"
        )
    block = f"{start}\n*Measured by `make bench` on {machine()}.*\n\n{body}\n{end}"
    text = pattern.sub(lambda _: block, text)
    page.write_text(text, encoding="utf-8")
    return text
