"""SimulationResult, the container: validation of the plant's fields, the
controller's state and the metadata; read-only arrays; sampling.

The diagnostics are tested in test_diagnostics.py, files in test_storage.py,
CSV in test_export.py, metrics in test_metrics.py.
"""

from __future__ import annotations

import dataclasses
import pickle

import numpy as np
import pytest

from impedance.errors import InvalidInputError
from impedance.model.spec import RobotSpec
from impedance.results import FIELDS, SimulationResult
from impedance.results.fields import CONTROLLER_STATE
from tests.support.result_factory import held, make_arrays, make_result, robot_spec, truncated

ARRAY_NAMES = list(FIELDS)


# --------------------------------------------------------------------------- construction


def test_fields_cover_every_array_field_of_the_dataclass():
    names = [f.name for f in dataclasses.fields(SimulationResult)]
    assert names[: len(FIELDS)] == list(FIELDS)
    assert names[len(FIELDS) :] == [
        "diagnostics",
        "controller",
        "controller_parameters",
        "controller_state",
        "robot",
        "environment",
        "scenario",
        "stats",
        "complete",
        "message",
        "contact_state",
        "contact_intervals",
    ]
    assert FIELDS["tau"].unit == "N m"
    assert FIELDS["t"].kind == "time"
    assert FIELDS["q"].kind == "joint"
    assert FIELDS["f"].kind == "task"
    assert CONTROLLER_STATE.kind == "vector"
    # The controller's quantities are no longer plant fields.
    assert not {"u0", "e_m", "de_m", "varpi", "A_hat", "B_hat", "c_hat"} & set(FIELDS)


def test_shape_properties():
    res = make_result(n_samples=50, n=3, m=2)
    assert (res.n_samples, res.n_joints, res.task_dim) == (50, 3, 2)
    assert res.horizon == pytest.approx(10.0)
    assert res.task_axes == ("x", "y")
    assert res.named_axes is True
    assert res.A_hat.shape == (50, 2, 2)
    assert res.tau.shape == (50, 3)
    assert res.controller_state.shape == (50, 3 * 2 + 2 * 2 * 2)
    assert "synthetic" in repr(res)
    assert "N=50" in repr(res)
    assert "controller='adaptive'" in repr(res)


def test_repr_marks_an_incomplete_run():
    partial = truncated(make_result(n_samples=20), 5)
    assert "incomplete: 'stopped at t_fail'" in repr(partial)
    assert "complete)" in repr(make_result(n_samples=20))


def test_name_is_the_scenarios_or_simulation():
    assert make_result(scenario={"name": "plain"}).name == "plain"
    for scenario in ({}, {"name": ""}):
        unnamed = make_result(scenario=scenario)
        assert unnamed.name == "simulation"
        assert "scenario='simulation'" in repr(unnamed)


def test_task_axes_come_from_the_robot():
    spec = dataclasses.replace(robot_spec(), task_axes=("y", "z"))
    res = make_result(robot=spec)
    assert res.task_axes == ("y", "z")
    assert res.named_axes is True


def test_task_axes_default_to_numbers_without_a_robot():
    res = make_result(robot=None)
    assert res.task_axes == ("1", "2")
    assert res.named_axes is False
    assert make_result(n=4, m=4).task_axes == ("1", "2", "3", "4")  # no robot for m > 3
    # The scenario's robot table no longer names the axes: result.robot does.
    res = make_result(robot=None, scenario={"robot": {"task_axes": ["x", "y"]}})
    assert res.task_axes == ("1", "2")


@pytest.mark.parametrize("name", ARRAY_NAMES)
def test_extra_dimension_is_rejected_naming_the_field(name):
    arrays = make_arrays(n_samples=20)
    bad = np.asarray(arrays[name])[..., None]
    with pytest.raises(InvalidInputError, match=rf"^{name} \(.*expected shape") as info:
        make_result(n_samples=20, **{name: bad})
    assert str(bad.shape) in str(info.value)


