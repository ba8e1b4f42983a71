"""``make bench`` writes the benchmark page: each script's tables go between
its section's markers in docs/benchmark.md, and nothing else on the page
changes."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from benchmarks.page import PAGE, publish, table

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def test_publish_replaces_its_section_only(tmp_path, capsys):
    page = tmp_path / "page.md"
    page.write_text(
        "intro\n<!-- bench:a -->\nold a\n<!-- /bench:a -->\nmiddle\n"
        "<!-- bench:b -->\nold b\n<!-- /bench:b -->\nend\n"
    )
    publish("a", table(["what", "time"], [("run", "1.0 s")]), page=page)
    text = page.read_text()
    assert "old a" not in text
    assert "| run | 1.0 s |" in text
    assert "*Measured by `make bench` on " in text
    assert text.startswith("intro\n<!-- bench:a -->\n")
    assert text.endswith("middle\n<!-- bench:b -->\nold b\n<!-- /bench:b -->\nend\n")
    assert "| run | 1.0 s |" in capsys.readouterr().out
    before = page.read_text()
    publish("b", ["new b"], page=page, write=False)  # print only
    assert page.read_text() == before


def test_a_section_without_markers_is_an_error(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("no markers here\n")
    with pytest.raises(SystemExit, match=r"bench:missing"):
        publish("missing", ["x"], page=page)
    assert page.read_text() == "no markers here\n"


def test_every_section_a_benchmark_publishes_has_its_place_on_the_page():
    sections = set()
    for script in BENCHMARKS.glob("bench_*.py"):
        sections |= set(re.findall(r'publish\(\s*"([a-z_-]+)"', script.read_text()))
    assert {"paper", "contact", "cli", "outputs"} <= sections
    text = PAGE.read_text()
    for name in sorted(sections):
        assert text.count(f"<!-- bench:{name} -->") == 1, name
        assert text.count(f"<!-- /bench:{name} -->") == 1, name
