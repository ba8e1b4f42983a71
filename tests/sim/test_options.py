"""How a run is integrated: impedance.sim.options.SimulationOptions."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.errors import InvalidInputError
from impedance.sim.options import IMPLICIT_METHODS, METHODS, MODES, SimulationOptions


def test_simulation_options_method():
    """``auto`` resolves by mode; a named method is used as given; others are refused."""
    assert SimulationOptions().solver() == "LSODA"
    assert SimulationOptions(mode="sampled").solver() == "RK45"
    assert SimulationOptions(method="DOP853", mode="sampled").solver() == "DOP853"
    with pytest.raises(InvalidInputError, match=r"simulation\.method: must be one of"):
        SimulationOptions(method="Euler")


def test_the_method_lists_are_consistent():
    assert set(IMPLICIT_METHODS) < set(METHODS)
    assert "auto" in METHODS
    assert MODES == ("continuous", "sampled")
    with pytest.raises(InvalidInputError, match=r"simulation\.mode: must be one of"):
        SimulationOptions(mode="discrete")


def test_sample_times_span_the_horizon_on_the_sampling_grid():
    times = SimulationOptions(horizon=1.0, sample_period=0.25).sample_times()
    np.testing.assert_array_equal(times, [0.0, 0.25, 0.5, 0.75, 1.0])
    # a horizon that is not a whole number of periods ends at the nearest whole one
    assert SimulationOptions(horizon=1.01, sample_period=0.25).sample_times()[-1] == 1.0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"horizon": 0.0}, r"simulation\.horizon: must be finite and > 0"),
        ({"rtol": -1e-6}, r"simulation\.rtol: must be finite and >= 1e-14"),
        ({"atol": float("nan")}, r"simulation\.atol: must be finite"),
        ({"horizon": 1.0, "sample_period": 2.0}, "exceeds the horizon"),
        (
            {"mode": "sampled", "sample_period": 5e-3, "control_period": 2e-3},
            "whole multiple of simulation.control_period",
        ),
        (
            {"mode": "sampled", "sample_period": 1e-3, "control_period": 2e-3},
            "whole multiple of simulation.control_period",
        ),
    ],
)
def test_bad_options_are_refused(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        SimulationOptions(**kwargs)


def test_the_control_period_is_checked_only_in_sampled_mode():
    """In continuous mode the controller runs inside the right-hand side: its
    period is unused, so a period that does not divide the sampling is fine."""
    options = SimulationOptions(sample_period=5e-3, control_period=2e-3)
    assert (options.mode, options.control_period) == ("continuous", 2e-3)
