"""Tables of Metrics (impedance.results.tables): the column registry, the
Markdown renderer, run and comparison tables, the CSV writer."""

from __future__ import annotations

import csv
import dataclasses
import errno
import json
import math
import os

import numpy as np
import pytest

from impedance.errors import InvalidInputError, OutputError
from impedance.results import (
    COLUMNS,
    COMPARE_COLUMNS,
    RUN_COLUMNS,
    Metrics,
    metrics_table,
    render_markdown,
    rows_table,
    write_csv,
)
from impedance.results.contact_metrics import CONTACT_COLUMNS
from tests.support.metrics_csv import read_metrics_csv
from tests.support.result_factory import make_result


def cells_of(table: str) -> list[list[str]]:
    return [[c.strip() for c in line.strip("|").split(" | ")] for line in table.splitlines()]


def test_metrics_table():
    ok = make_result(n_samples=2001).metrics()
    bad = make_result(n_samples=50, e=np.full((50, 2), 0.01)).metrics()
    table = metrics_table({"paper": ok, "no|settle": bad}, width=None)
    lines = table.splitlines()
    assert len(lines) == 4
    assert not table.endswith("\n")
    cells = [line.strip("|").split(" | ") for line in lines]
    assert all(line.startswith("| ") and line.endswith(" |") for line in (lines[0], *lines[2:]))
    assert set(lines[1]) <= {"|", "-", ":"}
    n_cols = len(cells[0])
    assert lines[1].count("|") == n_cols + 1
    # escaped pipes do not count as cell separators
    assert all(line.replace("\\|", "").count("|") == n_cols + 1 for line in lines)
    header = cells[0]
    assert header[0].strip() == "run"
    assert any("[mm]" in h for h in header)
    assert any("[N]" in h for h in header)
    assert any("[N m]" in h for h in header)
    assert any("[s]" in h for h in header)
    assert [h.strip() for h in header] == [
        "run",
        "window [s]",
        *(COLUMNS[key].header for key in RUN_COLUMNS),
    ]
    row = dict(zip((h.strip() for h in header), (c.strip() for c in cells[2]), strict=True))
    assert row["run"] == "paper"
    assert row["window [s]"] == "5–10"
    assert row["‖e‖ max, whole run [mm]"] == "14.14"  # 10 mm * sqrt(2), at t = 0
    assert row["‖e‖ max, window [mm]"] == f"{10 * math.sqrt(2) * math.exp(-5.0):.4g}"  # at t = 5 s
    assert row["τ max per joint, whole run [N m]"] == "1, 2"  # at t = 0
    # |cos t| over 5-10 s peaks at t = 2π: j + 1 again
    assert row["τ max per joint, window [N m]"] == "1, 2"
    assert row["‖f_d − f‖ max, whole run [N]"] == f"{150 * 0.01 * math.sqrt(2):.4g}"
    assert row["‖f_d − f‖ max, window [N]"] == f"{150 * 0.01 * math.sqrt(2) * math.exp(-5):.4g}"
    assert row["‖e‖ at the end [mm]"] == f"{10 * math.sqrt(2) * math.exp(-10.0):.4g}"
    assert row["settling time, whole run [s]"] == f"{math.log(10 * math.sqrt(2)):.4g}"
    assert lines[3].startswith("| no\\|settle |")
    assert "never" in lines[3]


def test_metrics_table_empty_and_bad_rows():
    assert len(metrics_table({}).splitlines()) == 2  # nothing to turn on its side
    with pytest.raises(InvalidInputError, match="row 'x'"):
        metrics_table({"x": {"position_error_max_window": 1.0}})


def test_compare_columns_with_a_controller_label():
    runs = {c: make_result(n_samples=201, controller=c) for c in ("adaptive", "classical")}
    table = metrics_table(
        {c: r.metrics(normal=[1.0, 0.0]) for c, r in runs.items()},
        COMPARE_COLUMNS,
        label="controller",
        width=None,
    )
    header, _, *rows = cells_of(table)
    assert header == ["controller", "window [s]", *(COLUMNS[k].header for k in COMPARE_COLUMNS)]
    assert [row[0] for row in rows] == ["adaptive", "classical"]
    normal = header.index("normal-force error max, window [N]")
    expected = 150.0 * 0.01 * math.exp(-5.0)  # K_E E0 exp(-5 s), result_factory
    assert rows[0][normal] == f"{expected:.4g}"


def test_rows_table_marks_incomplete_runs_and_empty_numbers():
    failed = Metrics.failed("could not start").row()
    done = make_result(n_samples=50).metrics().row()
    table = rows_table(
        [{"k": 1.0, "seed": 3, **done}, {"k": 2.0, "seed": 4, **failed}],
        ["k", "seed"],
        ["settling_time", "torque_max_run", "force_error_norm_max_run"],
    )
    header, _, first, second = cells_of(table)
    assert header == [
        "k",
        "seed",
        "window [s]",
        "settling time, whole run [s]",
        "τ max per joint, whole run [N m]",
        "‖f_d − f‖ max, whole run [N]",
    ]
    # labels left-aligned, numbers (the window too) right-aligned
    assert table.splitlines()[1] == "|---|---|---:|---:|---:|---:|"
    assert first[:3] == ["1.0", "3", "5–10"]
    assert second[:3] == ["2.0", "4 (incomplete)", "n/a"]
    assert second[3:] == ["never", "n/a", "n/a"]


def test_rows_table_rejects_unknown_columns():
    with pytest.raises(InvalidInputError, match=r"unknown table column\(s\) \['speed'\]"):
        rows_table([], ["run"], ["speed"])


