"""What every controller shares (impedance.control.controller.TaskSpaceController),
for each of the three: the adaptive law and the two baselines.

* ``diagnostics()`` records exactly the ``DIAGNOSTICS`` names, with the shapes
  their SignalSpec kinds give, one sample or a run;
* ``parameters()`` is JSON-serialisable and rebuilds the same controller;
* ``compute_batch`` and the vectorised ``law`` equal sample-by-sample calls;
* with an exact model the closed loop is ``ddr = u_0`` (the shared torque map);
* the constructor refuses what the law cannot use.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.control.adaptive.gains import AdaptiveGains
from impedance.control.baselines.classical import ClassicalImpedanceController
from impedance.control.baselines.force_tracking import ForceTrackingImpedanceController
from impedance.control.controller import TaskSpaceController
from impedance.control.output import LawOutput
from impedance.errors import InvalidInputError
from impedance.model.robot import RobotModel
from impedance.model.trajectory import TrajectoryPoint
from impedance.signals import SignalSpec, expected_shape
from tests.support.adaptive_cases import (
    ACC_TOL,
    own_copy,
    random_inputs,
    random_reference,
    task_acceleration,
)

KINDS = ["adaptive", "classical", "force-tracking"]

EXPECTED_DIAGNOSTICS = {
    "adaptive": ["u0", "e_m", "de_m", "varpi", "A_hat", "B_hat", "c_hat", "V"],
    "classical": ["u0", "c"],
    "force-tracking": ["u0", "c", "z"],
}
"""What each controller records (docs: results diagnostics)."""


def make(kind: str, robot: RobotModel) -> TaskSpaceController:
    """A controller of ``kind`` on its own copy of ``robot`` (non-trivial gains)."""
    model = own_copy(robot)
    if kind == "adaptive":
        return AdaptiveImpedanceController(model, AdaptiveGains.paper())
    impedance = {
        "M_m": [[1.5, 0.2], [0.2, 0.8]],
        "D_m": [[20.0, 1.0], [-2.0, 15.0]],
        "K_m": [300.0, 500.0],
        "f_d": [2.0, -3.0],
    }
    if kind == "classical":
        return ClassicalImpedanceController(model, **impedance)
    return ForceTrackingImpedanceController(model, **impedance, K_I=4.0, normal=[1.0, -1.0])


def _inputs(rng, robot, ctrl):
    q, dq, f, ref, _ = random_inputs(rng, robot, 2)
    state = rng.uniform(-0.05, 0.05, ctrl.state_size)
    return q, dq, f, ref, state


@pytest.mark.parametrize("kind", KINDS)
def test_name_and_diagnostics_declared(paper_arm, kind):
    ctrl = make(kind, paper_arm)
    assert ctrl.name == kind
    assert list(ctrl.DIAGNOSTICS) == EXPECTED_DIAGNOSTICS[kind]
    for name, spec in ctrl.DIAGNOSTICS.items():
        assert isinstance(spec, SignalSpec), name
        assert spec.kind in ("task", "task_matrix", "scalar"), name
        assert spec.label, name
    assert ctrl.DIAGNOSTICS["u0"].unit == "m/s^2"


@pytest.mark.parametrize("kind", KINDS)
def test_diagnostics_of_one_sample(rng, paper_arm, kind):
    ctrl = make(kind, paper_arm)
    out = ctrl.compute(0.0, *_inputs(rng, paper_arm, ctrl))
    diagnostics = ctrl.diagnostics(out.law)
    assert list(diagnostics) == list(ctrl.DIAGNOSTICS)
    m, n = ctrl.dim, ctrl.model.nq
    for name, value in diagnostics.items():
        shape = expected_shape(ctrl.DIAGNOSTICS[name].kind, 1, n, m)[1:]
        assert np.shape(value) == shape, name
        if name != "V":  # not a law output: tests/control/test_adaptive_controller.py
            np.testing.assert_array_equal(value, getattr(out.law, name), err_msg=name)
        assert np.all(np.isfinite(value)), name


@pytest.mark.parametrize("kind", KINDS)
def test_diagnostics_of_a_run(rng, paper_arm, kind):
    """compute_batch's law output gives (N, ...) diagnostics, as a result stores them."""
    ctrl = make(kind, paper_arm)
    samples = [_inputs(rng, paper_arm, ctrl) for _ in range(5)]
    q, dq, f = (np.array([s[i] for s in samples]) for i in range(3))
    ref = TrajectoryPoint(*(np.array([s[3][k] for s in samples]) for k in range(3)))
    states = np.array([s[4] for s in samples])
    tau, law = ctrl.compute_batch(q, dq, f, ref, states)
    assert tau.shape == (5, 2)
    assert law.dstate.shape == (5, ctrl.state_size)
    diagnostics = ctrl.diagnostics(law)
    assert list(diagnostics) == list(ctrl.DIAGNOSTICS)
    for name, value in diagnostics.items():
        assert np.shape(value) == expected_shape(ctrl.DIAGNOSTICS[name].kind, 5, 2, 2), name
    for k, (qk, dqk, fk, refk, xk) in enumerate(samples):
        out = ctrl.compute(0.0, qk, dqk, fk, refk, xk)
        np.testing.assert_allclose(tau[k], out.tau, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(law.dstate[k], out.dstate, rtol=1e-12, atol=1e-14)
        for name, value in ctrl.diagnostics(out.law).items():
            np.testing.assert_allclose(
                diagnostics[name][k], value, rtol=1e-12, atol=1e-13, err_msg=name
            )


@pytest.mark.parametrize("kind", KINDS)
def test_parameters_are_json_and_rebuild_the_controller(rng, paper_arm, kind):
    ctrl = make(kind, paper_arm)
    params = ctrl.parameters()
    again = json.loads(json.dumps(params))
    assert again == params
    if kind == "adaptive":
        assert params == ctrl.gains.as_dict()
        rebuilt = AdaptiveImpedanceController(
            ctrl.model, AdaptiveGains.create(2, **{k: v for k, v in again.items()})
        )
    elif kind == "classical":
        assert set(params) == {"M_m", "D_m", "K_m", "f_d"}
        rebuilt = ClassicalImpedanceController(ctrl.model, **again)
    else:
        assert set(params) == {"M_m", "D_m", "K_m", "f_d", "K_I", "normal", "contact_force"}
        np.testing.assert_allclose(params["normal"], np.array([1.0, -1.0]) / np.sqrt(2.0))
        rebuilt = ForceTrackingImpedanceController(ctrl.model, **again)
    # Equal, up to the last ulp of the normal (normalising a unit vector again rounds).
    rebuilt_params = rebuilt.parameters()
    assert rebuilt_params.keys() == params.keys()
    for key, value in params.items():
        np.testing.assert_allclose(rebuilt_params[key], value, rtol=4e-16, atol=0, err_msg=key)
    inputs = _inputs(rng, paper_arm, ctrl)
    for a, b in zip(ctrl.compute(0.0, *inputs).law, rebuilt.compute(0.0, *inputs).law, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("kind", KINDS)
def test_law_broadcasts_over_a_run(rng, paper_arm, kind):
    """One vectorised call over N samples equals N single calls, field by field."""
    ctrl = make(kind, paper_arm)
    lead = (7,)
    r, dr, f = (rng.normal(scale=0.3, size=(*lead, 2)) for _ in range(3))
    ref = random_reference(rng, r)
    states = rng.normal(scale=0.05, size=(*lead, ctrl.state_size))
    batch = ctrl.law(ref, r, dr, f, states)
    assert isinstance(batch, LawOutput)
    for k in range(lead[0]):
        one = ctrl.law(TrajectoryPoint(ref.p[k], ref.v[k], ref.a[k]), r[k], dr[k], f[k], states[k])
        assert type(one) is type(batch)
        for name, a, b in zip(batch._fields, batch, one, strict=True):
            np.testing.assert_allclose(a[k], b, rtol=1e-13, atol=1e-13, err_msg=name)


@pytest.mark.parametrize("kind", KINDS)
def test_closed_loop_is_u0_with_exact_model(rng, any_robot, kind):
    ctrl = make(kind, any_robot)
    for _ in range(4):
        q, dq, f, ref, state = _inputs(rng, any_robot, ctrl)
        out = ctrl.compute(0.0, q, dq, f, ref, state)
        assert isinstance(out.law, LawOutput)
        assert out.dstate.shape == (ctrl.state_size,)
        ddr = task_acceleration(any_robot, q, dq, any_robot.forward_dynamics(q, dq, out.tau, f))
        u0 = out.law.u0
        np.testing.assert_allclose(ddr, u0, rtol=0.0, atol=ACC_TOL * max(1.0, np.abs(u0).max()))


@pytest.mark.parametrize("kind", KINDS)
def test_errors_are_reference_minus_measured(rng, paper_arm, kind):
    ctrl = make(kind, paper_arm)
    r, dr = rng.normal(size=2), rng.normal(size=2)
    ref = random_reference(rng, r)
    out = ctrl.law(ref, r, dr, np.zeros(2), np.zeros(ctrl.state_size))
    np.testing.assert_array_equal(out.e, ref.p - r)
    np.testing.assert_array_equal(out.de, ref.v - dr)


@pytest.mark.parametrize("kind", KINDS)
def test_initial_state_has_the_state_size(paper_arm, kind):
    ctrl = make(kind, paper_arm)
    x0 = ctrl.initial_state(np.zeros(2), np.zeros(2))
    assert x0.shape == (ctrl.state_size,)
    assert ctrl.state_size == {"adaptive": 14, "classical": 0, "force-tracking": 2}[kind]
    np.testing.assert_array_equal(x0, 0.0)


@pytest.mark.parametrize(
    "kind",
    [
        "adaptive",
        "classical",
        pytest.param("force-tracking"),
    ],
)
def test_a_pinocchio_model_is_not_a_robot_model(paper_arm, kind):
    build = {
        "adaptive": lambda m: AdaptiveImpedanceController(m, AdaptiveGains.paper()),
        "classical": lambda m: ClassicalImpedanceController(m, f_d=[1.0, 1.0]),
        "force-tracking": lambda m: ForceTrackingImpedanceController(
            m, f_d=[1.0, 1.0], normal=[1.0, -1.0]
        ),
    }[kind]
    with pytest.raises(InvalidInputError, match="model must be a RobotModel, got Model"):
        build(paper_arm.pin_model)


@pytest.mark.parametrize("kind", ["classical", "force-tracking"])
def test_baselines_take_a_redundant_task(kind, rng):
    """m = 1 < n = 2: the baselines build on a redundant task and command a
    finite torque (the operational form; its equations are tested in
    tests/control/test_operational.py)."""
    one_axis = RobotModel.from_example_robot_data("double_pendulum_simple", "link3", ("y",))
    build = {
        "classical": lambda m: ClassicalImpedanceController(m, f_d=[1.0]),
        "force-tracking": lambda m: ForceTrackingImpedanceController(m, f_d=[1.0], normal=[1.0]),
    }[kind]
    ctrl = build(one_axis)
    q, dq = np.array([0.3, 0.8]), np.array([0.1, -0.2])
    ref = TrajectoryPoint(np.array([0.1]), np.array([0.0]), np.array([0.0]))
    out = ctrl.compute(0.0, q, dq, np.array([0.5]), ref, np.zeros(ctrl.state_size))
    assert out.tau.shape == (2,)
    assert np.all(np.isfinite(out.tau))
