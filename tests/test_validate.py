"""The shared input checks (impedance._validate): what each accepts, the
message of what it refuses, and the cap on what a message quotes."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from impedance._validate import (
    MAX_QUOTE,
    all_finite,
    as_matrix,
    as_number,
    as_path,
    as_vector,
    check_positive_definite,
)
from impedance.errors import GainsError, InvalidInputError


@pytest.mark.parametrize(
    ("bounds", "message"),
    [
        ({}, "x: must be finite, got nan"),
        ({"low": -math.inf}, "x: must be finite, got nan"),
        ({"high": math.inf}, "x: must be finite, got nan"),
        ({"low": -math.inf, "high": math.inf}, "x: must be finite, got nan"),
        ({"low": 0.0}, "x: must be finite and >= 0, got nan"),
        (
            {"low": 0.0, "strict_low": True, "high": 1.0},
            "x: must be finite and > 0 and <= 1, got nan",
        ),
    ],
)
def test_a_bound_is_named_only_when_it_bounds_something(bounds, message):
    """Never "must be finite and >= -inf": an infinite bound is left out."""
    with pytest.raises(InvalidInputError) as info:
        as_number(math.nan, "x", **bounds)
    assert str(info.value) == message


@pytest.mark.parametrize("value", [None, "1.5", True, 1j, [1.0], {"a": 1}])
def test_a_number_is_a_real_number(value):
    with pytest.raises(InvalidInputError, match="x: expected a number"):
        as_number(value, "x")


def test_the_error_class_is_the_callers():
    with pytest.raises(GainsError, match="Q: must be finite"):
        as_matrix(math.inf, 2, "Q", error=GainsError)


@pytest.mark.parametrize(
    "call",
    [
        lambda v: as_number(v, "x"),
        lambda v: as_vector(v, 2, "x"),
        lambda v: as_matrix(v, 2, "x"),
        lambda v: as_path([v], "x"),
    ],
)
def test_messages_quote_at_most_max_quote_characters(call):
    long = "a" * 100_000  # (a string is a path: given inside a list there)
    with pytest.raises(InvalidInputError) as info:
        call(long)
    assert len(str(info.value)) < MAX_QUOTE + 100
    assert "..." in str(info.value)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_a_long_non_finite_array_is_quoted_short():
    for call in (
        lambda: as_vector([math.nan] * 10_000, 10_000, "v"),
        lambda: as_matrix([[math.nan] * 500] * 500, 500, "M"),
        lambda: check_positive_definite(-np.eye(300), "P"),
        lambda: check_positive_definite(np.triu(np.ones((300, 300))), "S"),
    ):
        with pytest.raises(InvalidInputError) as info:
            call()
        assert len(str(info.value)) < MAX_QUOTE + 150, str(info.value)[:200]


def test_as_path():
    assert as_path("out/run", "p") == Path("out/run")
    assert as_path(Path("x"), "p") == Path("x")

    class Custom(os.PathLike):
        def __fspath__(self) -> str:
            return "custom"

    assert as_path(Custom(), "p") == Path("custom")
    for bad in (None, 3, "", b"bytes", ["a"]):
        with pytest.raises(InvalidInputError, match="p: expected a file or folder path"):
            as_path(bad, "p")


@pytest.mark.parametrize(
    ("values", "finite"),
    [
        ([0.0, -1.5, 3e10], True),
        ([], True),
        ([1.0, math.nan], False),
        ([math.inf, 1.0], False),
        ([-math.inf, math.inf], False),  # inf - inf in a sum would be NaN: still False
        ([1.5e308, 1.5e308], True),  # the sum overflows: NumPy decides
        ([1.5e308, math.nan], False),
    ],
)
def test_all_finite_is_numpys_isfinite_all(values, finite):
    x = np.array(values, dtype=float)
    assert all_finite(x) is finite
    assert finite == bool(np.isfinite(x).all())
