"""The bounds the package enforces on its input, in one place.

A scenario (or an object built directly) whose counts or magnitudes exceed
these is refused before any work, with a message naming the key and the
range that works (docs/errors.md lists them). Each bound is generous for any
run the package is meant for (the paper's run: 2 001 samples, 10 000 control
steps, 8 disturbance components) and small enough that a run inside them
ends in reasonable time and memory, and that no product of two accepted
numbers overflows a float (``MAX_MAGNITUDE ** 2 = 1e24``).

:func:`nesting_depth` and :func:`safe_norm` are the two computations the
checks share: a nesting depth found without recursion, and a Euclidean norm
that does not overflow for entries near ``1e308``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping
from typing import Any

__all__ = [
    "BYTES_PER_SAMPLE_VALUE",
    "MAX_ACCELERATION",
    "MAX_COMPONENTS",
    "MAX_CONTROL_STEPS",
    "MAX_DELAY_SAMPLES",
    "MAX_DERIVED",
    "MAX_FIXED_STEPS_TOTAL",
    "MAX_GRAVITY",
    "MAX_JOINTS",
    "MAX_LENGTH",
    "MAX_MAGNITUDE",
    "MAX_MEMORY_FRACTION",
    "MAX_NESTING",
    "MAX_PHASE",
    "MAX_PHYSICS_STEPS",
    "MAX_SAMPLES",
    "MAX_SCALE",
    "MAX_SCENARIO_BYTES",
    "MAX_SEED",
    "MAX_SPEED",
    "MAX_STEPS_PER_HOLD",
    "MIN_SCALE",
    "MIN_TOLERANCE",
    "available_memory",
    "nesting_depth",
    "safe_norm",
]

MAX_NESTING = 32
"""A scenario's arrays and tables nest at most this deep (the schema's own
deepest key, a gain matrix in ``[controller.impedance]``, is 4)."""

MAX_SCENARIO_BYTES = 1_000_000
"""A scenario file is at most this many bytes (the bundled ones: 10 kB at most)."""

MAX_MAGNITUDE = 1e9
"""Every number of a scenario is at most this in magnitude (a stiffness of
1e9 N/m, a gain of 1e9); products of two stay below 1e24, far from overflow.
Keys with a tighter physical range say so (below)."""

MAX_DERIVED = 1e24
"""A quantity built from sums of products of two accepted numbers, and given
back (the adaptive gains' completed ``P_0``), is at most this in magnitude:
``MAX_MAGNITUDE ** 2`` with room for the sums."""

MIN_TOLERANCE = 1e-14
"""``simulation.rtol`` and ``atol`` are at least this (about 50 machine epsilons:
a solver cannot meet a tighter relative tolerance and would crawl)."""

MAX_GRAVITY = 1e3
"""Every component of ``robot.gravity`` is at most this [m/s^2] (about 100 g)."""

MAX_LENGTH = 1e3
"""A surface's sizes (radius, length, edges) and a mesh's vertices are at most
this [m] (and a size is > 0): a workspace is metres across, and a kilometre
leaves room for a surface modelled as a large solid."""

MIN_SCALE = 1e-3
MAX_SCALE = 1e3
"""``mismatch.mass_scale`` and ``inertia_scale`` lie in ``[MIN_SCALE, MAX_SCALE]``;
``mismatch.payload`` is at most ``MAX_SCALE`` [kg]."""

MAX_SPEED = 1e3
"""A cosine trajectory's peak speed ``|amplitude| |omega|`` is at most this [m/s]."""

MAX_ACCELERATION = 1e5
"""A cosine trajectory's peak acceleration ``|amplitude| omega^2`` is at most this [m/s^2]."""

MAX_PHASE = 1e5
"""``|omega| * horizon`` (of a trajectory, the rotating disturbance, the
band-limited one's ``2 pi cutoff``) is at most this [rad], about 16 000
periods: a solver resolves each period with tens of steps, so more would run
for hours (measured at the bound: a band-limited disturbance of 3.2e5 Hz over
0.05 s took 90 s; the paper's runs turn 130 rad at most)."""

MAX_SAMPLES = 2_000_000
"""A result holds at most this many samples (``horizon / sample_period + 1``;
the paper's run has 2 001)."""

MAX_CONTROL_STEPS = 2_000_000
"""A sampled run takes at most this many control steps (``horizon / control_period``;
the paper's sampled runs take 10 000, about 0.1 ms each)."""

MAX_STEPS_PER_HOLD = 1_000
"""``simulation.hold_steps`` (fixed steps per control period) is at most this."""

MAX_FIXED_STEPS_TOTAL = 4_000_000
"""A sampled run takes at most this many fixed plant steps
(``horizon / control_period * hold_steps``): about half an hour at the 0.45 ms
a step measured on the paper's arm (``hold_steps = 1000``, 50 000 steps in 23 s)."""

MAX_PHYSICS_STEPS = 100_000_000
"""A MuJoCo plant takes at most this many physics steps (``horizon / plant.timestep``)."""

MAX_DELAY_SAMPLES = 100_000
"""``sensor.delay_samples`` (a buffer of that many measurements) is at most this."""

MAX_COMPONENTS = 10_000
"""The band-limited disturbance has at most this many sinusoids (``disturbance.components``)."""

MAX_SEED = 2**63 - 1
"""A random seed fits in a signed 64-bit integer (stored in results and sweeps)."""

MAX_JOINTS = 1_000
"""A joint count (``TorqueLimits(dim)``, a task's size) is at most this."""

BYTES_PER_SAMPLE_VALUE = 8
"""A stored sample value is a float64."""

MAX_MEMORY_FRACTION = 0.5
"""A run's estimated result memory is at most this fraction of the memory
available when it is checked (:func:`available_memory`)."""


def available_memory() -> int | None:
    """The memory available to a new allocation [bytes] (``/proc/meminfo``'s
    ``MemAvailable``, else the physical memory), or ``None`` when unknown."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, ValueError, OSError):
        return None


def nesting_depth(value: Any, *, stop: int = MAX_NESTING + 1) -> int:
    """How deep lists, tuples and mappings nest in ``value`` (a number: 0,
    ``[1]``: 1), found without recursion; counting stops at ``stop``."""
    deepest = 0
    pending: list[tuple[Any, int]] = [(value, 0)]
    while pending:
        item, depth = pending.pop()
        children: Iterable[Any]
        if isinstance(item, Mapping):
            children = item.values()
        elif isinstance(item, list | tuple):
            children = item
        else:
            continue
        depth += 1
        deepest = max(deepest, depth)
        if deepest >= stop:
            return deepest
        pending.extend((child, depth) for child in children)
    return deepest


def safe_norm(values: Iterable[float]) -> float:
    """The Euclidean norm of finite ``values``, computed without overflow
    (scaled by the largest magnitude: ``[1e308, 1e308]`` has norm 1.41e308,
    not ``inf``); ``inf`` only when the norm itself exceeds the largest float."""
    entries = [abs(float(v)) for v in values]
    scale = max(entries, default=0.0)
    if scale == 0.0 or not math.isfinite(scale):
        return scale
    return scale * math.sqrt(sum((v / scale) ** 2 for v in entries))
