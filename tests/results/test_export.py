"""A run as CSV (SimulationResult.to_csv, impedance.results.export): the
columns, their order and names, exact values, atomic writing; and as a
DataFrame (SimulationResult.to_pandas) with units."""

from __future__ import annotations

import errno
import os
import sys

import numpy as np
import pytest

from impedance.errors import InvalidInputError, OutputError
from impedance.results.export import csv_columns
from impedance.results.fields import CONTROLLER_STATE
from impedance.signals import SignalSpec
from tests.support.result_factory import make_arrays, make_result


def listing(directory):
    return sorted(p.name for p in directory.iterdir())


def name_of(header: str) -> str:
    """A CSV header without its unit: ``"q_1 [rad]"`` -> ``"q_1"``."""
    return header.split(" [")[0]


def read_csv(path):
    """The column names (units stripped: test_csv_headers_carry_units checks
    them), the lines and the numbers."""
    lines = path.read_text().splitlines()
    header = [name_of(h) for h in lines[0].split(",")]
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, lines, table


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_csv_headers_carry_units(tmp_path):
    """Each header is the column's name and its signal's unit, as to_pandas's
    attrs give it; a unitless column (V, the controller state) has none."""
    res = make_result(n_samples=5, n=3)
    headers = res.to_csv(tmp_path / "run.csv").read_text().splitlines()[0].split(",")
    assert headers[:3] == ["t [s]", "q_1 [rad]", "q_2 [rad]"]
    assert {"f_x [N]", "tau_1 [N m]", "A_hat_x_y [1/s]", "c_hat_y [m/s^2]", "V"} <= set(headers)
    assert headers[-1] == f"state_{res.controller_state.shape[1]}"
    pytest.importorskip("pandas")
    units = res.to_pandas().attrs["units"]
    for header in headers:
        unit = units[name_of(header)]
        assert header == (f"{name_of(header)} [{unit}]" if unit else name_of(header))


def test_csv_header_rows_and_values(tmp_path):
    A = np.array(make_arrays(n_samples=25)["A_hat"])
    A[:, 0, 1] = np.linspace(-1.0, 1.0, 25)  # makes A not symmetric: order matters
    res = make_result(n_samples=25, n=3, A_hat=A)
    path = res.to_csv(tmp_path / "out" / "run.csv")
    assert path == tmp_path / "out" / "run.csv"
    header, lines, table = read_csv(path)
    assert header[:8] == ["t", "q_1", "q_2", "q_3", "dq_1", "dq_2", "dq_3", "tau_1"]
    assert "r_x" in header
    assert "r_y" in header
    assert "f_dist_y" in header
    # the plant's fields, then the diagnostics (u0 first), then the controller state
    assert header[header.index("de_y") + 1 : header.index("de_y") + 3] == ["u0_x", "u0_y"]
    k = res.controller_state.shape[1]
    assert k == 14
    assert header[-k:] == [f"state_{j}" for j in range(1, k + 1)]
    assert [h for h in header if h.startswith("A_hat")] == [
        "A_hat_x_x",
        "A_hat_x_y",
        "A_hat_y_x",
        "A_hat_y_y",
    ]
    # t; 3 joint fields of 3; 10 task fields and 5 task diagnostics of 2; 2 matrices; V; the state
    assert len(header) == 1 + 3 * 3 + 15 * 2 + 2 * 4 + 1 + k
    assert header[-k - 1] == "V"
    assert len(header) == len(set(header))
    assert header == res.csv_columns()
    assert len(lines) == 1 + 25
    assert table.shape == (25, len(header))
    col = {name: table[:, i] for i, name in enumerate(header)}
    np.testing.assert_array_equal(col["t"], res.t)
    np.testing.assert_array_equal(col["q_3"], res.q[:, 2])
    np.testing.assert_array_equal(col["r_y"], res.r[:, 1])
    np.testing.assert_array_equal(col["A_hat_x_y"], res.A_hat[:, 0, 1])
    np.testing.assert_array_equal(col["A_hat_y_x"], res.A_hat[:, 1, 0])
    np.testing.assert_array_equal(col["B_hat_y_y"], res.B_hat[:, 1, 1])
    np.testing.assert_array_equal(col["u0_y"], res.u0[:, 1])
    np.testing.assert_array_equal(col["state_3"], res.controller_state[:, 2])
    assert listing(path.parent) == ["run.csv"]


def test_csv_values_read_back_exactly(tmp_path):
    """17 significant digits: every float64 reads back to the same bits."""
    t = np.linspace(0.0, 10.0, 30)
    q = np.column_stack([np.pi * t / 3.0 + 1e-17, np.nextafter(t, 1.0)])
    res = make_result(n_samples=30, t=t, q=q)
    header, _, table = read_csv(res.to_csv(tmp_path / "run.csv"))
    np.testing.assert_array_equal(table[:, header.index("q_1")], q[:, 0])
    np.testing.assert_array_equal(table[:, header.index("q_2")], q[:, 1])
    np.testing.assert_array_equal(table[:, header.index("de_x")], res.de[:, 0])


