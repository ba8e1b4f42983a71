"""The one summary of a run (impedance.results.metrics): every Metrics number
against the closed forms of result_factory, the windows, the settling time,
the normal-force error, the JSON rows.

Tolerances: the closed forms are exact at the samples, so maxima, peaks and
final values match to rounding (rel 1e-12; 1e-9 where ``exp`` is evaluated at
a time that is a sum of many steps). The RMS uses the trapezoidal rule on
dt = 5 ms samples of ``exp(-2t)``: its relative error is about dt² / 12 * 4 =
8e-6, so rel 1e-4. The settling time interpolates ‖e‖ linearly between
samples: error below dt² max|e''| / 8 / |e'| ≈ 3e-6 s at t ≈ 2.65 s (rel 1e-5).
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from impedance.errors import InvalidInputError
from impedance.results import (
    DEFAULT_WINDOW,
    SETTLING_TOLERANCE,
    Metrics,
    compute_metrics,
)
from tests.support.result_factory import E0, F_D, K_E, T_END, e_norm, make_result, truncated


def test_defaults():
    assert SETTLING_TOLERANCE == 1e-3
    assert DEFAULT_WINDOW == 5.0


def test_metrics_against_analytic_values():
    res = make_result(n_samples=2001)  # dt = 5 ms; t = 5 s is a sample
    m = res.metrics()
    assert m.window == (T_END - DEFAULT_WINDOW, T_END) == (5.0, 10.0)
    a, b = 5.0, 10.0
    assert m.position_error_max_window == pytest.approx(e_norm(a), rel=1e-12)
    rms = math.sqrt(2 * E0**2 * (math.exp(-2 * a) - math.exp(-2 * b)) / (2 * (b - a)))
    assert m.position_error_rms_window == pytest.approx(rms, rel=1e-4)
    assert m.position_error_max_run == pytest.approx(E0 * math.sqrt(2), rel=1e-12)
    assert m.position_error_final == pytest.approx(e_norm(10.0), rel=1e-12)
    np.testing.assert_allclose(m.force_error_max_window, [K_E * E0 * math.exp(-a)] * 2, rtol=1e-9)
    assert m.force_error_norm_max_run == pytest.approx(K_E * E0 * math.sqrt(2), rel=1e-12)
    np.testing.assert_allclose(m.torque_max_run, [1.0, 2.0], rtol=1e-12)
    # the window's own force and torque numbers: ‖f_d - f‖ = K_E ‖e‖ at t = 5 s, and
    # |tau_j| = (j + 1) |cos t| reaches j + 1 at t = 2π inside 5-10 s
    assert m.force_error_norm_max_window == pytest.approx(K_E * e_norm(a), rel=1e-9)
    np.testing.assert_allclose(m.torque_max_window, [1.0, 2.0], rtol=1e-6)
    assert m.settling_time == pytest.approx(math.log(E0 * math.sqrt(2) / 1e-3), rel=1e-5)
    assert m.settling_tolerance == 1e-3
    assert math.isnan(m.normal_force_error_max_window)  # no normal given
    assert m.complete is True
    assert m.message == ""


def test_force_metrics_depend_only_on_the_force_error():
    """Shifting f and f_d together (here by 3 N per axis on F_D = 5 N) changes
    nothing: the metrics read f_d - f only."""
    base = make_result(n_samples=201)
    shifted = make_result(n_samples=201, f=base.f + 3.0, f_d=base.f_d + 3.0)
    assert base.f_d[0, 0] == F_D
    a, b = base.metrics(normal=[1.0, 2.0]), shifted.metrics(normal=[1.0, 2.0])
    np.testing.assert_allclose(b.force_error_max_window, a.force_error_max_window, rtol=1e-12)
    assert b.force_error_norm_max_run == pytest.approx(a.force_error_norm_max_run, rel=1e-12)
    assert b.normal_force_error_max_window == pytest.approx(
        a.normal_force_error_max_window, rel=1e-12
    )
    assert a.force_error_norm_max_run > 0.0


def test_metrics_custom_window_and_tolerance():
    res = make_result(n_samples=2001)
    m = res.metrics((1.0, 2.0), settling_tolerance=1e-2)
    assert m.window == (1.0, 2.0)
    assert m.settling_tolerance == 1e-2
    assert m.position_error_max_window == pytest.approx(e_norm(1.0), rel=1e-9)
    rms = math.sqrt(2 * E0**2 * (math.exp(-2.0) - math.exp(-4.0)) / 2.0)
    assert m.position_error_rms_window == pytest.approx(rms, rel=1e-4)
    np.testing.assert_allclose(m.force_error_max_window, [K_E * E0 * math.exp(-1.0)] * 2, rtol=1e-9)
    # whole-run metrics do not depend on the window
    assert m.position_error_max_run == pytest.approx(E0 * math.sqrt(2), rel=1e-12)
    assert m.settling_time == pytest.approx(math.log(math.sqrt(2)), rel=1e-4)


def test_window_numbers_are_of_the_window_and_run_numbers_of_the_run():
    """A window away from t = 0 and from t = 2π: each number over its own span.
    |tau_j| = (j + 1) |cos t| over 1-2 s is largest at t = 1 s (cos 1 = 0.54), the
    whole run's at t = 0; the force error's over the window at t = 1 s, the run's
    at t = 0 (eq. (24)'s bound, set by the initial state)."""
    m = make_result(n_samples=2001).metrics((1.0, 2.0))
    np.testing.assert_allclose(m.torque_max_window, [math.cos(1.0), 2 * math.cos(1.0)], rtol=1e-9)
    np.testing.assert_allclose(m.torque_max_run, [1.0, 2.0], rtol=1e-12)
    assert m.force_error_norm_max_window == pytest.approx(K_E * e_norm(1.0), rel=1e-9)
    assert m.force_error_norm_max_run == pytest.approx(K_E * e_norm(0.0), rel=1e-12)
    assert m.position_error_max_window == pytest.approx(e_norm(1.0), rel=1e-9)
    assert m.position_error_max_run == pytest.approx(e_norm(0.0), rel=1e-12)
    assert m.position_error_final == pytest.approx(e_norm(10.0), rel=1e-9)


def test_the_names_of_earlier_versions_still_read_with_a_warning():
    m = make_result(n_samples=201).metrics()
    renamed = {
        "position_error_max": m.position_error_max_window,
        "position_error_rms": m.position_error_rms_window,
        "position_error_peak": m.position_error_max_run,
        "force_error_bound": m.force_error_norm_max_run,
    }
    for old, value in renamed.items():
        with pytest.warns(DeprecationWarning, match=f"Metrics.{old} is deprecated"):
            assert getattr(m, old) == value
    with pytest.warns(DeprecationWarning, match="torque_max_run"):
        np.testing.assert_array_equal(m.torque_peak, m.torque_max_run)
    with pytest.raises(AttributeError, match="no attribute 'speed'"):
        m.speed  # noqa: B018


def test_metrics_window_defaults_to_whole_run_when_short():
    res = truncated(make_result(n_samples=101), 31)  # t in [0, 3] s
    m = res.metrics()
    assert m.window == (0.0, 3.0)
    assert m.position_error_max_window == pytest.approx(E0 * math.sqrt(2), rel=1e-12)


def test_metrics_of_an_incomplete_run_say_so():
    m = truncated(make_result(n_samples=101), 31).metrics()
    assert m.complete is False
    assert m.message == "stopped at t_fail"
    assert m.row()["complete"] is False


def test_metrics_of_a_single_sample():
    m = truncated(make_result(n_samples=20), 1).metrics()
    assert m.position_error_rms_window == pytest.approx(E0 * math.sqrt(2), rel=1e-12)
    assert m.window == (0.0, 0.0)


@pytest.mark.parametrize(
    "window", [(3.0, 2.0), (np.nan, 2.0), (20.0, 30.0), (1.01, 1.02), (1.0,), "ab", 5.0]
)
def test_metrics_rejects_bad_windows(window):
    res = make_result(n_samples=11)
    with pytest.raises(InvalidInputError, match="window"):
        res.metrics(window)


@pytest.mark.parametrize("tol", [0.0, -1e-3, "1e-3"])
def test_metrics_rejects_bad_tolerance(tol):
    with pytest.raises(InvalidInputError, match="settling_tolerance"):
        make_result(n_samples=11).metrics(settling_tolerance=tol)


def test_settling_time_is_after_the_last_excursion():
    t = np.linspace(0.0, 10.0, 2001)
    e = np.zeros((t.size, 2))
    e[:, 0] = 2e-3 * np.exp(-(((t - 6.0) / 0.3) ** 2))  # ‖e‖ >= 1 mm around t = 6 s only
    m = make_result(n_samples=2001, e=e).metrics()
    assert m.settling_time == pytest.approx(6.0 + 0.3 * math.sqrt(math.log(2.0)), abs=1e-4)


def test_settling_time_never_and_always():
    never = make_result(n_samples=50, e=np.full((50, 2), 0.01)).metrics()
    assert math.isnan(never.settling_time)
    assert never.as_dict()["settling_time"] is None
    always = make_result(n_samples=50, e=np.full((50, 2), 1e-4)).metrics()
    assert always.settling_time == 0.0


@pytest.mark.parametrize(
    ("normal", "expected"),
    [
        ([1.0, 0.0], K_E * E0 * math.exp(-5.0)),
        ([0.0, -3.0], K_E * E0 * math.exp(-5.0)),  # normalised; the sign does not matter
        ([1.0, 1.0], K_E * E0 * math.sqrt(2) * math.exp(-5.0)),
        ([1.0, -1.0], 0.0),  # f_d - f = -K_E e is along (1, 1): nothing along (1, -1)
    ],
)
def test_normal_force_error(normal, expected):
    m = make_result(n_samples=2001).metrics(normal=normal)
    assert m.normal_force_error_max_window == pytest.approx(expected, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize(
    "normal",
    [
        [0.0, 0.0],
        [1.0, 0.0, 0.0],
        [np.nan, 1.0],
        pytest.param("x"),
    ],
)
def test_normal_must_be_a_nonzero_task_vector(normal):
    with pytest.raises(InvalidInputError, match="normal must be a nonzero vector of 2 numbers"):
        make_result(n_samples=20).metrics(normal=normal)


def test_metrics_as_dict_is_json_friendly():
    m = make_result(n_samples=50, n=3).metrics()
    d = m.as_dict()
    text = json.dumps(d, allow_nan=False)
    assert json.loads(text) == d
    assert d["torque_max_run"] == pytest.approx([1.0, 2.0, 3.0])
    assert isinstance(d["force_error_max_window"], list)
    assert len(d["force_error_max_window"]) == 2
    assert d["window"] == [5.0, 10.0]
    assert d["normal_force_error_max_window"] is None  # nan without a normal
    assert set(d) == {f.name for f in dataclasses.fields(Metrics)}
    assert d["contact"] is None  # no unilateral contact
    skip = ("complete", "message", "normal_force_error_max_window", "contact", "saturated_run")
    numbers = {k: v for k, v in d.items() if k not in skip}
    assert all(isinstance(v, float | list) for v in numbers.values())
    assert d["complete"] is True
    assert d["message"] == ""


def test_row_is_flat_with_the_window_split():
    m = make_result(n_samples=50).metrics(normal=[1.0, 0.0])
    row = m.row()
    d = m.as_dict()
    assert "window" not in row
    assert (row["window_start"], row["window_end"]) == (5.0, 10.0)
    assert {k: v for k, v in row.items() if k not in ("window_start", "window_end")} == {
        k: v for k, v in d.items() if k not in ("window", "contact")
    }
    assert isinstance(row["normal_force_error_max_window"], float)
    assert json.loads(json.dumps(row, allow_nan=False)) == row


def test_failed_metrics_are_all_empty():
    m = Metrics.failed("the scenario could not start")
    assert m.complete is False
    assert m.message == "the scenario could not start"
    row = m.row()
    assert row["window_start"] is None
    assert row["window_end"] is None
    for key in (
        "position_error_max_window",
        "position_error_rms_window",
        "settling_time",
        "force_error_norm_max_run",
    ):
        assert row[key] is None, key
    assert row["torque_max_run"] == []
    assert row["force_error_max_window"] == []


def test_metrics_arrays_are_read_only():
    m = make_result(n_samples=20).metrics()
    assert not m.torque_max_run.flags.writeable
    assert not m.force_error_max_window.flags.writeable


def test_result_metrics_is_compute_metrics_of_its_arrays():
    res = make_result(n_samples=300, n=3, seed=5)
    a = res.metrics((2.0, 7.0), settling_tolerance=2e-3, normal=[0.6, 0.8])
    b = compute_metrics(
        res.t, res.e, res.f, res.f_d, res.tau,
        window=(2.0, 7.0), settling_tolerance=2e-3, normal=[0.6, 0.8],
    )  # fmt: skip
    assert a.row() == b.row()
