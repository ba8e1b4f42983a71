"""A controller's diagnostics: the Diagnostics mapping (validation per shape
kind, read-only arrays, messages) and how a result exposes it
(``result.diagnostics[name]``, ``result.<name>``)."""

from __future__ import annotations

import dataclasses
import pickle

import numpy as np
import pytest

from impedance.errors import InvalidInputError
from impedance.results import Diagnostics
from impedance.signals import SignalSpec
from tests.support.result_factory import (
    ADAPTIVE_DIAGNOSTICS,
    DIAGNOSTIC_SPECS,
    make_arrays,
    make_result,
)

N, n, m = 6, 3, 2
"""Samples, joints and task axes of the direct Diagnostics tests (all different,
so a shape built from the wrong one is caught)."""

SPECS = {
    "scalar": SignalSpec("J", "energy", "scalar"),
    "joint": SignalSpec("N m", "friction torque", "joint"),
    "task": SignalSpec("m/s^2", "command", "task"),
    "task_matrix": SignalSpec("1/s", "damping", "task_matrix"),
    "vector": SignalSpec("", "anything", "vector"),
}
GOOD_SHAPES = {
    "scalar": (N,),
    "joint": (N, n),
    "task": (N, m),
    "task_matrix": (N, m, m),
    "vector": (N, 5),
}
BAD_SHAPES = {
    "scalar": [(N, 1), (N - 1,), (N, m)],
    "joint": [(N, m), (N - 1, n), (N, n, 1), (N,)],
    "task": [(N, n), (N + 1, m), (N, m, m), (N,)],
    "task_matrix": [(N, m), (N, m, n), (N, n, n), (N - 1, m, m)],
    "vector": [(N - 1, 5), (N + 1, 0)],
}


def diagnostics(**arrays) -> Diagnostics:
    return Diagnostics(arrays, {name: SPECS[name] for name in arrays}, N=N, n=n, m=m)


# --------------------------------------------------------------------------- Diagnostics


def test_every_kind_of_the_right_shape_is_accepted():
    d = diagnostics(**{kind: np.ones(shape) for kind, shape in GOOD_SHAPES.items()})
    assert list(d) == list(GOOD_SHAPES)
    assert len(d) == len(GOOD_SHAPES)
    for kind, shape in GOOD_SHAPES.items():
        assert d[kind].shape == shape
        assert d[kind].dtype == np.float64
        assert d.spec(kind) == SPECS[kind]
    assert repr(d) == "Diagnostics(scalar, joint, task, task_matrix, vector)"


@pytest.mark.parametrize(
    ("kind", "shape"), [(kind, shape) for kind, shapes in BAD_SHAPES.items() for shape in shapes]
)
def test_wrong_shapes_are_rejected_per_kind(kind, shape):
    with pytest.raises(InvalidInputError, match=rf"^diagnostics\['{kind}'\] \(") as info:
        diagnostics(**{kind: np.zeros(shape)})
    text = str(info.value)
    assert SPECS[kind].label in text
    assert f"{kind!r} signal of N={N} samples" in text
    assert f"got {shape}" in text
    if kind != "vector" and len(shape) >= 1:
        assert f"expected shape {GOOD_SHAPES[kind]}" in text


@pytest.mark.parametrize("shape", [(N,), (N, 5, 1)])
def test_vector_diagnostic_must_be_two_dimensional(shape):
    with pytest.raises(InvalidInputError, match=r"^diagnostics\['vector'\]"):
        diagnostics(vector=np.zeros(shape))


def test_arrays_and_specs_must_name_the_same_quantities():
    with pytest.raises(InvalidInputError, match=r"arrays \['a', 'b'\] and their specs \['a'\]"):
        Diagnostics(
            {"a": np.zeros((N, m)), "b": np.zeros((N, m))}, {"a": SPECS["task"]}, N=N, n=n, m=m
        )


@pytest.mark.parametrize(
    "spec",
    [
        SignalSpec("s", "time", "time"),
        SignalSpec("m", "x", "matrix"),  # type: ignore[arg-type]
        ("m", "x", "task"),
        None,
    ],
    ids=["time", "unknown-kind", "tuple", "none"],
)
def test_bad_specs_are_rejected(spec):
    with pytest.raises(InvalidInputError, match=r"^diagnostics\['x'\]: bad spec"):
        Diagnostics({"x": np.zeros((N, m))}, {"x": spec}, N=N, n=n, m=m)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_values_are_rejected(value):
    arr = np.zeros((N, m, m))
    arr[3, 1, 0] = value
    with pytest.raises(InvalidInputError, match=r"^diagnostics\['task_matrix'\] \(damping\): must"):
        diagnostics(task_matrix=arr)


