"""Contact metrics (impedance.results.contact_metrics) on signals with known
answers, their place in the one summary (Metrics, its row, the tables), and
the contact record of a result on disk (format 2, optional arrays)."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from impedance.errors import InvalidInputError
from impedance.results import SimulationResult
from impedance.results.contact_metrics import (
    CONTACT_COLUMNS,
    SURFACE_COLUMNS,
    ContactMetrics,
    compute_contact_metrics,
)
from impedance.results.storage import CONTACT_INTERVALS, CONTACT_STATE
from impedance.results.tables import COMPARE_COLUMNS, metrics_table
from tests.support.result_factory import make_result

N = np.array([0.0, 1.0])
"""The surface's outward normal (a floor)."""
DT = 1e-3


def synthetic(touch=1.0, release=4.0, steady=20.0, overshoot=10.0, settle_rate=20.0):
    """A floor at y = 0 touched at ``touch`` and left at ``release`` [s]: the normal
    force f_n = steady + overshoot exp(-settle_rate (t - touch)) in contact, 0
    apart; the penetration f_n / 5000 (a 5000 N/m spring); a tangential force
    0.3 f_n while 2 < t < 3 (a slide); f_d = 15 N along n."""
    t = np.arange(0.0, 5.0 + DT / 2, DT)
    inside = (t >= touch) & (t <= release)
    f_n = np.where(inside, steady + overshoot * np.exp(-settle_rate * (t - touch)), 0.0)
    f_t = np.where((t > 2.0) & (t < 3.0), 0.3 * f_n, 0.0)
    f = np.column_stack([-f_t, f_n])
    r = np.column_stack([np.zeros_like(t), -f_n / 5000.0])
    r_e = np.zeros_like(r)
    f_d = np.tile([0.0, 15.0], (len(t), 1))
    return t, r, r_e, f, f_d, inside, np.array([[touch, release]])


def test_known_answers():
    t, r, r_e, f, f_d, inside, spans = synthetic()
    m = compute_contact_metrics(t, r, r_e, f, f_d, N, inside, spans)
    assert m.first_contact == 1.0
    assert m.contact_count == 1  # left at 4 s < 5 s
    assert m.contact_losses == 1
    assert m.impact_force_peak == pytest.approx(30.0)
    # steady window (1.5, 2.0]: 20 + 10 exp(-20 * (0.5..1.0)) = 20 + 4.5e-4 .. 2e-8
    assert m.steady_contact_force == pytest.approx(20.0, abs=1e-3)
    assert m.impact_overshoot == pytest.approx(10.0, abs=1e-3)
    assert m.impact_overshoot_ratio == pytest.approx(0.5, abs=1e-4)
    # within 5 % of 20 N once 10 exp(-20 s) <= 1: s = ln(10) / 20 = 0.1151 s
    assert m.force_settling_time == pytest.approx(math.log(10.0) / 20.0, abs=2 * DT)
    error = 15.0 - f[inside, 1]
    assert m.normal_force_error_rms == pytest.approx(np.sqrt(np.mean(error**2)))
    assert m.normal_force_error_contact_max == pytest.approx(15.0)  # 30 N at the impact
    assert m.tangential_force_max == pytest.approx(0.3 * f[(t > 2) & (t < 3), 1].max())
    assert 0.0 < m.tangential_force_rms < m.tangential_force_max
    assert m.penetration_max == pytest.approx(30.0 / 5000.0)


def test_a_contact_held_to_the_end_is_not_a_loss_and_bounces_are():
    t, r, r_e, f, f_d, inside, _ = synthetic(release=5.0)
    spans = np.array([[1.0, 1.2], [1.3, 1.4], [1.5, 5.0]])
    m = compute_contact_metrics(t, r, r_e, f, f_d, N, inside, spans)
    assert (m.contact_count, m.contact_losses) == (3, 2)


def test_a_force_that_does_not_settle_never_settles():
    t, r, r_e, f, f_d, inside, spans = synthetic(settle_rate=0.5)
    m = compute_contact_metrics(t, r, r_e, f, f_d, N, inside, spans, steady_window=0.1)
    # f_n = 20 + 10 exp(-0.5 s): the steady window (0.5, 0.6] s after the touch has
    # median 27.6 N; within 5 % (1.38 N) of it from s = 2 ln(1 / 0.898) = 0.215 s ...
    assert m.force_settling_time == pytest.approx(0.215, abs=0.005)
    strict = compute_contact_metrics(
        t, r, r_e, f, f_d, N, inside, spans, steady_window=0.1, settling_band=1e-4
    )
    assert math.isnan(strict.force_settling_time)  # ... but it falls 0.27 N over the window


def test_no_contact_at_all():
    t, r, r_e, f, f_d, _, _ = synthetic()
    never = np.zeros(len(t), dtype=bool)
    m = compute_contact_metrics(t, r, r_e, 0 * f, f_d, N, never, np.zeros((0, 2)))
    assert math.isnan(m.first_contact)
    assert (m.contact_count, m.contact_losses) == (0, 0)
    for name in ("impact_force_peak", "steady_contact_force", "normal_force_error_rms"):
        assert math.isnan(getattr(m, name)), name
    assert all(v is None or isinstance(v, int | float) for v in m.as_dict().values())


