"""The adaptation out of contact (impedance.control.adaptive.free_space): an
option, off by default; freeze or leak the integrals of (21)-(23) where the
measured force says "no contact", and nothing else."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.control.adaptive.free_space import OutOfContact
from impedance.control.adaptive.gains import AdaptiveGains
from impedance.control.adaptive.law import adaptive_law
from impedance.errors import GainsError, InvalidInputError
from impedance.model.robot import RobotModel
from impedance.model.trajectory import TrajectoryPoint
from tests.support.adaptive_cases import random_gains, random_reference, random_state

M = 2
INTEGRALS = slice(2 * M, None)
"""The integrals ∫ϖ, ∫ϖ ėᵀ, ∫ϖ eᵀ in the flat state (after e_m and ė_m)."""


def _inputs(rng, rows=12):
    gains = random_gains(rng, M)
    r = rng.uniform(-0.3, 0.3, (rows, M))
    dr = rng.uniform(-1.0, 1.0, (rows, M))
    reference = random_reference(rng, r)
    state = np.array([random_state(rng, M) for _ in range(rows)])
    return gains, reference, r, dr, state


def test_the_default_is_the_papers_law_bit_for_bit(rng):
    gains, reference, r, dr, state = _inputs(rng)
    f = rng.normal(size=(12, M))
    paper = adaptive_law(gains, reference, r, dr, state)
    for option in (None, OutOfContact(), OutOfContact("adapt", 100.0)):
        out = adaptive_law(gains, reference, r, dr, state, f, option)
        for a, b in zip(out, paper, strict=True):
            np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("mode", ["freeze", "leak"])
def test_only_the_integrals_change_and_only_out_of_contact(rng, mode):
    gains, reference, r, dr, state = _inputs(rng)
    f = rng.normal(scale=2.0, size=(12, M))
    f[::3] = 0.0  # some rows with no force at all
    option = OutOfContact(mode, force_threshold=1.5, leakage=0.7)
    free = np.linalg.norm(f, axis=1) < 1.5
    assert free.any()
    assert not free.all()
    paper = adaptive_law(gains, reference, r, dr, state)
    out = adaptive_law(gains, reference, r, dr, state, f, option)
    # everything but the integrals' derivative is the paper's
    for name in ("u0", "e", "de", "varpi", "A_hat", "B_hat", "c_hat", "e_m", "de_m"):
        np.testing.assert_array_equal(getattr(out, name), getattr(paper, name), err_msg=name)
    np.testing.assert_array_equal(
        out.dstate[:, : INTEGRALS.start], paper.dstate[:, : INTEGRALS.start]
    )
    np.testing.assert_array_equal(out.dstate[~free], paper.dstate[~free])
    expected = 0.0 if mode == "freeze" else -0.7 * state[free][:, INTEGRALS]
    np.testing.assert_array_equal(out.dstate[free][:, INTEGRALS], expected)
    # one sample at a time: the same
    for k in range(12):
        one = adaptive_law(
            gains, TrajectoryPoint(*(a[k] for a in reference)), r[k], dr[k], state[k], f[k], option
        )
        np.testing.assert_allclose(one.dstate, out.dstate[k], rtol=1e-15, atol=1e-15)


def test_the_option_needs_the_measured_force(rng):
    gains, reference, r, dr, state = _inputs(rng)
    with pytest.raises(InvalidInputError, match="needs the measured force"):
        adaptive_law(gains, reference, r, dr, state, None, OutOfContact("freeze"))


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"mode": "sleep"}, r"controller\.adaptation\.out_of_contact"),
        ({"mode": "freeze", "force_threshold": -1.0}, r"controller\.adaptation\.force_threshold"),
        ({"mode": "leak", "leakage": 0.0}, r"controller\.adaptation\.leakage"),
    ],
)
def test_bad_options_name_the_key(kwargs, key):
    with pytest.raises(GainsError, match=key):
        OutOfContact(**kwargs)


def test_the_controller_records_the_option_only_when_it_is_on():
    model = RobotModel.paper_arm()
    gains = AdaptiveGains.paper()
    plain = AdaptiveImpedanceController(model, gains)
    adapt = AdaptiveImpedanceController(model, gains, OutOfContact())
    frozen = AdaptiveImpedanceController(model, gains, OutOfContact("freeze", 0.5))
    assert plain.parameters() == adapt.parameters() == gains.as_dict()
    assert frozen.parameters()["adaptation"] == {
        "out_of_contact": "freeze",
        "force_threshold": 0.5,
        "leakage": 1.0,
    }
    with pytest.raises(InvalidInputError, match="OutOfContact"):
        AdaptiveImpedanceController(model, gains, "freeze")  # type: ignore[arg-type]
