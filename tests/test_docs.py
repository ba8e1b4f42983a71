"""The README and the documentation pages: the README stays short and keeps the
quick start, and every relative link of README.md, CHANGELOG.md and docs/*.md
points at a file that exists (and, for a link to a heading, at a heading that
exists), so the pages read the same on GitHub and on the site.

Building the site itself (``make docs``, warnings as errors) is ``.ci/run``'s job.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
README_MAX_LINES = 250
PAGES = sorted([README, ROOT / "CHANGELOG.md", *(ROOT / "docs").glob("*.md")])

FENCE = re.compile(r"^(```|~~~)")
INLINE_CODE = re.compile(r"`[^`\n]*`")
# [text](target) and ![alt](target); a target has no spaces (an optional "title" ends it).
LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")


def prose_lines(text: str, *, keep_code: bool = False) -> list[str]:
    """The lines outside fenced code blocks, inline code removed unless ``keep_code``."""
    lines, fenced = [], False
    for line in text.splitlines():
        if FENCE.match(line.lstrip()):
            fenced = not fenced
            continue
        if not fenced:
            lines.append(line if keep_code else INLINE_CODE.sub("", line))
    return lines


def links(path: Path) -> list[str]:
    """Every link target of a Markdown file, outside code."""
    return [
        m.group(1) for line in prose_lines(path.read_text("utf-8")) for m in LINK.finditer(line)
    ]


def is_relative(target: str) -> bool:
    return not re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", target) and not target.startswith("//")


def slug(title: str) -> str:
    """GitHub's anchor for a heading (MyST's ``myst_heading_anchors`` makes the same)."""
    text = re.sub(r"`|\*\*|\*|_(?=\W)|(?<=\W)_", "", title).strip().lower()
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)  # a link in a heading: its text
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(path: Path) -> set[str]:
    """The anchors of a Markdown file's headings, repeated ones numbered as GitHub does."""
    seen: dict[str, int] = {}
    out = set()
    for line in prose_lines(path.read_text("utf-8"), keep_code=True):
        m = HEADING.match(line)
        if not m:
            continue
        base = slug(m.group(2))
        n = seen.get(base, 0)
        seen[base] = n + 1
        out.add(base if n == 0 else f"{base}-{n}")
    return out


def broken_links(path: Path) -> list[str]:
    """The relative links of ``path`` that point at no file, or at no heading of it."""
    broken = []
    for target in links(path):
        if not is_relative(target):
            continue
        file_part, _, anchor = target.partition("#")
        resolved = (path.parent / file_part).resolve() if file_part else path
        if not resolved.exists():
            broken.append(f"{target} (no file {resolved})")
        elif anchor and resolved.suffix == ".md" and anchor not in anchors(resolved):
            broken.append(f"{target} (no heading #{anchor} in {resolved.name})")
    return broken


def test_readme_is_short():
    lines = README.read_text("utf-8").splitlines()
    assert len(lines) <= README_MAX_LINES, (
        f"README.md has {len(lines)} lines, over {README_MAX_LINES}: move detail into docs/"
    )


def test_readme_quick_start_has_make_paper_and_make_test():
    """The quick start is one code block with the two commands, `make test` literally."""
    text = README.read_text("utf-8")
    blocks = re.findall(r"^```[a-z]*\n(.*?)^```", text, flags=re.S | re.M)
    commands = [
        [line.split("#")[0].strip() for line in block.splitlines() if line.strip()]
        for block in blocks
    ]
    assert ["make paper", "make test"] in commands, commands


@pytest.mark.parametrize("path", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_point_at_existing_files(path):
    assert path.exists()
    assert broken_links(path) == []


def test_link_check_finds_a_broken_link(tmp_path):
    """The check itself: a missing file, a missing heading and a link in code."""
    (tmp_path / "other.md").write_text("# Other\n\n## A heading: with `code`\n", "utf-8")
    page = tmp_path / "page.md"
    page.write_text(
        "# Page\n\n[ok](other.md#a-heading-with-code) [web](https://example.org/x.md)\n"
        "[gone](missing.md) ![img](figures/none.png) [bad anchor](other.md#nowhere)\n"
        "[here](#page) `[not a link](nowhere.md)`\n\n```\n[not either](nowhere.md)\n```\n",
        "utf-8",
    )
    broken = broken_links(page)
    assert [b.split(" ")[0] for b in broken] == [
        "missing.md",
        "figures/none.png",
        "other.md#nowhere",
    ]


def test_slug_matches_github():
    assert slug("The sampled mode's holds") == "the-sampled-modes-holds"
    assert slug("The disturbance (Figs. 5–7)") == "the-disturbance-figs-57"
    assert (
        slug("The controller in a real loop: `step`, safety, 1 kHz, MuJoCo")
        == "the-controller-in-a-real-loop-step-safety-1-khz-mujoco"
    )
    assert slug("Eqs. (5), (6) and (24)") == "eqs-5-6-and-24"
