"""What the controller measures in the sampled-data mode: sensor errors and a delay.

The paper's controller measures ``q``, ``dq`` and the contact force ``f``
exactly (eq. 5). :class:`SensorModel` makes the measurement imperfect, at the
control instants ``t_k = k T`` of ``simulation.mode = "sampled"``::

    f_raw[k]  = f(t_k) + bias + noise_std w[k],    w[k] ~ N(0, I), i.i.d., seeded
    f_filt[k] = f_filt[k-1] + alpha (f_raw[k] - f_filt[k-1]),
                alpha = 1 - exp(-2 pi filter_cutoff T)   (filter_cutoff = 0: f_filt = f_raw)
    measured[k] = (q(t_{k-d}), dq(t_{k-d}), f_filt[k-d]),   d = delay_samples

The filter is the one-pole digital low-pass whose pole ``exp(-2 pi f_c T)``
is that of the continuous first-order lag ``1 / (1 + s / (2 pi f_c))``; unit
gain at DC, step response ``1 - exp(-2 pi f_c (k + 1) T)`` at sample ``k``
(tested). The delay holds whole control samples of everything the controller
measures. Before ``t = 0`` the arm is taken to have rested at its initial
state with the sensor settled, noise-free: ``f_filt[-1] = f(0) + bias``, and
the delay line is filled with ``(q(0), dq(0), f(0) + bias)``.

The sensor's evolving state (the filter output and the delay line) is the
explicit :class:`SensorState`, advanced by :meth:`SensorModel.step`, a pure
function; the noise sequence is drawn up front from ``seed``
(:meth:`SensorModel.noise`), so its first ``k`` samples do not depend on the
horizon.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .._params import Integer, Number, check_fields, param
from .._validate import as_integer, as_vector, check_magnitude, readonly
from ..bounds import MAX_DELAY_SAMPLES, MAX_JOINTS, MAX_SEED
from ..errors import InvalidInputError

__all__ = ["Reading", "SensorModel", "SensorState", "SensorStep"]


class Reading(NamedTuple):
    """What the controller measures at one control instant."""

    q: np.ndarray
    """Joint positions [rad], (n,)."""
    dq: np.ndarray
    """Joint velocities [rad/s], (n,)."""
    f: np.ndarray
    """Contact force on the tip [N], (m,)."""


class SensorState(NamedTuple):
    """The sensor's evolving state between control instants."""

    filtered: np.ndarray
    """Low-pass filter output ``f_filt[k-1]`` [N], (m,)."""
    history: np.ndarray
    """Delay line: the last ``d`` readings ``[q, dq, f_filt]``, oldest first, (d, 2n + m)."""


class SensorStep(NamedTuple):
    """One :meth:`SensorModel.step`: the reading the controller gets, and the next state."""

    reading: Reading
    state: SensorState


