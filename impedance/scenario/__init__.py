"""Scenarios: the TOML schema, validation, the registry of controllers by
kind, the builder that turns a scenario into a
:class:`~impedance.sim.problem.Problem`, and :func:`simulate`."""

from .. import _exports
from .builder import build_problem as build_problem
from .controllers import CONTROLLERS as CONTROLLERS
from .controllers import ControllerEntry as ControllerEntry
from .controllers import controller_kinds as controller_kinds
from .controllers import register as register
from .run import simulate as simulate
from .scenario import Scenario as Scenario
from .scenario import list_scenarios as list_scenarios
from .scenario import load_scenario as load_scenario
from .scenario import parse_value as parse_value
from .schema import SCHEMA as SCHEMA

_exports.define_all(globals())
