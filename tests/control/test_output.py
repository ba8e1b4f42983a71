"""What a controller gives back (impedance.control.output): ControlOutput's
torque and law, its state derivative ``dstate`` and the deprecated
``state_dot``; the LawOutput protocol; the Kinematics of a run."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from impedance.control.output import ControlOutput, Kinematics, LawOutput
from tests.support.adaptive_cases import controller_for, random_gains, random_inputs


@pytest.fixture
def output(rng, paper_arm) -> ControlOutput:
    ctrl = controller_for(paper_arm, random_gains(rng))
    q, dq, f, ref, state = random_inputs(rng, paper_arm, 2)
    return ctrl.compute(0.0, q, dq, f, ref, state)


def test_control_output_fields(output):
    assert ControlOutput._fields == ("tau", "law")
    assert output.tau.shape == (2,)
    assert isinstance(output.law, LawOutput)


def test_dstate_is_the_laws(output):
    assert output.dstate is output.law.dstate
    assert output.dstate.shape == (3 * 2 + 2 * 4,)
    # A different law output gives a different derivative: dstate is read, not stored.
    other = ControlOutput(output.tau, output.law._replace(dstate=np.zeros(14)))
    np.testing.assert_array_equal(other.dstate, np.zeros(14))
    assert np.max(np.abs(output.dstate)) > 0.0


def test_state_dot_is_deprecated(output):
    with pytest.warns(DeprecationWarning, match=r"state_dot is deprecated; use .*\.dstate"):
        value = output.state_dot
    np.testing.assert_array_equal(value, output.dstate)


def test_dstate_does_not_warn(output):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        output.dstate  # noqa: B018


def test_law_output_protocol_needs_every_field():
    class Partial:
        u0 = e = de = np.zeros(2)  # no dstate

    class Full(Partial):
        dstate = np.zeros(0)

    assert not isinstance(Partial(), LawOutput)
    assert isinstance(Full(), LawOutput)


def test_kinematics_batch_is_the_models(rng, paper_arm):
    ctrl = controller_for(paper_arm, random_gains(rng))
    q, dq = rng.uniform(-1.0, 1.0, (5, 2)), rng.uniform(-1.0, 1.0, (5, 2))
    kin = ctrl.kinematics_batch(q, dq)
    assert isinstance(kin, Kinematics)
    assert Kinematics._fields == ("r", "dr", "J", "drift", "R")
    for got, want in zip(kin, paper_arm.kinematics_batch(q, dq), strict=True):
        np.testing.assert_array_equal(got, want)
    assert kin.J.shape == (5, 2, 2)