@dataclass(frozen=True, eq=False)
class SensorModel:
    """Force-sensor noise, bias and low-pass filter, and a measurement delay
    (see the module docstring for the equations). The defaults are ideal: the
    controller then measures exactly what the plant does (tested bit for bit)."""

    dim: int
    """Task dimension m (length of ``f``)."""
    noise_std: float = param(
        0.0,
        Number(0.0),
        "white force noise per axis and sample",
        unit="[N]",
        key="sensor.noise_std",
    )
    """Standard deviation of the white force noise per axis and control sample [N]."""
    bias: np.ndarray = None  # type: ignore[assignment]  # filled in below
    """Constant force offset [N], (m,); ``None`` means zero (stored as zeros)."""
    filter_cutoff: float = param(
        0.0,
        Number(0.0),
        "first-order low-pass cutoff; 0 = off",
        unit="[Hz]",
        key="sensor.filter_cutoff",
    )
    """Cutoff of the first-order low-pass filter [Hz]; 0 means no filter."""
    delay_samples: int = param(
        0,
        Integer(0, MAX_DELAY_SAMPLES),
        "delay of q, dq, f in control periods",
        key="sensor.delay_samples",
    )
    """Delay of every measurement (q, dq, f) in whole control periods."""
    seed: int = param(0, Integer(0, MAX_SEED), "noise RNG seed", key="sensor.seed")
    """Seed of the noise generator (``numpy.random.default_rng``)."""

    def __post_init__(self) -> None:
        as_integer(self.dim, "sensor dim", low=1, high=MAX_JOINTS)
        check_fields(self)  # each field's check (a param: the scenario's [sensor] key)
        bias = np.zeros(self.dim) if self.bias is None else self.bias
        bias = as_vector(bias, self.dim, "sensor.bias [N]")
        check_magnitude(bias, "sensor.bias [N]")
        object.__setattr__(self, "bias", readonly(bias))

    @property
    def ideal(self) -> bool:
        """True when the controller measures exactly what the plant does."""
        return not self.imperfections()

    def imperfections(self) -> list[str]:
        """The non-ideal settings, as ``"sensor.<key> = value"`` strings."""
        out = []
        if self.noise_std > 0.0:
            out.append(f"sensor.noise_std = {self.noise_std:g} N")
        if np.any(self.bias != 0.0):
            out.append(f"sensor.bias = {self.bias.tolist()} N")
        if self.filter_cutoff > 0.0:
            out.append(f"sensor.filter_cutoff = {self.filter_cutoff:g} Hz")
        if self.delay_samples > 0:
            out.append(f"sensor.delay_samples = {self.delay_samples}")
        return out

    def require_sampled(
        self, mode: str, *, error: type[InvalidInputError] = InvalidInputError
    ) -> None:
        """Raise ``error`` unless this sensor is ideal or ``mode`` is ``"sampled"``
        (the only mode that models a sensor)."""
        imperfect = self.imperfections()
        if imperfect and mode != "sampled":
            raise error(
                f"a non-ideal sensor ({', '.join(imperfect)}) is modelled only in the "
                f'sampled-data mode, not {mode!r}: set simulation.mode = "sampled" '
                "(or make the sensor ideal)"
            )

    def filter_gain(self, period: float) -> float:
        """``alpha = 1 - exp(-2 pi f_c T)`` for the control period ``T`` [s]; 1 without filter."""
        if self.filter_cutoff == 0.0:
            return 1.0
        return float(-np.expm1(-2.0 * np.pi * self.filter_cutoff * period))

    def noise(self, steps: int) -> np.ndarray:
        """The force noise ``noise_std w[k]`` [N] of control samples ``k = 0 ... steps - 1``,
        (steps, m). The same seed gives the same rows; row ``k`` does not depend on ``steps``."""
        if self.noise_std == 0.0:
            return np.zeros((steps, self.dim))
        return self.noise_std * np.random.default_rng(self.seed).standard_normal((steps, self.dim))

    def initial_state(self, q0: np.ndarray, dq0: np.ndarray, f0: np.ndarray) -> SensorState:
        """The settled, noise-free state before ``t = 0`` for the initial joint state
        ``q0`` [rad], ``dq0`` [rad/s] and contact force ``f0`` [N]."""
        settled = np.asarray(f0, dtype=float) + self.bias
        reading = np.concatenate((q0, dq0, settled))
        return SensorState(settled, np.tile(reading, (self.delay_samples, 1)))

    def step(
        self,
        state: SensorState,
        period: float,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        noise: np.ndarray,
    ) -> SensorStep:
        """The reading at one control instant and the next state, from the plant's
        ``q`` [rad], ``dq`` [rad/s], contact force ``f`` [N] and this sample's
        ``noise`` [N] (a row of :meth:`noise`); ``period`` is ``T`` [s]."""
        raw = f + self.bias + noise
        if self.filter_cutoff == 0.0:
            filtered = raw
        else:
            filtered = state.filtered + self.filter_gain(period) * (raw - state.filtered)
        if self.delay_samples == 0:
            return SensorStep(Reading(q, dq, filtered), SensorState(filtered, state.history))
        n = len(q)
        current = np.concatenate((q, dq, filtered))
        past = state.history[0]
        history = np.vstack((state.history[1:], current))
        reading = Reading(past[:n], past[n : 2 * n], past[2 * n :])
        return SensorStep(reading, SensorState(filtered, history))
