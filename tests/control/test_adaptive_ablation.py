"""The ablations of the adaptive law (AdaptiveGains.adapting; the controller
kinds ``adaptive-frozen`` and ``adaptive-c-only``, docs/baselines.md): an
estimate left out of ``adapting`` has its rate zeroed in the kernel's
parameters and stays at its initial value, exactly; the full law's parameters
and arithmetic are the ones it had before, to the bit.

Tolerances: a held estimate is ``X(0) + 0 · (...)``, so it equals ``X(0)``
bit for bit (case 1 of tests/support/tolerance.py); the frozen law against its
closed form ``u_0 = r̈_d + Â(0) ė + B̂(0) e - ĉ(0)`` is one evaluation by two
implementations (case 2, ``evaluated``).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import impedance
from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.control.adaptive.gains import ADAPTED_ESTIMATES, AdaptiveGains
from impedance.control.adaptive.law import adaptive_law
from impedance.errors import GainsError
from impedance.scenario import CONTROLLERS, controller_kinds, load_scenario
from tests.support.adaptive_cases import (
    N_STATES,
    paper_like_1d,
    random_gains,
    random_reference,
    random_state,
)
from tests.support.tolerance import evaluated, scale_of

ORDER = ("P_1", "P_2", "Q_a", "Q_b", "Q_c", "A_m", "B_m", "A_hat0", "B_hat0")
RATE = {"A_hat": "Q_a", "B_hat": "Q_b", "c_hat": "Q_c"}


@pytest.mark.parametrize("adapting", [(), ("c_hat",), ("A_hat", "B_hat"), ADAPTED_ESTIMATES])
def test_a_held_estimates_rate_is_zero_in_the_law_parameters_only(adapting):
    full = AdaptiveGains.paper()
    gains = dataclasses.replace(full, adapting=adapting)
    stack, c_hat0 = gains.law_parameters
    held = {RATE[name] for name in ADAPTED_ESTIMATES if name not in adapting}
    for k, name in enumerate(ORDER):
        expected = np.zeros((2, 2)) if name in held else getattr(full, name)
        np.testing.assert_array_equal(stack[k], expected, err_msg=name)
        np.testing.assert_array_equal(getattr(gains, name), getattr(full, name), err_msg=name)
    np.testing.assert_array_equal(c_hat0, full.c_hat0)


def test_the_full_laws_parameters_are_its_fields_to_the_bit():
    """The default adapts all three, and its stack is the fields, unmasked."""
    gains = AdaptiveGains.paper()
    assert gains.adapting == ADAPTED_ESTIMATES
    stack = gains.law_parameters[0]
    np.testing.assert_array_equal(stack, np.stack([getattr(gains, n) for n in ORDER]))


def test_adapting_is_checked_and_kept_in_its_canonical_order():
    gains = AdaptiveGains.paper()
    again = dataclasses.replace(gains, adapting=["c_hat", "A_hat"])
    assert again.adapting == ("A_hat", "c_hat")
    for bad in ["c_hat", ("c",), ("c_hat", "c_hat"), None, 3]:
        with pytest.raises(GainsError, match="adapting"):
            dataclasses.replace(gains, adapting=bad)


def test_adapting_round_trips_through_as_dict():
    gains = AdaptiveGains.create(2, **AdaptiveGains.paper().as_dict(), adapting=("c_hat",))
    data = gains.as_dict()
    assert data["adapting"] == ["c_hat"]
    assert "adapting" not in AdaptiveGains.paper().as_dict()  # the paper's law: as before
    again = AdaptiveGains.create(2, **data)
    assert again.adapting == ("c_hat",)
    np.testing.assert_array_equal(again.law_parameters[0], gains.law_parameters[0])


@pytest.mark.parametrize("m", [1, 2, 3])
def test_the_frozen_law_is_the_reference_model_with_constant_gains(rng, m):
    """adapting = (): Â, B̂, ĉ are their initial values to the bit and
    u_0 = r̈_d + Â(0) ė + B̂(0) e - ĉ(0); (e_m, de_m) still follow (8), and the
    full law on the same inputs differs (the test can fail)."""
    full = random_gains(rng, m) if m > 1 else paper_like_1d()
    frozen = dataclasses.replace(full, adapting=())
    for _ in range(N_STATES):
        r = rng.uniform(-0.5, 0.5, m)
        dr = rng.uniform(-1.0, 1.0, m)
        ref = random_reference(rng, r)
        state = random_state(rng, m)
        out = adaptive_law(frozen, ref, r, dr, state)
        np.testing.assert_array_equal(out.A_hat, frozen.A_hat0)
        np.testing.assert_array_equal(out.B_hat, frozen.B_hat0)
        np.testing.assert_array_equal(out.c_hat, frozen.c_hat0)
        e, de = ref.p - r, ref.v - dr
        u0 = ref.a + frozen.A_hat0 @ de + frozen.B_hat0 @ e - frozen.c_hat0
        np.testing.assert_allclose(out.u0, u0, rtol=0, atol=evaluated(scale_of(u0)))
        adapted = adaptive_law(full, ref, r, dr, state)
        np.testing.assert_array_equal(out.dstate, adapted.dstate)  # the state is the same
        assert np.max(np.abs(adapted.u0 - out.u0)) > 1e3 * evaluated(scale_of(u0))


# ------------------------------------------------ the kinds, on the paper scenario

HORIZON = 1.0  # [s]


@pytest.fixture(scope="module")
def paper_runs() -> dict:
    """The paper scenario, 1 s, with the full law and its two ablations."""
    scenario = load_scenario("paper").with_overrides({"simulation.horizon": HORIZON})
    kinds = ("adaptive", "adaptive-frozen", "adaptive-c-only")
    return {k: impedance.simulate(scenario.with_overrides({"controller.kind": k})) for k in kinds}


def _estimates(result) -> dict[str, np.ndarray]:
    return {name: np.asarray(result.diagnostics[name]) for name in ADAPTED_ESTIMATES}


def test_the_ablations_are_registered_kinds_left_out_of_the_default():
    assert controller_kinds(ablations=False) == ("adaptive", "classical", "force-tracking")
    assert controller_kinds()[3:] == ("adaptive-frozen", "adaptive-c-only")
    for kind in ("adaptive-frozen", "adaptive-c-only"):
        assert CONTROLLERS[kind].ablation_of == "adaptive"
        assert CONTROLLERS[kind].tables == CONTROLLERS["adaptive"].tables


@pytest.mark.slow  # three 1 s runs
def test_frozen_holds_every_estimate_over_a_run(paper_runs):
    result = paper_runs["adaptive-frozen"]
    assert result.complete
    gains = AdaptiveGains.paper()
    for name, values in _estimates(result).items():
        initial = {"A_hat": gains.A_hat0, "B_hat": gains.B_hat0, "c_hat": gains.c_hat0}[name]
        np.testing.assert_array_equal(values, np.broadcast_to(initial, values.shape), name)
    assert result.controller_parameters["adapting"] == []


@pytest.mark.slow  # three 1 s runs
def test_c_only_holds_A_and_B_while_c_moves(paper_runs):
    c_only = _estimates(paper_runs["adaptive-c-only"])
    moved = {name: np.ptp(v, axis=0).max() for name, v in c_only.items()}
    assert moved["A_hat"] == moved["B_hat"] == 0.0
    assert moved["c_hat"] > 0.05  # [m/s^2]: 0.29 over the paper's first second
    full = {name: np.ptp(v, axis=0).max() for name, v in _estimates(paper_runs["adaptive"]).items()}
    assert min(full.values()) > 1e-4  # the full law moves all three


@pytest.mark.slow  # three 1 s runs
def test_the_full_kind_is_the_controller_built_by_hand_to_the_bit(paper_runs):
    """kind = "adaptive" runs the paper's gains unmasked: its run is the one of
    a scenario whose controller is AdaptiveImpedanceController(model,
    AdaptiveGains.paper()) with the scenario's options, bit for bit."""
    scenario = load_scenario("paper").with_overrides({"simulation.horizon": HORIZON})
    problem = scenario.build()
    controller = problem.controller
    assert isinstance(controller, AdaptiveImpedanceController)
    assert controller.gains.adapting == ADAPTED_ESTIMATES
    np.testing.assert_array_equal(
        controller.gains.law_parameters[0], AdaptiveGains.paper().law_parameters[0]
    )
    again = impedance.simulate(scenario)
    np.testing.assert_array_equal(again.tau, paper_runs["adaptive"].tau)
    assert not np.array_equal(paper_runs["adaptive-frozen"].tau, paper_runs["adaptive"].tau)


@pytest.mark.parametrize(
    ("kind", "adapting"),
    [("adaptive", ADAPTED_ESTIMATES), ("adaptive-frozen", ()), ("adaptive-c-only", ("c_hat",))],
)
def test_a_scenario_selects_an_ablation_by_controller_kind(kind, adapting):
    """controller.kind in the scenario's data (as a TOML file gives it) builds the
    adaptive controller with the kind's estimates adapting, and the same [gains]."""
    data = load_scenario("paper").data
    data = {**data, "controller": {**data["controller"], "kind": kind}}
    controller = load_scenario(data).build().controller
    assert type(controller) is AdaptiveImpedanceController
    assert controller.gains.adapting == adapting
    for name in ORDER:
        np.testing.assert_array_equal(
            getattr(controller.gains, name), getattr(AdaptiveGains.paper(), name)
        )
