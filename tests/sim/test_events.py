"""Contact events (impedance.sim.events, the drivers): located in time to the
integrator's accuracy, none missed, the energy of a lossless bounce kept, and
the recorded contact intervals and states.

The reference of the event times is independent of the events module: the
same right-hand side with the physical (clamped) force integrated in one
piece by solve_ivp at a tight tolerance, its dense output scanned for the
gap's sign changes and each refined by bisection.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from impedance.environment import HuntCrossley, KelvinVoigt
from impedance.sim import events
from impedance.sim.closed_loop import ClosedLoop
from impedance.sim.driver import run
from impedance.sim.integration import ContactTrace
from impedance.sim.outputs import intervals
from tests.support.contact_cases import FLOOR, falling_problem, floor
from tests.support.tolerance import EPS, evaluated


def reference_crossings(problem, horizon: float, scan: float = 1e-4) -> np.ndarray:
    """Times [s] where the gap changes sign, from a dense DOP853 run without events
    (rtol 1e-12, atol 1e-14): scanned every ``scan`` s, then bisected to 1e-13 s."""
    loop = ClosedLoop(problem)
    return bisected_crossings(loop.rhs, loop.gap, problem.initial_state(), horizon, scan)


def bisected_crossings(rhs, gap, y0, horizon: float, scan: float = 1e-4) -> np.ndarray:
    """:func:`reference_crossings` of any right-hand side ``rhs(t, y)`` (the
    physical, clamped force) and signed gap ``gap(t, y)``."""
    sol = solve_ivp(
        rhs, (0.0, horizon), y0, method="DOP853", rtol=1e-12, atol=1e-14, dense_output=True
    )
    assert sol.status == 0

    def gap_at(t: float) -> float:
        return gap(t, sol.sol(t))

    grid = np.arange(0.0, horizon, scan)
    values = np.array([gap_at(t) for t in grid])
    out = []
    for k in np.flatnonzero(np.sign(values[1:]) != np.sign(values[:-1])):
        a, b = grid[k], grid[k + 1]
        while b - a > 1e-13:
            mid = 0.5 * (a + b)
            if np.sign(gap_at(mid)) == np.sign(values[k]):
                a = mid
            else:
                b = mid
        out.append(0.5 * (a + b))
    return np.array(out)


@pytest.mark.slow  # the DOP853 reference at rtol 1e-12
@pytest.mark.numerics  # case 3: against the DOP853 reference
@pytest.mark.parametrize("mode", ["continuous", "sampled"])
def test_first_touch_of_a_falling_arm_to_a_microsecond(mode):
    """The passive arm released 0.25 m above the floor touches it after ~1.07 s;
    the event's time agrees with the reference to 1e-6 s (measured: ~1e-8 s,
    the default tolerance's position error over the tip's ~1 m/s)."""
    problem = falling_problem(horizon=1.2, mode=mode, control_period=1e-3)
    result = run(problem, check_path=False)
    start = reference_crossings(problem, 1.2)[0]
    assert 1.0 < start < 1.1
    assert result.contact_intervals[0, 0] == pytest.approx(start, abs=1e-6)
    assert not result.contact_state[result.t < start].any()
    assert result.contact_state[np.searchsorted(result.t, start) + 1]


@pytest.mark.slow  # 5 s of bounces on a stiff floor
@pytest.mark.numerics  # case 3: against the DOP853 reference
@pytest.mark.parametrize(
    ("mode", "extra"),
    [("continuous", {}), ("sampled", {"control_period": 0.02})],
    ids=["continuous", "sampled"],
)
def test_contacts_shorter_than_a_sample_or_a_control_period_are_found(mode, extra):
    """On a 1e6 N/m lossless floor each bounce lasts ~6 ms: less than the 100 ms
    output sample and the 20 ms control period, so no sample falls inside a
    contact; every crossing of the reference is an event anyway, to 1e-5 s
    (after the kinks the reference itself is only that good)."""
    problem = falling_problem(
        floor(KelvinVoigt(1e6)), horizon=5.0, sample_period=0.1, mode=mode, **extra
    )
    result = run(problem, check_path=False)
    reference = reference_crossings(problem, 5.0, scan=1e-3)  # 1 ms: a bounce spans 6
    spans = result.contact_intervals
    assert len(reference) == 2 * len(spans) >= 6  # three bounces
    np.testing.assert_allclose(spans.ravel(), reference, rtol=0.0, atol=1e-5)
    durations = spans[:, 1] - spans[:, 0]
    assert np.all(durations < min(0.1, extra.get("control_period", 1.0)))
    assert not result.contact_state.any()  # no sample saw them
    assert result.stats["contact_events"] == len(reference)


def test_a_graze_inside_one_step_is_found():
    """A toy oscillator whose free motion dips 1e-5 below the surface for a
    fraction of one RK45 step: the step's end points are both outside, so only
    the check of interior points finds it (without it, checked below, none)."""
    omega, amplitude, depth = 1.0, 1.0, 1e-5
    centre = amplitude - depth

    def rhs(touching):
        def f(t, y):
            push = 1e4 * -y[0] if touching else 0.0
            return np.array([y[1], -(omega**2) * (y[0] - centre) + push])

        return f

    def gap(t, y):
        return float(y[0])

    exact = np.arccos(-centre / amplitude) / omega  # where the free motion reaches 0
    y0 = np.array([centre + amplitude, 0.0])
    found = events.integrate(rhs, gap, 0.0, y0, 5.0, False, method="RK45", rtol=1e-8, atol=1e-10)
    assert found.switches[0][1] is True
    # a graze: the crossing time is ill-conditioned (sqrt of the position error)
    assert found.switches[0][0] == pytest.approx(exact, abs=1e-5)
    saved = events.INTERIOR
    try:
        events.INTERIOR = ()
        blind = events.integrate(
            rhs, gap, 0.0, y0, 5.0, False, method="RK45", rtol=1e-8, atol=1e-10
        )
    finally:
        events.INTERIOR = saved
    assert blind.switches == []


@pytest.mark.slow  # 5 s at rtol 1e-10, three methods
@pytest.mark.parametrize("method", ["LSODA", "DOP853", "Radau"])
def test_energy_of_a_lossless_bounce_is_kept(method):
    """Controller off, a lossless Kelvin–Voigt floor (2e4 N/m, no damping, no
    friction): T + V_gravity + K δ²/2 is constant through three bounces, to the
    integrator's tolerance (bound: 100 rtol of the largest kinetic energy;
    measured 1e-10 .. 4e-9 of it at rtol 1e-10)."""
    rtol = 1e-10
    problem = falling_problem(horizon=5.0, rtol=rtol, atol=1e-12, method=method)
    result = run(problem, check_path=False)
    plant = problem.plant
    kinetic = np.array(
        [plant.kinetic_energy(q, dq) for q, dq in zip(result.q, result.dq, strict=True)]
    )
    gravity = np.array([plant.potential_energy(q) for q in result.q])
    depth = np.maximum(FLOOR - result.r[:, 1], 0.0)
    spring = 0.5 * problem.contact.law.stiffness * depth**2
    energy = kinetic + gravity + spring
    assert len(result.contact_intervals) == 3
    assert spring.max() > 0.3 * kinetic.max()  # the floor really stores the energy
    assert np.ptp(energy) <= 100 * rtol * kinetic.max()


def test_a_damped_floor_takes_energy():
    """The same drop on a damped floor loses energy at each bounce: the bound
    above would fail, so it measures something."""
    problem = falling_problem(floor(KelvinVoigt(2e4, 20.0)), horizon=5.0, rtol=1e-10, atol=1e-12)
    result = run(problem, check_path=False)
    plant = problem.plant
    energy = np.array(
        [
            plant.kinetic_energy(q, dq) + plant.potential_energy(q)
            for q, dq in zip(result.q, result.dq, strict=True)
        ]
    )
    before, after = result.sample(1.0), result.sample(1.6)
    assert energy[before] - energy[after] > 1e-3 * np.ptp(energy)
    assert energy[before] - energy[after] > 1e4 * 1e-10


@pytest.mark.numerics  # case 3: against the DOP853 reference
def test_hunt_crossley_floor_and_sampled_mode_agree_on_the_contact():
    """The sampled driver (controller off, so the hold changes nothing) finds the
    same contact as the continuous one on a Hunt–Crossley floor."""
    contact = floor(HuntCrossley(5e6, 1.5, 0.3))
    continuous = run(falling_problem(contact, horizon=1.5), check_path=False)
    sampled = run(
        falling_problem(contact, horizon=1.5, mode="sampled", control_period=5e-3), check_path=False
    )
    assert len(continuous.contact_intervals) >= 1
    np.testing.assert_allclose(
        sampled.contact_intervals, continuous.contact_intervals, rtol=0.0, atol=1e-5
    )


def test_contact_state_is_the_gap_sign_of_each_sample():
    problem = falling_problem(horizon=1.5, sample_period=1e-3)
    result = run(problem, check_path=False)
    gaps = problem.contact.gap(result.t, result.r, result.dr)
    inside = result.contact_state
    assert inside.any()
    assert not inside.all()
    clear = np.abs(gaps) > 1e-9  # away from the events themselves
    np.testing.assert_array_equal(inside[clear], gaps[clear] < 0.0)


def test_intervals_from_events():
    t = np.linspace(0.0, 10.0, 11)
    events_ = np.array([[1.5, 1.0], [2.5, 0.0], [4.0, 1.0]])
    trace = ContactTrace(np.zeros(11, dtype=bool), events_, False)
    np.testing.assert_array_equal(intervals(trace, t), [[1.5, 2.5], [4.0, 10.0]])
    started = ContactTrace(np.ones(11, dtype=bool), np.array([[3.0, 0.0]]), True)
    np.testing.assert_array_equal(intervals(started, t), [[0.0, 3.0]])
    graze = ContactTrace(np.zeros(11, dtype=bool), np.array([[3.0, 1.0], [3.0, 0.0]]), False)
    np.testing.assert_array_equal(intervals(graze, t), [[3.0, 3.0]])
    none = ContactTrace(np.zeros(11, dtype=bool), np.zeros((0, 2)), False)
    assert intervals(none, t).shape == (0, 2)


def test_chattering_is_an_error_not_a_hang():
    """A gap that flips sign at one instant forever: the cap stops it."""

    def rhs(touching):
        return lambda t, y: np.array([1.0 if touching else -1.0])

    out = events.integrate(
        rhs,
        lambda t, y: float(y[0]),
        0.0,
        np.array([0.0]),
        1.0,
        True,
        method="RK45",
        rtol=1e-8,
        atol=1e-10,
    )
    assert out.failure is not None
    assert "chatters" in out.failure


ROOT_XTOL = 1e-14
"""The locator's tolerance in time [s] (``brentq``'s ``xtol`` in impedance.sim.events;
its ``rtol`` adds 4 eps |t|)."""


def _root_tolerance(t: float) -> float:
    return ROOT_XTOL + 4.0 * EPS * abs(t)


def test_the_gap_at_a_located_switch_is_zero_to_the_root_finders_tolerance():
    """The falling arm's touch-down and lift-off, located by events.integrate as
    the continuous driver calls it: at each switch the gap is zero to the
    locator's tolerance, |gap| <= |d gap/dt| (1e-14 s + 4 eps t) plus the gap's
    own rounding (measured 1e-16 m; a locator loosened to 1e-8 s leaves 3e-11 m)."""
    problem = falling_problem(horizon=1.2)
    loop = ClosedLoop(problem)
    at: dict[float, tuple[float, np.ndarray]] = {}  # every evaluation: t -> (gap, state)

    def gap(t, y):
        value = loop.gap(t, y)
        at[t] = (value, np.array(y))
        return value

    opts = problem.options
    run_ = events.integrate(
        lambda touching: lambda t, y: loop.rhs(t, y, touching),
        gap,
        0.0,
        problem.initial_state(),
        1.2,
        False,
        method=opts.solver(),
        rtol=opts.rtol,
        atol=opts.atol,
    )
    assert [state for _, state in run_.switches] == [True, False]  # one bounce
    for t_switch, _ in run_.switches:
        # the integration restarts at the switch: its first gap evaluation is there
        value, y = at[t_switch]
        q, dq, _ = loop.split(y)
        _, J = problem.plant.position_and_jacobian(q)
        rate = abs(float((J @ dq)[1]))  # the floor's normal is +y
        assert rate > 0.1  # a real crossing, not a graze
        bound = rate * _root_tolerance(t_switch) + evaluated(1.0, 10)
        assert abs(value) <= bound, (t_switch, value, bound)


def _free_fall(height: float, v0: float):
    """A point dropped from ``height`` [m] at ``v0`` [m/s] onto a 2e4 N/m floor at 0:
    free flight is a quadratic, which RK45 and DOP853 integrate exactly, so the
    locator and the bisection reference see the same trajectory to rounding."""
    g = 9.81

    def rhs(touching):
        def f(t, y):
            return np.array([y[1], -g + (2e4 * -y[0] if touching else 0.0)])

        return f

    def physical(t, y):
        return np.array([y[1], -g + 2e4 * max(-y[0], 0.0)])

    def gap(t, y):
        return float(y[0])

    exact = (v0 + np.sqrt(v0**2 + 2.0 * g * height)) / g
    return rhs, physical, gap, np.array([height, v0]), exact


@pytest.mark.numerics  # case 2: both integrators exact on the quadratic, so rounding only
@pytest.mark.parametrize(("height", "v0"), [(0.25, 0.0), (0.3, 0.7), (1.0, -0.2)])
def test_a_located_touch_down_is_the_bisection_reference_to_1e_12_s(height, v0):
    """The first touch-down of a free fall, located on RK45's dense output at a
    loose tolerance, against the bisection reference (reference_crossings' scan
    and bisection of a DOP853 run): the same time to 1e-12 s (measured 1e-15 s;
    a locator loosened to 1e-8 s is 6e-10, 2e-12 and 4e-12 s off)."""
    rhs, physical, gap, y0, exact = _free_fall(height, v0)
    located = events.integrate(rhs, gap, 0.0, y0, 1.0, False, method="RK45", rtol=1e-3, atol=1e-6)
    t_touch, state = located.switches[0]
    assert state is True
    reference = bisected_crossings(physical, gap, y0, 0.5, scan=1e-3)[0]
    assert abs(reference - exact) <= 1e-13  # the reference is right
    assert abs(t_touch - reference) <= 1e-12
