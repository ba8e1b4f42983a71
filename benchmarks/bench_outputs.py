"""Benchmark of what a run costs beyond the simulation: the command line's time
against a Python script's, and the size of what it writes.

Prints, measured in one run on this machine (each call a fresh process, the
calls interleaved so that drifting machine load affects them alike, medians):

1. ``impedance run SCENARIO`` (default outputs: the result and its PNG figures)
   and ``impedance run SCENARIO --figures none`` against a script that imports
   the package and calls ``impedance.simulate`` on the same scenario, and the
   ratio of the command's time to the script's (target <= 2 on ``panda_plane``);
2. the sizes of a run's folder: the result archive, the figures, the CSV (only
   with ``--csv``) and the HTML player (only with ``--html``), for the Panda
   (``panda_plane``) and the UR5 (``ur5_plane``); target: each player <= 3 MB
   with its meshes.

Both tables go into ``docs/benchmark.md`` (section ``outputs``, :mod:`page`)
unless ``--no-page``.

Usage: ``make bench`` or ``.venv/bin/python benchmarks/bench_outputs.py
[--repeats N] [--scenario NAME] [--no-page]``.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from page import publish, table

BIN = Path(sys.executable).parent
MB = 1e6
RATIO_TARGET = 2.0
PLAYER_TARGET_MB = 3.0


def _timed(argv: list[str]) -> float:
    """Wall time [s] of one fresh process running ``argv`` (which must succeed)."""
    start = time.perf_counter()
    proc = subprocess.run(argv, capture_output=True, text=True, check=False, timeout=900)
    elapsed = time.perf_counter() - start
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} failed:\n{proc.stderr}")
    return elapsed


def command_times(scenario: str, repeats: int, folder: Path) -> dict[str, float]:
    """Median wall time [s] of the script and of the two commands."""
    script = f"import impedance; impedance.simulate(impedance.load_scenario({scenario!r}))"
    impedance = str(BIN / "impedance")
    calls = {
        "python script: impedance.simulate": [sys.executable, "-c", script],
        "impedance run (PNG figures)": [
            impedance, "run", scenario, "--out", str(folder / "png"), "--force",
        ],
        "impedance run --figures none": [
            impedance, "run", scenario, "--out", str(folder / "none"), "--force",
            "--figures", "none",
        ],
    }  # fmt: skip
    times: dict[str, list[float]] = {name: [] for name in calls}
    for _ in range(repeats):
        for name, argv in calls.items():
            times[name].append(_timed(argv))
    return {name: statistics.median(ts) for name, ts in times.items()}


def folder_sizes(scenario: str, folder: Path) -> dict[str, float]:
    """Sizes [MB] of what ``impedance run SCENARIO --html --csv`` writes."""
    out = folder / f"sizes-{scenario}"
    _timed(
        [str(BIN / "impedance"), "run", scenario, "--out", str(out), "--force", "--html", "--csv"]
    )
    files = {p.name: p.stat().st_size / MB for p in out.iterdir()}
    return {
        "result archive (result.npz + meta.json)": files["result.npz"] + files["meta.json"],
        "figures (PNG)": sum(v for k, v in files.items() if k.endswith(".png")),
        "CSV (--csv only)": files["result.csv"],
        "player (--html only)": files["playback.html"],
        "folder by default": sum(
            v for k, v in files.items() if k.endswith(".png") or k in ("result.npz", "meta.json")
        ),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="calls per timing (median)")
    parser.add_argument("--scenario", default="panda_plane", help="scenario of the timings")
    parser.add_argument("--no-page", action="store_true", help="print only (leave the page)")
    args = parser.parse_args(argv)

    with tempfile.TemporaryDirectory(prefix="bench-outputs-") as tmp:
        folder = Path(tmp)
        times = command_times(args.scenario, args.repeats, folder)
        sizes = {name: folder_sizes(name, folder) for name in ("panda_plane", "ur5_plane")}

    script = times["python script: impedance.simulate"]
    ratio = times["impedance run (PNG figures)"] / script
    players = {name: s["player (--html only)"] for name, s in sizes.items()}
    worst = max(players.values())
    lines = [
        f"`{args.scenario}`, each call a new process, interleaved, median of {args.repeats}:",
        "",
        *table(
            ["call", "wall [s]", "ratio to the script"],
            [(name, f"{wall:.2f}", f"{wall / script:.2f}") for name, wall in times.items()],
        ),
        "",
        f"`impedance run` / script: **{ratio:.2f}** (target <= {RATIO_TARGET:g}: "
        f"{'met' if ratio <= RATIO_TARGET else 'NOT met'}).",
        "",
        "What a run writes [MB] (`impedance run NAME --html --csv`; the default writes the "
        "archive and the PNGs):",
        "",
        *table(
            ["file", *sizes],
            [
                (row, *(f"{sizes[name][row]:.2f}" for name in sizes))
                for row in next(iter(sizes.values()))
            ],
        ),
        "",
        f"Largest player: **{worst:.2f} MB** (target <= {PLAYER_TARGET_MB:g} MB: "
        f"{'met' if worst <= PLAYER_TARGET_MB else 'NOT met'}).",
    ]
    publish("outputs", lines, write=not args.no_page)
    return 0


if __name__ == "__main__":
    sys.exit(main())
