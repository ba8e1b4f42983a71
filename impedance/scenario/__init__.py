"""Scenarios: the TOML schema, validation, the registry of controllers by
kind, the builder that turns a scenario into a
:class:`~impedance.sim.problem.Problem`, and :func:`simulate`."""

from .builder import build_problem
from .controllers import CONTROLLERS, ControllerEntry, controller_kinds, register
from .run import simulate
from .scenario import Scenario, list_scenarios, load_scenario, parse_value
from .schema import SCHEMA

__all__ = [
    "CONTROLLERS",
    "SCHEMA",
    "ControllerEntry",
    "Scenario",
    "build_problem",
    "controller_kinds",
    "list_scenarios",
    "load_scenario",
    "parse_value",
    "register",
    "simulate",
]
