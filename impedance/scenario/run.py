"""Simulate anything that describes a run: :func:`simulate` (``impedance.simulate``)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import InvalidInputError
from ..results.result import SimulationResult
from ..sim.driver import run
from ..sim.problem import Problem
from .scenario import Scenario, load_scenario

__all__ = ["simulate"]


def simulate(
    problem: Problem | Scenario | str | Path | Mapping[str, Any], *, check_path: bool = True
) -> SimulationResult:
    """Run one closed-loop simulation.

    ``problem`` is a :class:`~impedance.sim.problem.Problem`, a
    :class:`~impedance.scenario.scenario.Scenario`, a bundled scenario name, a
    TOML path or a scenario dict. With ``check_path`` the desired trajectory is
    first checked for reachability and singularities (every 50 ms, the first
    bad time refined to 1 ms).

    Raises :class:`~impedance.errors.SimulationError` when the solver fails,
    the state becomes non-finite or the arm reaches a singularity mid-run; its
    ``result`` is the run up to the last good sample, marked incomplete.
    """
    if isinstance(problem, str | Path | Mapping):
        problem = load_scenario(problem)
    if isinstance(problem, Scenario):
        problem = problem.problem  # the one it validated when loaded: not built again
    if not isinstance(problem, Problem):
        raise InvalidInputError(
            f"simulate: expected a Problem, a Scenario, a scenario name, a TOML path or a "
            f"dict, got {type(problem).__name__}"
        )
    return run(problem, check_path=check_path)