@pytest.mark.parametrize(
    ("bad", "match"),
    [
        (np.full((N, m), "a"), "expected real numbers"),
        (np.zeros((N, m), dtype=complex), "expected real numbers"),
        (np.zeros((N, m), dtype=bool), "expected real numbers"),
        ([[0.0, 1.0], [2.0]], "not an array of numbers"),
    ],
    ids=["str", "complex", "bool", "ragged"],
)
def test_non_real_arrays_are_rejected(bad, match):
    with pytest.raises(InvalidInputError, match=rf"^diagnostics\['task'\]: {match}"):
        diagnostics(task=bad)


def test_missing_name_is_a_key_error_listing_the_names():
    d = diagnostics(task=np.zeros((N, m)), scalar=np.zeros(N))
    with pytest.raises(KeyError) as info:
        d["A_hat"]
    assert info.value.args[0] == "no diagnostic 'A_hat'; this run records: task, scalar"
    with pytest.raises(KeyError, match="this run records: task, scalar"):
        d.spec("A_hat")
    assert "A_hat" not in d
    assert d.get("A_hat") is None
    empty = Diagnostics({}, {}, N=N, n=n, m=m)
    with pytest.raises(KeyError) as info:
        empty["u0"]
    assert info.value.args[0] == "no diagnostic 'u0'; this run records: none"


def test_arrays_are_read_only_copies_and_specs_a_copy():
    source = np.arange(N * m, dtype=np.int64).reshape(N, m)
    d = diagnostics(task=source)
    assert d["task"].dtype == np.float64
    assert not d["task"].flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        d["task"][0, 0] = 1.0
    source[:] = -1
    np.testing.assert_array_equal(d["task"], np.arange(N * m).reshape(N, m))
    specs = d.specs
    specs["task"] = SPECS["scalar"]
    assert d.spec("task") == SPECS["task"]


def test_pickling_keeps_the_arrays_read_only():
    d = diagnostics(task=np.ones((N, m)), task_matrix=np.ones((N, m, m)))
    back = pickle.loads(pickle.dumps(d))
    assert list(back) == ["task", "task_matrix"]
    assert back.specs == d.specs
    for name in d:
        np.testing.assert_array_equal(back[name], d[name])
        assert not back[name].flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            back[name][0] = 0.0


# --------------------------------------------------------------------------- on a result


@pytest.mark.parametrize("controller", list(DIAGNOSTIC_SPECS))
def test_result_keeps_the_diagnostics_and_their_specs(controller):
    res = make_result(n_samples=20, controller=controller)
    arrays = make_arrays(n_samples=20, controller=controller)
    assert isinstance(res.diagnostics, Diagnostics)
    assert list(res.diagnostics) == list(DIAGNOSTIC_SPECS[controller])
    assert res.diagnostics.specs == DIAGNOSTIC_SPECS[controller]
    for name in res.diagnostics:
        np.testing.assert_array_equal(res.diagnostics[name], arrays[name])


def test_diagnostic_as_attribute():
    res = make_result(n_samples=20)
    for name in ADAPTIVE_DIAGNOSTICS:
        assert getattr(res, name) is res.diagnostics[name]
    assert res.A_hat.shape == (20, 2, 2)
    assert res.diagnostics.spec("A_hat").kind == "task_matrix"
    assert res.diagnostics.spec("c_hat").unit == "m/s^2"


def test_missing_diagnostic_attribute_names_what_the_run_records():
    classical = make_result(n_samples=20, controller="classical")
    with pytest.raises(AttributeError) as info:
        classical.A_hat  # noqa: B018
    assert str(info.value) == (
        "SimulationResult has no field or diagnostic 'A_hat' (this run's controller "
        "'classical' records: u0, c)"
    )
    assert not hasattr(classical, "varpi")
    assert getattr(classical, "e_m", None) is None
    np.testing.assert_array_equal(classical.c, classical.diagnostics["c"])
    with pytest.raises(AttributeError, match="no field or diagnostic 'nonsense'"):
        make_result(n_samples=20).nonsense  # noqa: B018