@pytest.mark.parametrize("name", [n for n in ARRAY_NAMES if n != "t"])
def test_wrong_number_of_samples_is_rejected_naming_the_field(name):
    arrays = make_arrays(n_samples=20)
    with pytest.raises(InvalidInputError, match=rf"^{name} \(.*expected shape"):
        make_result(n_samples=20, **{name: np.asarray(arrays[name])[:-1]})


def test_wrong_length_t_is_reported_against_q():
    with pytest.raises(InvalidInputError, match=r"^q \(joint position\): expected shape \(N, n\)"):
        make_result(n_samples=20, t=np.linspace(0, 1, 19))


@pytest.mark.parametrize(
    ("name", "bad_shape", "expected"),
    [
        ("tau", (20, 3), "(20, 2)"),
        ("e", (20, 3), "(20, 2)"),
        ("f", (20, 2, 2), "(20, 2)"),
        ("controller_state", (19, 14), "(20, 14)"),
    ],
)
def test_message_gives_the_expected_numeric_shape(name, bad_shape, expected):
    with pytest.raises(InvalidInputError, match=rf"^{name} \(") as info:
        make_result(n_samples=20, **{name: np.zeros(bad_shape)})
    assert "expected shape" in str(info.value)
    assert expected in str(info.value)
    assert str(bad_shape) in str(info.value)


@pytest.mark.parametrize("bad_shape", [(20,), (20, 3, 1)])
def test_controller_state_must_be_two_dimensional(bad_shape):
    with pytest.raises(InvalidInputError, match=r"^controller_state \(.*expected shape") as info:
        make_result(n_samples=20, controller_state=np.zeros(bad_shape))
    assert str(bad_shape) in str(info.value)


def test_empty_run_is_rejected():
    with pytest.raises(InvalidInputError, match=r"^t \(time\).*N >= 1"):
        SimulationResult(**{name: np.zeros((0,) * (1 if name == "t" else 2)) for name in FIELDS})


@pytest.mark.parametrize("name", ["t", "q", "tau", "f", "controller_state"])
@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_values_are_rejected(name, value):
    arr = np.array(make_arrays(n_samples=20)[name], dtype=float)
    arr.reshape(-1)[7] = value
    with pytest.raises(InvalidInputError, match=rf"^{name} \(.*must be finite"):
        make_result(n_samples=20, **{name: arr})


@pytest.mark.parametrize(
    "bad",
    [
        np.full((20, 2), "a"),
        np.zeros((20, 2), dtype=complex),
        np.zeros((20, 2), dtype=bool),
        np.full((20, 2), None),
        [[0.0, 1.0], [2.0]],
    ],
    ids=["str", "complex", "bool", "object", "ragged"],
)
def test_non_real_arrays_are_rejected(bad):
    with pytest.raises(InvalidInputError, match=r"^dq \("):
        make_result(n_samples=20, dq=bad)
    with pytest.raises(InvalidInputError, match=r"^controller_state \("):
        make_result(n_samples=20, controller_state=bad)


def test_integer_arrays_become_float():
    arrays = make_arrays(n_samples=20)
    res = make_result(n_samples=20, f_d=np.full((20, 2), 5, dtype=np.int64))
    assert res.f_d.dtype == np.float64
    np.testing.assert_array_equal(res.f_d, arrays["f_d"])
    state = make_result(n_samples=20, controller_state=np.ones((20, 3), dtype=np.int32))
    assert state.controller_state.dtype == np.float64


@pytest.mark.parametrize("k", [0, 5, 18])
def test_time_must_increase_strictly(k):
    t = np.linspace(0.0, 10.0, 20)
    t[k + 1] = t[k]
    with pytest.raises(
        InvalidInputError, match=rf"^t \(time\): must be strictly increasing; t\[{k}\]"
    ):
        make_result(n_samples=20, t=t)


def test_single_sample_result_is_allowed():
    res = truncated(make_result(n_samples=20), 1)
    assert res.n_samples == 1
    assert res.horizon == 0.0