def test_every_header_names_its_span_and_unit():
    """A header says which span of time its number is over (the window, the
    whole run, the end), never "peak" or "bound" alone, and holds no "|"
    (which would split a Markdown cell); each Metrics field's name ends in
    its span, as the header says (the contact columns are ContactMetrics'
    fields, over the contact windows their headers name)."""
    spans = {
        "window": ", window",
        "run": ", whole run",
        "end": " at the end",
        "touch": ", after the first touch",
        "impact": ", impact window",
        "steady": ", steady window",
        "contact": ", in contact",
    }
    suffixes = {"window": "_window", "run": ("_run", "settling_time"), "end": "_final"}
    for key, column in COLUMNS.items():
        assert column.header == f"{column.quantity}{spans[column.span]}" + (
            f" [{column.unit}]" if column.unit else ""
        ), key
        assert "|" not in column.header, key
        assert "peak" not in column.header, key
        assert "bound" not in column.header, key
        if key not in CONTACT_COLUMNS:
            assert key.endswith(suffixes[column.span]), key
    windowed = [k for k in COMPARE_COLUMNS if COLUMNS[k].span == "window"]
    assert windowed
    assert all(k.endswith("_window") for k in windowed)
    # the whole-run force maximum is the t = 0 value, the same for every
    # controller: not a comparison column
    assert "force_error_norm_max_run" not in COMPARE_COLUMNS
    assert "force_error_norm_max_run" in RUN_COLUMNS


def test_column_cells():
    mm = COLUMNS["position_error_max_window"]
    assert mm.cell(0.0123456) == "12.35"
    assert mm.cell(None) == "n/a"
    assert mm.cell(float("nan")) == "n/a"
    assert mm.cell([0.001, 0.002]) == "1, 2"
    assert mm.cell([]) == "n/a"
    assert COLUMNS["settling_time"].cell(None) == "never"
    assert set(RUN_COLUMNS) <= set(COLUMNS)
    assert set(COMPARE_COLUMNS) <= set(COLUMNS)
    fields = {f.name for f in dataclasses.fields(Metrics)}
    assert set(COLUMNS) <= fields | set(CONTACT_COLUMNS)  # the contact metrics' own columns


def test_render_markdown():
    text = render_markdown(["name", "a", "b"], [["x|y", "1", "2"], ["z", "3", "4"]])
    assert text.splitlines() == [
        "| name | a | b |",
        "|---|---:|---:|",
        "| x\\|y | 1 | 2 |",
        "| z | 3 | 4 |",
    ]
    two = render_markdown(["p", "q", "v"], [["a|", "b", "1"]], labels=2)
    assert two.splitlines()[1] == "|---|---|---:|"
    assert two.splitlines()[2] == "| a\\| | b | 1 |"


def test_write_csv_round_trips_exactly(tmp_path):
    rows = [
        {"run": "a", "x": 0.1 + 0.2, "axes": [1.5, 2.5], "none": None, "n": 3, "ok": True},
        {"run": "b|c", "x": 1e-300, "axes": [], "none": None, "n": 4, "ok": False},
    ]
    path = write_csv(tmp_path / "sub" / "table.csv", rows)
    assert path == tmp_path / "sub" / "table.csv"
    with path.open(newline="", encoding="utf-8") as fh:
        read = list(csv.DictReader(fh))
    assert list(read[0]) == ["run", "x", "axes", "none", "n", "ok"]
    assert float(read[0]["x"]) == 0.1 + 0.2  # repr: exact
    assert float(read[1]["x"]) == 1e-300
    assert json.loads(read[0]["axes"]) == [1.5, 2.5]
    assert read[0]["none"] == ""
    assert read[1]["run"] == "b|c"
    assert (read[0]["n"], read[0]["ok"]) == ("3", "True")
    assert sorted(p.name for p in path.parent.iterdir()) == ["table.csv"]


def test_write_csv_of_metrics_rows(tmp_path):
    row = {"run": "paper", **make_result(n_samples=50).metrics().row()}
    path = write_csv(tmp_path / "m.csv", [row])
    with path.open(newline="", encoding="utf-8") as fh:
        (read,) = list(csv.DictReader(fh))
    # the Markdown table's units, named in the header: millimetres for position errors
    assert float(read["position_error_max_run [mm]"]) == 1e3 * row["position_error_max_run"]
    assert json.loads(read["torque_max_run [N m]"]) == row["torque_max_run"]
    assert read["normal_force_error_max_window [N]"] == ""
    assert float(read["window_start [s]"]) == row["window_start"]
    assert (read["run"], read["complete"]) == ("paper", "True")
    assert [float(v) for v in (read_metrics_csv(path)[0]["position_error_max_run"],)] == [
        pytest.approx(row["position_error_max_run"], rel=1e-15)
    ]


def test_write_csv_errors(tmp_path, monkeypatch):
    with pytest.raises(InvalidInputError, match="no rows"):
        write_csv(tmp_path / "x.csv", [])
    afile = tmp_path / "afile"
    afile.write_text("x")
    with pytest.raises(OutputError, match="afile"):
        write_csv(afile / "x.csv", [{"a": 1}])

    real_replace = os.replace

    def fail(src, dst):
        raise OSError(errno.EIO, os.strerror(errno.EIO))

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OutputError, match=os.strerror(errno.EIO)):
        write_csv(tmp_path / "y.csv", [{"a": 1}])
    monkeypatch.setattr(os, "replace", real_replace)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]