def test_result_from_a_diagnostics_object_is_validated_against_its_shape():
    res = make_result(n_samples=20)
    again = make_result(n_samples=20, diagnostics=res.diagnostics)
    for name in res.diagnostics:
        np.testing.assert_array_equal(again.diagnostics[name], res.diagnostics[name])
    with pytest.raises(InvalidInputError, match=r"^diagnostics\['u0'\].*N=30 samples"):
        make_result(n_samples=30, diagnostics=res.diagnostics)


@pytest.mark.parametrize(
    ("value", "match"),
    [
        ([("u0", np.zeros((20, 2)))], r"expected \{name: \(array, SignalSpec\)\}, got list"),
        ({"u0": np.zeros((20, 2))}, r"diagnostics\['u0'\]: expected an \(array, SignalSpec\) pair"),
        ({"u0": (np.zeros((20, 2)), "task")}, r"diagnostics\['u0'\]: expected an \(array, Signal"),
    ],
    ids=["list", "bare-array", "str-spec"],
)
def test_result_diagnostics_must_be_array_spec_pairs(value, match):
    with pytest.raises(InvalidInputError, match=match):
        make_result(n_samples=20, diagnostics=value)


def test_result_without_diagnostics():
    res = make_result(n_samples=20, diagnostics={})
    assert len(res.diagnostics) == 0
    assert not hasattr(res, "u0")


def test_missing_attribute_of_a_run_without_diagnostics_says_none():
    with pytest.raises(AttributeError, match=r"records: none\)"):
        make_result(n_samples=20, diagnostics={}).u0  # noqa: B018


# Moved from the container's tests: the adapted quantities are diagnostics now.


@pytest.mark.parametrize("name", ADAPTIVE_DIAGNOSTICS)
def test_extra_dimension_is_rejected_naming_the_diagnostic(name):
    bad = np.asarray(make_arrays(n_samples=20)[name])[..., None]
    with pytest.raises(InvalidInputError, match=rf"^diagnostics\['{name}'\] \(.*expected shape"):
        make_result(n_samples=20, **{name: bad})


@pytest.mark.parametrize("name", ADAPTIVE_DIAGNOSTICS)
def test_wrong_number_of_samples_is_rejected_naming_the_diagnostic(name):
    short = np.asarray(make_arrays(n_samples=20)[name])[:-1]
    with pytest.raises(InvalidInputError, match=rf"^diagnostics\['{name}'\] \(.*expected shape"):
        make_result(n_samples=20, **{name: short})


@pytest.mark.parametrize(
    ("name", "bad_shape", "expected"),
    [
        ("A_hat", (20, 2), "(20, 2, 2)"),
        ("B_hat", (20, 2, 3), "(20, 2, 2)"),
        ("u0", (20, 3), "(20, 2)"),
    ],
)
def test_message_gives_the_expected_numeric_shape(name, bad_shape, expected):
    with pytest.raises(InvalidInputError, match=rf"^diagnostics\['{name}'\] \(") as info:
        make_result(n_samples=20, **{name: np.zeros(bad_shape)})
    assert f"expected shape {expected}" in str(info.value)
    assert str(bad_shape) in str(info.value)


@pytest.mark.parametrize("name", ["A_hat", "c_hat"])
@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_diagnostics_are_rejected(name, value):
    arr = np.array(make_arrays(n_samples=20)[name], dtype=float)
    arr.reshape(-1)[7] = value
    with pytest.raises(InvalidInputError, match=rf"^diagnostics\['{name}'\] \(.*must be finite"):
        make_result(n_samples=20, **{name: arr})


def test_replace_keeps_the_diagnostics():
    res = make_result(n_samples=20)
    other = dataclasses.replace(res, message="x")
    assert list(other.diagnostics) == list(res.diagnostics)
    np.testing.assert_array_equal(other.B_hat, res.B_hat)


@pytest.mark.parametrize(
    ("name", "kind"), [("q", "joint"), ("save", "scalar"), ("", "scalar"), ("a b", "scalar")]
)
def test_diagnostic_names_must_be_usable(name, kind):
    shape = {"joint": (20, 2), "scalar": (20,)}[kind]
    with pytest.raises(InvalidInputError, match="diagnostics"):
        make_result(n_samples=20, diagnostics={name: (np.ones(shape), SignalSpec("", "x", kind))})
