"""Scenarios: every parameter of a run, loaded from TOML and validated.

:func:`load_scenario` takes a bundled name (``"paper"``), a path, or a dict;
:meth:`Scenario.with_overrides` applies ``{"gains.Q_a": 2.0}``-style changes
(the command line's ``--set key=value``). The keys are those of
:mod:`impedance.scenario.schema`; loading also builds every object of the run
(:meth:`Scenario.build`) so that a bad value fails now, not mid-run, and keeps
that :class:`~impedance.sim.problem.Problem` (:attr:`Scenario.problem`):
:func:`~impedance.scenario.run.simulate` runs it, so a scenario is built once
from loading to result (a run, each run of a comparison or a sweep).
"""

from __future__ import annotations

import copy
import difflib
import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._validate import quote
from ..bounds import MAX_NESTING, MAX_SCENARIO_BYTES, nesting_depth
from ..environment.sensor import SensorModel
from ..errors import ImpedanceError, InvalidInputError, ScenarioError
from ..model.robot import RobotModel
from ..resources import bundled_scenarios
from ..sim.problem import Problem
from .builder import build_problem, build_robot, urdf_path
from .schema import PER_AXIS, SCHEMA, TASK_VECTORS, ZERO, validate

__all__ = ["Scenario", "list_scenarios", "load_scenario", "parse_value"]


@dataclass(frozen=True, eq=False)
class Scenario:
    """A validated scenario. ``data`` is the full, defaults-filled nested dict
    (JSON-serialisable); ``source`` the file it came from, if any. One made by
    :meth:`from_dict` (:func:`load_scenario`, :meth:`with_overrides`) keeps the
    :class:`~impedance.sim.problem.Problem` it validated (:attr:`problem`)."""

    data: dict[str, Any]
    source: Path | None = None

    def __getstate__(self) -> dict[str, Any]:
        # A pickled scenario (e.g. sent to a worker process) is its data: the
        # kept Problem holds compiled robot models and is rebuilt where needed.
        return {"data": self.data, "source": self.source}

    def __setstate__(self, state: dict[str, Any]) -> None:
        object.__setattr__(self, "data", state["data"])
        object.__setattr__(self, "source", state["source"])

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: Path | None = None) -> Scenario:
        if nesting_depth(data) > MAX_NESTING:
            raise ScenarioError(
                f"values nested more than {MAX_NESTING} levels deep (impedance.bounds.MAX_NESTING)"
            )
        checked = validate(data)
        m = len(checked["robot"]["task_axes"])
        # the robot and its task first: a task it cannot hold
        nominal = build_robot(checked, source)
        for path in PER_AXIS:
            value = checked[path[0]]
            for part in path[1:]:
                value = value[part]
            if isinstance(value, list) and len(value) != m:
                raise ScenarioError(
                    f"{'.'.join(path)}: expected one number, or {m} (one per task axis "
                    f"{checked['robot']['task_axes']}), got {len(value)}"
                )
        for path in TASK_VECTORS:
            table = checked
            for part in path[:-1]:
                table = table[part]
            if path[-1] not in table:  # a table the chosen controller does not read
                continue
            value = table[path[-1]]
            if value == ZERO:
                value = table[path[-1]] = [0.0] * m
            if len(value) != m:
                raise ScenarioError(
                    f"{'.'.join(path)}: expected {m} numbers (one per task axis "
                    f"{checked['robot']['task_axes']}), got {len(value)}"
                )
        SensorModel(m, **checked["sensor"]).require_sampled(
            checked["simulation"]["mode"], error=ScenarioError
        )
        scenario = cls(checked, source)
        # Every object validates its own parameters now, not mid-run; the
        # Problem is kept for the run (simulate), not built again.
        object.__setattr__(scenario, "_problem", scenario._build(nominal))
        return scenario

    @property
    def problem(self) -> Problem:
        """The :class:`~impedance.sim.problem.Problem` this scenario describes:
        the one built when it was validated (:meth:`from_dict`), or, for a
        ``Scenario`` made directly from its data, built on first use and kept.
        A Problem is not changed by a run, so every run of it starts alike;
        :meth:`build` makes a new one."""
        problem = self.__dict__.get("_problem")
        if problem is None:
            problem = self.build()
            object.__setattr__(self, "_problem", problem)
        return problem

    @property
    def name(self) -> str:
        return self.data["name"]

    def __getitem__(self, dotted: str) -> Any:
        value: Any = self.data
        for part in dotted.split("."):
            value = value[part]
        return value

    def with_overrides(self, overrides: Mapping[str, Any]) -> Scenario:
        """A new scenario with dotted keys replaced, e.g. ``{"gains.Q_a": 2.0}``."""
        if not isinstance(overrides, Mapping):
            raise ScenarioError(
                "with_overrides: expected a mapping of dotted keys to values such as "
                f'{{"gains.Q_a": 2.0}}, got {type(overrides).__name__} {quote(overrides)}'
            )
        data = copy.deepcopy(self.data)
        for dotted, value in overrides.items():
            if not isinstance(dotted, str):
                raise ScenarioError(
                    "with_overrides: keys are dotted names such as 'gains.Q_a', "
                    f"got {quote(dotted)}"
                )
            node: Any = data
            schema: Any = SCHEMA
            parts = dotted.split(".")
            for i, part in enumerate(parts):
                if not isinstance(schema, dict) or part not in schema:
                    options = list(schema) if isinstance(schema, dict) else []
                    near = difflib.get_close_matches(part, options, n=1, cutoff=0.5)
                    hint = f"; did you mean {'.'.join([*parts[:i], near[0]])!r}?" if near else ""
                    raise ScenarioError(f"unknown key {dotted!r}{hint}")
                schema = schema[part]
                if i < len(parts) - 1:
                    node = node[part]
            if isinstance(schema, dict):
                raise ScenarioError(f"{dotted!r} is a table; set one of its keys {list(schema)}")
            node[parts[-1]] = value
        return Scenario.from_dict(data, self.source)

    def build(self) -> Problem:
        """A new Problem of the objects this scenario describes
        (:func:`.builder.build_problem`); :attr:`problem` is the kept one."""
        return self._build(None)

    def _build(self, nominal: RobotModel | None) -> Problem:
        """:meth:`build`, from the ``nominal`` robot when it is already loaded."""
        try:
            return build_problem(self.data, self.source, nominal=nominal)
        except ScenarioError:
            raise
        except ImpedanceError as exc:
            # Bad values keep their class (e.g. GainsError), with the scenario named.
            where = f" ({self.source})" if self.source else ""
            kind = type(exc) if isinstance(exc, InvalidInputError) else ScenarioError
            raise kind(f"scenario {self.name!r}{where}: {exc}") from exc

    def constraint_normal(self) -> np.ndarray | None:
        """The constraint normal ``controller.force_tracking.normal`` (sign of ``f``
        in eq. 5), or ``None`` when the scenario names none; the comparison's
        normal-force error is taken along it."""
        normal = self.data["controller"]["force_tracking"].get("normal")
        return None if normal is None else np.asarray(normal, dtype=float)

    def urdf_path(self) -> Path:
        """The robot's URDF: a bundled name, or a path (relative to the scenario file)."""
        return urdf_path(self.data, self.source)


