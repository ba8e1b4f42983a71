"""A sweep's progress line: impedance.studies.sweeps.progress."""

from __future__ import annotations

import io

from impedance.studies.sweeps import SweepProgress, progress_line


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_one_line_per_run_when_not_a_terminal():
    stream = io.StringIO()
    show = progress_line(stream)
    show(SweepProgress(done=3, total=4, skipped=1, ran=2, failed=1, elapsed_s=60.0))
    show(SweepProgress(done=4, total=4, skipped=1, ran=3, failed=1, elapsed_s=90.0))
    lines = stream.getvalue().splitlines()
    assert lines[0] == (
        "[" + "#" * 18 + "." * 6 + "] 3/4 runs, 1 incomplete, 2.0 runs/min, ETA 0m30s"
    )
    assert lines[1].startswith("[" + "#" * 24 + "] 4/4 runs")
    assert lines[1].endswith("ETA 0m00s")


def test_redrawn_in_place_on_a_terminal():
    stream = _Terminal()
    show = progress_line(stream)
    show(SweepProgress(1, 2, 0, 1, 0, 10.0))
    assert stream.getvalue().startswith("\r[")
    assert not stream.getvalue().endswith("\n")
    show(SweepProgress(2, 2, 0, 2, 0, 20.0))
    assert stream.getvalue().endswith("\n")  # the last one ends the line


def test_no_rate_yet_has_no_eta():
    stream = io.StringIO()
    progress_line(stream)(SweepProgress(2, 5, 2, 0, 0, 0.0))
    assert stream.getvalue().rstrip().endswith("0.0 runs/min, ETA --")
