"""The adaptive law of Section 4 (impedance.control.adaptive.law.adaptive_law):
``u_0``, eqs. (8) and (21)-(23), against an index-by-index implementation with
non-symmetric, non-diagonal ``P_1`` and full gains; broadcasting over runs;
wrong lengths refused.

Tolerances: a handful of flops on numbers of order 1-100, so rounding is
~1e-14 relative; 1e-12 leaves a margin while a transpose or sign slip is
>= 1e-3 relative.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance.control.adaptive.law import AdaptiveLawOutput, adaptive_law
from impedance.control.adaptive.state import AdaptiveState
from impedance.control.output import LawOutput
from impedance.errors import InvalidInputError
from impedance.model.trajectory import TrajectoryPoint
from tests.support.adaptive_cases import (
    N_STATES,
    assert_close,
    assert_law_matches,
    law_by_loops,
    paper_like_1d,
    random_gains,
    random_reference,
    random_state,
)


@pytest.mark.parametrize("m", [1, 2, 3])
def test_adaptive_law_entry_by_entry(rng, m):
    gains = random_gains(rng, m) if m > 1 else paper_like_1d()
    for _ in range(N_STATES):
        r = rng.uniform(-0.5, 0.5, m)
        dr = rng.uniform(-1.0, 1.0, m)
        ref = random_reference(rng, r)
        state = random_state(rng, m)
        out = adaptive_law(gains, ref, r, dr, state)
        expected = law_by_loops(gains, ref, r, dr, state)
        assert_law_matches(out, expected)
        # The derivative's blocks, through the named views of the state layout.
        blocks = ("d_e_m", "d_de_m", "d_int_varpi", "d_int_varpi_de", "d_int_varpi_e")
        for field, name in zip(AdaptiveState.view(out.dstate, m), blocks, strict=True):
            assert_close(field, expected[name], name)


def test_adaptive_law_output_fields():
    """AdaptiveLawOutput has the LawOutput fields and the adaptive diagnostics."""
    assert AdaptiveLawOutput._fields == (
        "u0",
        "e",
        "de",
        "varpi",
        "A_hat",
        "B_hat",
        "c_hat",
        "e_m",
        "de_m",
        "dstate",
    )


def test_adaptive_law_output_is_a_law_output(rng, paper_gains):
    r = np.array([0.1, 0.2])
    out = adaptive_law(paper_gains, random_reference(rng, r), r, np.zeros(2), random_state(rng, 2))
    assert isinstance(out, AdaptiveLawOutput)
    assert isinstance(out, LawOutput)
    assert out.dstate.shape == (AdaptiveState.size(2),)


def test_e_m_and_de_m_are_the_state(rng, paper_gains):
    """The reference-model error in the output is the state's, not recomputed."""
    r = np.array([0.1, 0.2])
    state = random_state(rng, 2)
    out = adaptive_law(paper_gains, random_reference(rng, r), r, np.zeros(2), state)
    np.testing.assert_array_equal(out.e_m, state[:2])
    np.testing.assert_array_equal(out.de_m, state[2:4])


@pytest.mark.parametrize("lead", [(7,), (3, 4)])
def test_adaptive_law_batch_equals_per_sample(rng, lead):
    m = 2
    gains = random_gains(rng, m)
    r = rng.uniform(-0.5, 0.5, (*lead, m))
    dr = rng.uniform(-1.0, 1.0, (*lead, m))
    ref = random_reference(rng, r)
    states = random_state(rng, m, lead)
    batch = adaptive_law(gains, ref, r, dr, states)
    assert batch.A_hat.shape == (*lead, m, m)
    assert batch.dstate.shape == states.shape
    for idx in np.ndindex(*lead):
        single = adaptive_law(
            gains, TrajectoryPoint(*(x[idx] for x in ref)), r[idx], dr[idx], states[idx]
        )
        for name, a, b in zip(batch._fields, batch, single, strict=True):
            # matmul over a stack may round differently from a single product: ~ulps
            np.testing.assert_allclose(a[idx], b, rtol=1e-13, atol=1e-13, err_msg=name)


def test_adaptive_law_broadcasts_a_shared_state(rng, paper_gains):
    """One state against a run of tip samples: broadcast like the other arguments."""
    r = rng.uniform(-0.5, 0.5, (5, 2))
    ref = random_reference(rng, r)
    state = random_state(rng, 2)
    batch = adaptive_law(paper_gains, ref, r, np.zeros((5, 2)), state)
    assert batch.e_m.shape == (5, 2)
    for k in range(5):
        one = adaptive_law(
            paper_gains, TrajectoryPoint(*(x[k] for x in ref)), r[k], np.zeros(2), state
        )
        np.testing.assert_allclose(batch.u0[k], one.u0, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize(
    ("r", "state", "p_d"),
    [
        (np.zeros(3), np.zeros(14), np.zeros(2)),  # r too long
        (np.zeros(2), np.zeros(13), np.zeros(2)),  # state too short
        (np.zeros(2), np.zeros(14), np.zeros(1)),  # reference too short
        (np.zeros((4, 3)), np.zeros(14), np.zeros(2)),  # a run with the wrong task length
        (np.zeros((4, 2)), np.zeros((3, 14)), np.zeros(2)),  # leading axes that do not broadcast
    ],
)
def test_adaptive_law_rejects_wrong_lengths(paper_gains, r, state, p_d):
    """The compiled kernel does not check bounds, so the law checks every length
    and refuses with a package error instead of reading past an array."""
    ref = TrajectoryPoint(p_d, np.zeros_like(p_d), np.zeros_like(p_d))
    with pytest.raises(
        InvalidInputError, match=r"adaptive_law: .*length 2 and a state of length 14"
    ):
        adaptive_law(paper_gains, ref, r, np.zeros_like(r), state)
