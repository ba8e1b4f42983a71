"""The adaptive impedance controller's constant parameters (Section 4, Theorem 1)."""

from __future__ import annotations

import numbers
import tomllib
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from ..._validate import (
    as_integer,
    as_matrix,
    as_vector,
    check_magnitude,
    check_positive_definite,
    readonly,
)
from ...bounds import MAX_DERIVED, MAX_JOINTS, MAX_MAGNITUDE
from ...errors import GainsError, InvalidInputError
from ...resources import scenario_dir
from .lyapunov import LyapunovDesign, recover_Q

__all__ = ["ADAPTED_ESTIMATES", "AdaptiveGains"]

ADAPTED_ESTIMATES = ("A_hat", "B_hat", "c_hat")
"""The estimates the law adapts: Â, B̂, ĉ of eqs. (22), (23), (21), at the rates Q_a, Q_b, Q_c."""

_RATE_OF = {"A_hat": "Q_a", "B_hat": "Q_b", "c_hat": "Q_c"}

_LAW_STACK = ("P_1", "P_2", "Q_a", "Q_b", "Q_c", "A_m", "B_m", "A_hat0", "B_hat0")
"""The m x m matrix fields, in the order the compiled adaptive law reads them
(P_0, optional, is checked by recover_Q)."""


@dataclass(frozen=True, eq=False)
class AdaptiveGains:
    """Gains of the adaptive impedance law, every matrix m x m (m = task dimension).

    Build with :meth:`create`, which broadcasts a scalar ``s`` to ``s I`` and a
    length-m vector to a diagonal matrix. Construction validates what Theorem 1
    requires: ``Q_a, Q_b, Q_c`` symmetric positive definite (adaptation rates),
    ``A_m, B_m`` positive definite (reference model (8)), and ``P_1, P_2`` the
    blocks of a positive definite ``P`` solving eq. (11) with a positive
    definite ``Q`` (see :mod:`impedance.control.adaptive.lyapunov`). ``A_hat0``, ``B_hat0`` and
    ``c_hat0`` are the initial estimates and are only checked for shape and
    finiteness. The paper's units: ``A`` [1/s], ``B`` [1/s^2], ``c`` [m/s^2].
    """

    Q_a: np.ndarray
    """Adaptation rate of A_hat, eq. (22)."""
    Q_b: np.ndarray
    """Adaptation rate of B_hat, eq. (23)."""
    Q_c: np.ndarray
    """Adaptation rate of c_hat, eq. (21)."""
    A_m: np.ndarray
    """Reference-model damping, eq. (8) [1/s]."""
    B_m: np.ndarray
    """Reference-model stiffness, eq. (8) [1/s^2]."""
    P_1: np.ndarray
    """Off-diagonal block of P, eq. (11)."""
    P_2: np.ndarray
    """Lower diagonal block of P, eq. (11)."""
    A_hat0: np.ndarray
    """Initial estimate A_hat(0) [1/s]."""
    B_hat0: np.ndarray
    """Initial estimate B_hat(0) [1/s^2]."""
    c_hat0: np.ndarray
    """Initial estimate c_hat(0) [m/s^2], (m,)."""
    P_0: np.ndarray | None = None
    """Upper block of P, eq. (11). It does not enter the adaptation laws, only
    the check that P and Q are positive definite; ``None`` completes it (see
    :func:`~impedance.control.adaptive.lyapunov.recover_Q`). Give the ``P_0`` of a
    :func:`~impedance.control.adaptive.lyapunov.design_from_Q` design to accept any such design.
    Always a matrix after construction."""
    adapting: tuple[str, ...] = ADAPTED_ESTIMATES
    """Which estimates adapt, a subset of ``("A_hat", "B_hat", "c_hat")``; every
    other one is held at its initial value ``A_hat0``, ``B_hat0``, ``c_hat0``
    (an ablation, not the paper's law): its rate ``Q_a``, ``Q_b`` or ``Q_c`` is
    replaced by zero in :attr:`law_parameters` (the fields keep the values
    given), so ``0 · (∫ϖ ėᵀ + ϖ ėᵀ)`` leaves it exactly constant. ``()``: the
    law with the constant gains ``A_hat0, B_hat0, c_hat0`` (the reference model
    (8) still runs, but it enters ``u_0`` only through the adaptation). The
    default, all three, is the paper's law."""
    law_parameters: tuple[np.ndarray, np.ndarray] = field(init=False, repr=False)
    """Derived, for the compiled law: the stack ``(P_1, P_2, Q_a, Q_b, Q_c, A_m,
    B_m, A_hat0, B_hat0)``, (9, m, m), and ``c_hat0``; the rate of an estimate
    not in :attr:`adapting` is zero there."""

    def __post_init__(self) -> None:
        if self.c_hat0 is None or np.ndim(self.c_hat0) != 1:
            raise GainsError(f"c_hat0 must be a vector [m/s^2], got {self.c_hat0!r}")
        # The task dimension: from the first full matrix, else from c_hat0.
        sizes = [
            np.shape(getattr(self, n))[0] for n in _LAW_STACK if np.ndim(getattr(self, n)) == 2
        ]
        dim = sizes[0] if sizes else np.shape(self.c_hat0)[0]
        for name in _LAW_STACK:
            value = as_matrix(getattr(self, name), dim, name, error=GainsError, bound=MAX_MAGNITUDE)
            object.__setattr__(self, name, readonly(value))
        object.__setattr__(
            self, "c_hat0", readonly(as_vector(self.c_hat0, dim, "c_hat0", error=GainsError))
        )
        check_magnitude(self.c_hat0, "c_hat0 [m/s^2]", error=GainsError)
        for name in ("Q_a", "Q_b", "Q_c"):
            check_positive_definite(getattr(self, name), name, error=GainsError)
        for name in ("A_m", "B_m"):
            check_positive_definite(getattr(self, name), name, symmetric=False, error=GainsError)
        design = recover_Q(self.A_m, self.B_m, self.P_1, self.P_2, self.P_0)
        object.__setattr__(self, "P_0", readonly(design.P_0.copy()))
        object.__setattr__(self, "adapting", _check_adapting(self.adapting))
        fixed = {_RATE_OF[name] for name in ADAPTED_ESTIMATES if name not in self.adapting}
        stack = np.stack(
            [np.zeros((dim, dim)) if name in fixed else getattr(self, name) for name in _LAW_STACK]
        )
        object.__setattr__(self, "law_parameters", (readonly(stack), self.c_hat0))

    @classmethod
    def create(cls, dim: int, **values: Any) -> AdaptiveGains:
        """Gains of task dimension ``dim`` from scalars, diagonals or matrices.

        Every field but ``P_0`` (optional, default completed) and
        ``adapting`` (optional, default all three) must be given: ``Q_a, Q_b,
        Q_c, A_m, B_m, P_1, P_2, A_hat0, B_hat0`` (scalar, length-dim vector or
        dim x dim) and ``c_hat0`` (scalar or length-dim vector).
        """
        dim = as_integer(dim, "AdaptiveGains.create: dim", low=1, high=MAX_JOINTS, error=GainsError)
        names = [f.name for f in fields(cls) if f.init]
        unknown = sorted(set(values) - set(names))
        missing = [n for n in names if n not in values and n not in ("P_0", "adapting")]
        if unknown or missing:
            raise GainsError(
                f"AdaptiveGains.create: unknown {unknown or 'none'}, missing {missing or 'none'}; "
                f"the fields are {names}"
            )
        c_hat0 = values.pop("c_hat0")
        adapting = values.pop("adapting", ADAPTED_ESTIMATES)
        if isinstance(c_hat0, bool) or c_hat0 is None:
            raise GainsError(f"c_hat0: expected a number or {dim} numbers [m/s^2], got {c_hat0!r}")
        if isinstance(c_hat0, numbers.Real):
            c_hat0 = np.full(dim, c_hat0)
        c_hat0 = as_vector(c_hat0, dim, "c_hat0 [m/s^2]", error=GainsError)
        matrices = {
            k: as_matrix(
                v, dim, k, error=GainsError, bound=MAX_DERIVED if k == "P_0" else MAX_MAGNITUDE
            )
            for k, v in values.items()
            if not (k == "P_0" and v is None)
        }
        return cls(c_hat0=c_hat0, adapting=adapting, **matrices)

    @classmethod
    def paper(cls) -> AdaptiveGains:
        """The gains of the paper's Section 5, exactly as printed: the
        ``[gains]`` of ``sims/paper.toml``, their one source."""
        path = scenario_dir() / "paper.toml"
        try:
            gains = tomllib.loads(path.read_text(encoding="utf-8"))["gains"]
        except (OSError, KeyError, tomllib.TOMLDecodeError) as exc:
            raise InvalidInputError(f"cannot read the paper's gains from {path}: {exc}") from exc
        return cls.create(2, **gains)

    @property
    def dim(self) -> int:
        """Task dimension m."""
        return self.c_hat0.shape[0]

    def lyapunov(self) -> LyapunovDesign:
        """The full ``P`` and ``Q`` of eq. (11) behind ``P_1, P_2``."""
        return recover_Q(self.A_m, self.B_m, self.P_1, self.P_2, self.P_0)

    def as_dict(self) -> dict[str, list]:
        """JSON-friendly nested lists; ``adapting`` only when it is not all three."""
        data = {
            f.name: getattr(self, f.name).tolist()
            for f in fields(self)
            if f.init and f.name != "adapting"
        }
        if self.adapting != ADAPTED_ESTIMATES:
            data["adapting"] = list(self.adapting)
        return data


def _check_adapting(value: Any) -> tuple[str, ...]:
    """``adapting`` as a tuple in the order of :data:`ADAPTED_ESTIMATES`, or
    :class:`GainsError` for a name that is not an estimate or one given twice."""
    if isinstance(value, str) or not isinstance(value, tuple | list | frozenset | set):
        raise GainsError(
            f"adapting: expected a list of estimates from {list(ADAPTED_ESTIMATES)} (an empty "
            f"list holds all three at their initial values), got {value!r}"
        )
    names = list(value)
    unknown = [n for n in names if n not in ADAPTED_ESTIMATES]
    if unknown or len(set(names)) != len(names):
        raise GainsError(
            f"adapting: {unknown or names} - expected distinct names from {list(ADAPTED_ESTIMATES)}"
        )
    return tuple(n for n in ADAPTED_ESTIMATES if n in names)