def test_windows_and_normal_are_checked():
    t, r, r_e, f, f_d, inside, spans = synthetic()
    with pytest.raises(InvalidInputError, match="impact_window"):
        compute_contact_metrics(t, r, r_e, f, f_d, N, inside, spans, impact_window=0.0)
    with pytest.raises(InvalidInputError, match="normal must be nonzero"):
        compute_contact_metrics(t, r, r_e, f, f_d, [0.0, 0.0], inside, spans)


def contact_result(**kwargs) -> SimulationResult:
    """A synthetic result (result_factory) with a contact record and a plane's
    environment; its contact numbers are those of :func:`synthetic`'s signals."""
    base = make_result(n_samples=5001, **kwargs)
    t, r, r_e, f, f_d, inside, spans = synthetic()
    return dataclasses.replace(
        base,
        t=t,
        r=r,
        r_e=r_e,
        f=f,
        f_d=f_d,
        environment={"kind": "plane", "normal": [0.0, 1.0]},
        contact_state=inside,
        contact_intervals=spans,
    )


def test_the_one_summary_holds_them():
    result = contact_result()
    metrics = result.metrics()
    assert isinstance(metrics.contact, ContactMetrics)
    assert metrics.contact.impact_force_peak == pytest.approx(30.0)
    row = metrics.row()
    for key in CONTACT_COLUMNS:
        assert key in row
    assert row["contact_impact_window"] == 0.5
    assert json.loads(json.dumps(row, allow_nan=False)) == row
    assert metrics.as_dict()["contact"]["contact_losses"] == 1
    # a run without a contact record keeps the row it had
    plain = make_result(n_samples=50).metrics()
    assert plain.contact is None
    assert not set(CONTACT_COLUMNS) & set(plain.row())


def test_tables_show_the_contact_columns_when_a_row_has_them():
    with_contact, plain = contact_result().metrics(), make_result(n_samples=50).metrics()
    table = metrics_table({"table": with_contact, "spring": plain}, COMPARE_COLUMNS, width=None)
    header, _, contact_row, plain_row = table.splitlines()
    assert "contact losses" in header
    assert "penetration max, whole run [mm]" in header
    assert "| 30 |" in contact_row  # the impact peak [N]
    assert "| 6 |" in contact_row  # the penetration [mm]
    # empty contact cells; a plane's row has no surface columns (shown only with values)
    assert plain_row.count("n/a") >= len(CONTACT_COLUMNS) - len(SURFACE_COLUMNS) - 1
    assert "path error" not in header
    assert "tool ∠" not in header
    only_plain = metrics_table({"spring": plain}, COMPARE_COLUMNS)
    assert "contact losses" not in only_plain


def test_the_contact_record_round_trips_on_disk(tmp_path):
    result = contact_result()
    folder = result.save(tmp_path / "run")
    with np.load(folder / "result.npz") as data:
        assert data[CONTACT_STATE].dtype == bool
        np.testing.assert_array_equal(data[CONTACT_INTERVALS], [[1.0, 4.0]])
    loaded = SimulationResult.load(folder)
    np.testing.assert_array_equal(loaded.contact_state, result.contact_state)
    np.testing.assert_array_equal(loaded.contact_intervals, result.contact_intervals)
    assert loaded.metrics().contact.contact_losses == 1
    assert not loaded.contact_state.flags.writeable


def test_results_without_contact_store_nothing_new(tmp_path):
    result = make_result(n_samples=40)
    folder = result.save(tmp_path / "plain")
    with np.load(folder / "result.npz") as data:
        assert CONTACT_STATE not in data.files
        assert CONTACT_INTERVALS not in data.files
    loaded = SimulationResult.load(folder)
    assert loaded.contact_state is None
    assert loaded.contact_intervals is None


@pytest.mark.parametrize(
    ("state", "spans", "match"),
    [
        (np.zeros(5001, dtype=bool), None, "give both"),
        (np.zeros(5000, dtype=bool), np.zeros((0, 2)), "contact_state"),
        (np.zeros(5001), np.zeros((0, 2)), "booleans"),
        (np.zeros(5001, dtype=bool), [[1.0, 2.0, 3.0]], r"\(K, 2\)"),
        (np.zeros(5001, dtype=bool), [[2.0, 1.0]], "start <= its end"),
        (np.zeros(5001, dtype=bool), [[1.0, 2.0], [1.5, 3.0]], "start <= its end"),
        (np.zeros(5001, dtype=bool), [[1.0, 20.0]], "within the run"),
        (np.zeros(5001, dtype=bool), [[1.0, np.nan]], "finite"),
    ],
)
def test_a_bad_contact_record_is_refused(state, spans, match):
    base = contact_result()
    with pytest.raises(InvalidInputError, match=match):
        dataclasses.replace(base, contact_state=state, contact_intervals=spans)


def test_the_csv_ends_with_the_contact_state(tmp_path):
    result = contact_result()
    path = result.to_csv(tmp_path / "run.csv")
    header = path.read_text(encoding="utf-8").splitlines()[0].split(",")
    assert header[-1] == "contact_state"
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_array_equal(table[:, -1], result.contact_state.astype(float))
    plain = make_result(n_samples=20).to_csv(tmp_path / "plain.csv")
    assert "contact_state" not in plain.read_text(encoding="utf-8").splitlines()[0]
