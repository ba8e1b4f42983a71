"""Peak |τ|/limit per joint of every bundled Panda and UR5 scenario under each of
the three controllers (issue #22): do the real arms' runs stay within their
actuators' effort limits?

Runs each scenario as shipped (its actuators saturating at the URDF's effort
limits, ``limits.torque = "model"``) with ``controller.kind`` set to
``adaptive``, ``classical`` and ``force-tracking``, and writes:

* ``benchmarks/saturation_peaks.json``: per run, the saturation record's
  ``peak`` (``max |τ_commanded| / limit`` per joint over the samples), its
  ``fraction`` saturated, and whether the run completed;
* the Markdown table of ``docs/real-arms.md`` between the markers
  ``<!-- saturation-table -->`` and ``<!-- /saturation-table -->``
  (:func:`render`, which ``tests/results/test_saturation_table.py`` checks
  against the JSON).

Usage: ``.venv/bin/python benchmarks/saturation_table.py [--no-page]`` (about a
minute: 15 runs).
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
RECORD = ROOT / "benchmarks" / "saturation_peaks.json"
PAGE = ROOT / "docs" / "real-arms.md"
CONTROLLERS = ("adaptive", "classical", "force-tracking")
ARMS = ("panda_", "ur5_")
"""The prefixes of the bundled scenarios of the Panda and the UR5."""


def scenarios() -> list[str]:
    """Every bundled scenario of the Panda and the UR5, sorted."""
    from impedance.resources import bundled_scenarios

    return sorted(name for name in bundled_scenarios() if name.startswith(ARMS))


MARKERS = ("<!-- saturation-table -->", "<!-- /saturation-table -->")


def measure() -> list[dict[str, Any]]:
    """Every run's peak ratios and saturated fractions per joint."""
    import impedance
    from impedance.results.saturation import saturation_of

    rows = []
    for name in scenarios():
        for kind in CONTROLLERS:
            scenario = impedance.load_scenario(name).with_overrides({"controller.kind": kind})
            try:
                result = impedance.simulate(scenario)
            except impedance.SimulationError as exc:
                if exc.result is None:
                    raise
                result = exc.result
            record = saturation_of(result)
            assert record is not None
            assert record.effort_limit is not None
            rows.append(
                {
                    "scenario": name,
                    "controller": kind,
                    "complete": result.complete,
                    "effort_limit": record.effort_limit,
                    "peak": record.peak,
                    "fraction": record.fraction,
                }
            )
            print(f"{name} {kind}: peak {max(p for p in record.peak if p is not None):.3f}")
    return rows


def render(rows: list[dict[str, Any]]) -> str:
    """The Markdown table: a row per scenario and controller, the peak ratio of
    each joint (two decimals; above 1.00 the actuator saturated, marked ``*``)."""
    width = max(len(row["peak"]) for row in rows)
    head = ["scenario", "controller", *(f"j{j + 1}" for j in range(width)), "saturated"]
    lines = ["| " + " | ".join(head) + " |", "|---|---|" + "---:|" * width + "---|"]
    for row in rows:
        cells = [f"{p:.2f}{'*' if p > 1.0 else ''}" for p in row["peak"]]
        cells += [""] * (width - len(cells))
        saturated = [f"j{j + 1} {100 * x:.3g} %" for j, x in enumerate(row["fraction"]) if x > 0]
        label = row["controller"] + ("" if row["complete"] else " (incomplete)")
        lines.append(
            f"| {row['scenario']} | {label} | "
            + " | ".join(cells)
            + f" | {', '.join(saturated) or 'no'} |"
        )
    return "\n".join(lines)


def write_page(table: str) -> None:
    text = PAGE.read_text(encoding="utf-8")
    start, end = MARKERS
    pattern = re.compile(re.escape(start) + ".*?" + re.escape(end), re.S)
    if not pattern.search(text):
        raise SystemExit(f"{PAGE}: no {start} ... {end} section")
    PAGE.write_text(pattern.sub(lambda _: f"{start}\n{table}\n{end}", text), encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-page", action="store_true", help="print only (leave the files)")
    args = parser.parse_args(argv)
    rows = measure()
    table = render(rows)
    print(table)
    if not args.no_page:
        RECORD.write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")
        write_page(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