@pytest.mark.parametrize(
    ("controller", "diagnostics", "state"),
    [("classical", ["u0_x", "u0_y", "c_x", "c_y"], 0), ("force-tracking", ["z_x", "z_y"], 2)],
)
def test_csv_of_the_baselines(tmp_path, controller, diagnostics, state):
    res = make_result(n_samples=10, controller=controller)
    header, _, table = read_csv(res.to_csv(tmp_path / "run.csv"))
    assert set(diagnostics) <= set(header)
    assert not [h for h in header if h.startswith(("A_hat", "varpi", "e_m"))]
    states = [h for h in header if h.startswith("state_")]
    assert states == [f"state_{j + 1}" for j in range(state)]
    np.testing.assert_array_equal(table[:, header.index("c_y")], res.c[:, 1])
    if controller == "force-tracking":
        np.testing.assert_array_equal(table[:, header.index("z_x")], res.z[:, 0])
        np.testing.assert_array_equal(table[:, header.index("state_2")], res.controller_state[:, 1])


def test_csv_numbers_task_axes_without_a_robot(tmp_path):
    res = make_result(n_samples=5, robot=None)
    header, _, _ = read_csv(res.to_csv(tmp_path / "run.csv"))
    assert "r_1" in header
    assert "A_hat_1_2" in header
    assert "r_x" not in header


def test_csv_replaces_an_existing_file(tmp_path):
    path = tmp_path / "run.csv"
    path.write_text("old")
    make_result(n_samples=5).to_csv(path)
    assert path.read_text().startswith("t [s],q_1 [rad],")
    assert listing(tmp_path) == ["run.csv"]


def test_csv_under_a_regular_file_is_an_output_error(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("x")
    with pytest.raises(OutputError, match="afile"):
        make_result(n_samples=5).to_csv(afile / "sub" / "run.csv")


def test_csv_write_failure_leaves_no_temporary_file(tmp_path, monkeypatch):
    def fail(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(np, "savetxt", fail)
    with pytest.raises(OutputError, match="No space left"):
        make_result(n_samples=5).to_csv(tmp_path / "run.csv")
    assert listing(tmp_path) == []


def test_csv_columns_of_every_kind():
    signals = [
        ("t", SignalSpec("s", "time", "time"), 0),
        ("energy", SignalSpec("J", "energy", "scalar"), 0),
        ("q", SignalSpec("rad", "q", "joint"), 0),
        ("r", SignalSpec("m", "r", "task"), 0),
        ("K", SignalSpec("N/m", "K", "task_matrix"), 0),
        ("state", CONTROLLER_STATE, 3),
    ]
    assert csv_columns(signals, ("y", "z"), 2) == [
        "t",
        "energy",
        "q_1",
        "q_2",
        "r_y",
        "r_z",
        "K_y_y",
        "K_y_z",
        "K_z_y",
        "K_z_z",
        "state_1",
        "state_2",
        "state_3",
    ]


# ------------------------------------------------------------------ DataFrame


def test_to_pandas_is_the_csv_with_units(tmp_path):
    """The same columns and values as the CSV (read back by pandas itself), each
    column's unit and label in attrs, and the run's name, controller, completeness."""
    pd = pytest.importorskip("pandas")
    res = make_result(n_samples=40, n=3)
    frame = res.to_pandas()
    from_csv = pd.read_csv(res.to_csv(tmp_path / "r.csv"))
    assert list(frame.columns) == res.csv_columns() == [name_of(c) for c in from_csv.columns]
    np.testing.assert_array_equal(frame.to_numpy(), from_csv.to_numpy())
    units, labels = frame.attrs["units"], frame.attrs["labels"]
    assert set(units) == set(labels) == set(frame.columns)
    assert (units["t"], units["q_3"], units["f_x"], units["tau_1"]) == ("s", "rad", "N", "N m")
    assert (units["A_hat_x_y"], units["c_hat_y"], units["V"]) == ("1/s", "m/s^2", "")
    assert labels["r_d_y"] == "desired position"
    assert units["state_1"] == ""
    assert (frame.attrs["name"], frame.attrs["controller"], frame.attrs["complete"]) == (
        "synthetic",
        "adaptive",
        True,
    )
    np.testing.assert_array_equal(frame["e_y"].to_numpy(), res.e[:, 1])


def test_to_pandas_without_pandas_says_how_to_get_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # `import pandas` raises ImportError
    with pytest.raises(InvalidInputError, match=r"pip install 'impedance\[pandas\]'"):
        make_result(n_samples=10).to_pandas()