def test_controller_state_of_any_length_and_none_for_none():
    assert make_result(n_samples=20, controller="classical").controller_state.shape == (20, 0)
    assert make_result(n_samples=20, controller_state=None).controller_state.shape == (20, 0)
    res = make_result(n_samples=20, controller_state=np.ones((20, 5)))
    assert res.controller_state.shape == (20, 5)


def test_metadata_types_are_checked():
    with pytest.raises(InvalidInputError, match="complete"):
        make_result(complete="yes")
    with pytest.raises(InvalidInputError, match="message"):
        make_result(message=None)
    with pytest.raises(InvalidInputError, match="controller: expected a str"):
        dataclasses.replace(make_result(n_samples=20), controller=None)
    with pytest.raises(InvalidInputError, match="scenario: expected a dict"):
        make_result(scenario=["not", "a", "dict"])
    with pytest.raises(InvalidInputError, match="environment: expected a dict"):
        make_result(environment="spring")
    with pytest.raises(InvalidInputError, match="stats must be JSON-serialisable"):
        make_result(stats={"solver": object()})
    with pytest.raises(InvalidInputError, match="stats must be JSON-serialisable"):
        make_result(stats={"wall_time_s": float("nan")})
    with pytest.raises(InvalidInputError, match="environment must be JSON-serialisable"):
        make_result(environment={"stiffness": float("inf")})
    with pytest.raises(InvalidInputError, match="controller_parameters: expected a dict"):
        make_result(controller_parameters=[1.0])
    with pytest.raises(InvalidInputError, match="controller_parameters must be JSON-serialisable"):
        make_result(controller_parameters={"K_I": float("nan")})


def test_metadata_is_json_normalised_and_copied():
    scenario = {"name": "s", "robot": {"task_axes": ("x", "y")}, "gain": np.float64(1.5)}
    stats = {"nfev": np.int64(12), "rtol": 1e-8, "q0": np.array([0.1, 0.2])}
    environment = {"kind": "linear_spring", "stiffness": np.eye(2) * 150.0}
    parameters = {"M_m": np.eye(2), "K_I": np.float32(0.5), "axes": ("x", "y")}
    res = make_result(
        scenario=scenario, stats=stats, environment=environment, controller_parameters=parameters
    )
    assert res.scenario == {"name": "s", "robot": {"task_axes": ["x", "y"]}, "gain": 1.5}
    assert res.stats == {"nfev": 12, "rtol": 1e-8, "q0": [0.1, 0.2]}
    assert res.environment == {"kind": "linear_spring", "stiffness": [[150.0, 0.0], [0.0, 150.0]]}
    assert res.controller_parameters == {
        "M_m": [[1.0, 0.0], [0.0, 1.0]],
        "K_I": 0.5,
        "axes": ["x", "y"],
    }
    parameters["K_I"] = 9.0
    assert res.controller_parameters["K_I"] == 0.5
    assert type(res.stats["nfev"]) is int
    scenario["name"] = "changed"
    assert res.scenario["name"] == "s"


def test_robot_must_be_a_spec_that_fits_the_run():
    with pytest.raises(InvalidInputError, match="robot: expected a RobotSpec"):
        make_result(robot={"urdf": "planar_2link.urdf"})
    three_joints = dataclasses.replace(robot_spec(), joint_names=("a", "b", "c"))
    with pytest.raises(InvalidInputError, match=r"robot: .*do not fit the run's m=2, n=2"):
        make_result(robot=three_joints)
    assert make_result(robot=None).robot is None


_BUG = (
    "package bug: RobotSpec accepts any strings as task_axes (impedance/model/spec.py "
    "__post_init__); RobotModel's _check_task_axes rejects them"
)


@pytest.mark.parametrize(
    "axes",
    [
        ["x"],
        pytest.param(["x", "x"]),
        ["x", 2],
        "xy",
        pytest.param(["x", "y z"]),
        pytest.param(["x", ""]),
    ],
    ids=["too-few", "duplicate", "not-str", "string", "space", "empty"],
)
def test_bad_task_axes_are_rejected(axes):
    with pytest.raises(InvalidInputError, match=r"task.axes"):
        make_result(robot=dataclasses.replace(robot_spec(), task_axes=axes))


