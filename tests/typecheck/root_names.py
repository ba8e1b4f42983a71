"""Checked by mypy in ``make lint`` (``[tool.mypy] files``), never run: the
root's lazy names have their real types for a type checker, not ``Any``.

``assert_type`` fails when the expression is ``Any``, and a root name that a
type checker could not resolve would not be valid as an annotation, so each
line below fails ``make lint`` if the ``TYPE_CHECKING`` star imports of
``impedance/__init__.py`` or a sub-package's ``X as X`` re-export break.
"""

from typing import assert_type

import impedance
from impedance import AdaptiveGains, __version__, simulate
from impedance.control.adaptive.gains import AdaptiveGains as GainsClass
from impedance.results.result import SimulationResult
from impedance.scenario.scenario import Scenario


def gains_of_the_root(gains: impedance.AdaptiveGains) -> None:
    assert_type(gains, GainsClass)


def gains_imported_from_the_root(gains: AdaptiveGains) -> None:
    assert_type(gains, GainsClass)


def a_run_of_the_root(scenario: Scenario) -> None:
    assert_type(simulate(scenario), SimulationResult)
    assert_type(impedance.simulate(scenario), SimulationResult)


assert_type(__version__, str)
