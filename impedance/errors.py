"""The package's exception hierarchy.

Every error this package raises on purpose derives from :class:`ImpedanceError`,
so ``except impedance.ImpedanceError`` catches them all. Errors about bad input
also derive from :class:`ValueError`. Messages say what was wrong, where, and
what to do about it.
"""

from __future__ import annotations

__all__ = [
    "GainsError",
    "ImpedanceError",
    "InvalidInputError",
    "ModelLoadError",
    "OptionalDependencyError",
    "OutputError",
    "OutputExistsError",
    "ScenarioError",
    "SimulationError",
    "SingularConfigurationError",
    "SingularRunError",
    "UnknownFrameError",
    "WorkspaceError",
]


class ImpedanceError(Exception):
    """Base class of every error raised by :mod:`impedance`."""


class InvalidInputError(ImpedanceError, ValueError):
    """An argument has the wrong type, shape or value (NaN, infinite, out of range)."""


class ModelLoadError(ImpedanceError):
    """A robot description could not be loaded or is not supported (missing or
    malformed URDF, no joints, joints with nq != nv)."""


class OptionalDependencyError(ImpedanceError, ImportError):
    """A feature needs an optional extra that is not installed; the message
    names the ``pip install 'impedance[...]'`` that brings it."""


class UnknownFrameError(ModelLoadError, KeyError):
    """The end-effector frame named is not in the model."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class SingularConfigurationError(ImpedanceError):
    """The task Jacobian is (nearly) singular where its inverse is needed."""


class WorkspaceError(ImpedanceError):
    """A task-space point cannot be reached (inverse kinematics has no solution)."""


class GainsError(InvalidInputError):
    """Controller gains violate the paper's requirements (e.g. not positive definite)."""


class ScenarioError(InvalidInputError):
    """A scenario file or dictionary is invalid (unknown key, wrong type or shape)."""


class SimulationError(ImpedanceError):
    """A simulation could not be completed.

    ``result`` holds the partial :class:`~impedance.results.result.SimulationResult`
    up to the last good sample (marked incomplete), when there is one.
    """

    def __init__(self, message: str, *, t_fail: float | None = None, result=None) -> None:
        super().__init__(message)
        self.t_fail = t_fail
        self.result = result


class SingularRunError(SimulationError, SingularConfigurationError):
    """A simulation stopped where its undamped law met a (nearly) singular ``J``:
    a :class:`SimulationError` (``t_fail``, the partial ``result``) that is also a
    :class:`SingularConfigurationError`. The message names the time; with the
    damped inverse on (``[controller.singularity]``) the run passes through."""


class OutputError(ImpedanceError):
    """A result or figure could not be written (folder not writable, would overwrite)."""


class OutputExistsError(OutputError):
    """A save would replace earlier output and was not allowed to.

    The message names the way to allow it: ``overwrite=True`` in Python;
    :meth:`message` gives the text with another remedy (the command line's
    ``--force``).
    """

    def __init__(self, what: str, *, remedy: str = "overwrite=True") -> None:
        self.what = what
        """What is there, e.g. ``"out/paper already holds a result (meta.json)"``."""
        self.remedy = remedy
        super().__init__(self.message(remedy))

    def message(self, remedy: str) -> str:
        """The message with ``remedy`` as the way to replace the output."""
        return f"{self.what}; pass {remedy} to replace it"