def test_robot_spec_of_the_factory_loads():
    """The factory's spec names a real robot (the viewer tests draw synthetic runs)."""
    spec = make_result().robot
    assert isinstance(spec, RobotSpec)
    assert spec.as_dict()["task_axes"] == ["x", "y"]
    assert RobotSpec.from_dict(spec.as_dict()) == spec


# --------------------------------------------------------------------------- read-only


@pytest.mark.parametrize("name", [*ARRAY_NAMES, "controller_state"])
def test_arrays_are_read_only(name):
    res = make_result(n_samples=20)
    arr = getattr(res, name)
    assert not arr.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        arr[0] = 1.0


def test_fields_cannot_be_reassigned():
    res = make_result(n_samples=20)
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.q = np.zeros((20, 2))
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.diagnostics = {}


def test_result_does_not_alias_the_callers_arrays():
    arrays = make_arrays(n_samples=20)
    q = np.array(arrays["q"])
    state = np.array(arrays["controller_state"])
    res = make_result(n_samples=20, q=q, controller_state=state)
    q[:] = 99.0
    state[:] = 99.0
    assert q.flags.writeable
    np.testing.assert_array_equal(res.q, arrays["q"])
    np.testing.assert_array_equal(res.controller_state, arrays["controller_state"])


def test_pickled_result_stays_read_only():
    res = make_result(n_samples=20)
    back = pickle.loads(pickle.dumps(res))
    np.testing.assert_array_equal(back.A_hat, res.A_hat)
    np.testing.assert_array_equal(back.controller_state, res.controller_state)
    assert all(not arr.flags.writeable for arr in back.arrays().values())
    assert not back.controller_state.flags.writeable
    assert all(not arr.flags.writeable for arr in back.diagnostics.values())
    assert back.scenario == res.scenario
    assert back.robot == res.robot
    assert back.controller == "adaptive"


# --------------------------------------------------------------------------- sample


def test_sample_is_the_nearest_index():
    res = make_result(n_samples=11)  # t = 0, 1, ..., 10
    assert res.sample(0.0) == 0
    assert res.sample(3.4) == 3
    assert res.sample(3.6) == 4
    assert res.sample(3.5) == 3  # tie: the earlier sample
    assert res.sample(10.0) == 10
    assert res.sample(-5.0) == 0
    assert res.sample(50.0) == 10
    assert res.sample(np.float64(7.2)) == 7


@pytest.mark.parametrize("bad", [np.nan, np.inf, "3", None, True])
def test_sample_rejects_non_numbers(bad):
    res = make_result(n_samples=11)
    with pytest.raises(InvalidInputError, match="sample"):
        res.sample(bad)


def test_a_held_run_is_the_run_then_its_last_sample_repeated():
    """tests.support's ``held`` (the browser's long Panda animation): every
    sample kept, the last one repeated at the sample period up to the horizon."""
    run = make_result(n_samples=101, controller="adaptive")  # 10 s, 0.1 s apart
    long = held(run, 20.0)
    assert long.horizon == pytest.approx(20.0)
    assert long.n_samples == 201
    np.testing.assert_allclose(np.diff(long.t), 0.1, rtol=1e-12)
    for name, arr in run.arrays().items():
        if name != "t":
            np.testing.assert_array_equal(getattr(long, name)[:101], arr)
            np.testing.assert_array_equal(getattr(long, name)[101:], np.repeat(arr[-1:], 100, 0))
    for name, arr in run.diagnostics.items():
        np.testing.assert_array_equal(long.diagnostics[name][-1], arr[-1])
    np.testing.assert_array_equal(long.controller_state[-1], run.controller_state[-1])
    with pytest.raises(ValueError, match="already covers"):
        held(run, 5.0)