def list_scenarios() -> dict[str, Path]:
    """The bundled scenarios: name -> file."""
    return bundled_scenarios()


def load_scenario(spec: str | os.PathLike[str] | Mapping[str, Any]) -> Scenario:
    """A scenario by bundled name (``"paper"``), TOML path, or dict.

    Raises :class:`ScenarioError` for an unknown name (suggesting the nearest),
    a missing or unreadable file, a file that is not UTF-8 TOML text, and any
    invalid key or value (naming it)."""
    if isinstance(spec, Mapping):
        return Scenario.from_dict(spec)
    if not isinstance(spec, str | os.PathLike):
        raise ScenarioError(
            f"expected a scenario name, a TOML file path or a dict, got {type(spec).__name__}"
        )
    path = Path(spec)
    if not path.suffix and not path.exists():
        bundled = list_scenarios()
        if str(spec) not in bundled:
            near = difflib.get_close_matches(str(spec), list(bundled), n=1)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            raise ScenarioError(
                f"no bundled scenario {str(spec)!r}{hint} (available: {', '.join(bundled)})"
            )
        path = bundled[str(spec)]
    if path.is_dir():
        raise ScenarioError(
            f"{path} is a folder; a scenario is a TOML file such as sims/paper.toml"
        )
    if not path.is_file():
        raise ScenarioError(f"scenario file not found: {path}")
    try:
        size = path.stat().st_size
    except OSError:
        size = 0  # the read below says why
    if size > MAX_SCENARIO_BYTES:
        raise ScenarioError(
            f"{path}: {size:_} bytes, more than a scenario's {MAX_SCENARIO_BYTES:_} "
            "(impedance.bounds.MAX_SCENARIO_BYTES): is it a scenario file?"
        )
    try:
        data = _parse_toml(path.read_text(encoding="utf-8-sig"))  # a byte-order mark is let in
    except OSError as exc:
        raise ScenarioError(
            f"cannot read the scenario file {path}: {exc.strerror or exc}"
        ) from None
    except UnicodeDecodeError:
        raise ScenarioError(
            f"{path} is not a text file (not UTF-8): a scenario is a TOML file such as "
            "sims/paper.toml"
        ) from None
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path}: not valid TOML: {exc}") from None
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: {exc}") from None
    try:
        return Scenario.from_dict(data, source=path.resolve())
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: {exc}") from None


def _parse_toml(text: str) -> dict[str, Any]:
    """``tomllib.loads(text)``, with arrays and tables nested deeper than
    :data:`~impedance.bounds.MAX_NESTING` and integers too long to read refused
    as a :class:`ScenarioError` (``tomllib`` would raise ``RecursionError`` or
    ``ValueError``)."""
    too_deep = ScenarioError(
        f"arrays or tables nested more than {MAX_NESTING} levels deep "
        "(impedance.bounds.MAX_NESTING); a scenario's deepest value, a gain matrix in "
        "[controller.impedance], nests 5"
    )
    try:
        data = tomllib.loads(text)
    except RecursionError:
        raise too_deep from None
    except ValueError as exc:
        if isinstance(exc, tomllib.TOMLDecodeError):
            raise
        raise ScenarioError(f"not valid TOML: {exc}") from None  # an integer of > 4300 digits
    if nesting_depth(data) > MAX_NESTING:
        raise too_deep
    return data


def parse_value(text: str) -> Any:
    """A command-line value as TOML would read it: ``2``, ``1.5``, ``[1, 2]``,
    ``"band_limited"``; a bare word is a string. A value nested deeper than
    :data:`~impedance.bounds.MAX_NESTING` is a :class:`ScenarioError`."""
    try:
        return _parse_toml(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text
