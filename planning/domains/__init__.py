"""Planning domains and their named scenarios, as ``--domain NAME`` names them.

:data:`SCENARIOS` maps each registered name to the builder of its
:class:`PlanningScenario`; :func:`load_planning_scenario` also accepts
``module:function`` and ``path/to/file.py:function`` for a scenario defined
outside the package (the CLI tests use a tiny grid world that way).
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
from pathlib import Path
from typing import Callable

from ..scenario import PlanningScenario


def _taxi(**options) -> PlanningScenario:
    from .taxi_scenario import taxi_scenario

    return taxi_scenario(**options)


def _cleanup(name: str) -> Callable[..., PlanningScenario]:
    def build(**options) -> PlanningScenario:
        from .cleanup_scenarios import cleanup_scenario

        return cleanup_scenario(name, **options)

    return build


def _cleanup_4room(**options) -> PlanningScenario:
    from .cleanup_4room import cleanup_4room_scenario

    return cleanup_4room_scenario(**options)


SCENARIOS: dict[str, Callable[..., PlanningScenario]] = {
    "taxi": _taxi,
    **{name: _cleanup(name) for name in (
        "cleanup-3rm-1obj", "cleanup-3rm", "cleanup-4rm", "cleanup-rss2017", "cleanup-6rm")},
    "cleanup-4room": _cleanup_4room,
}


class UnknownDomain(KeyError):
    """No scenario has this name (the message lists the known ones)."""

    def __str__(self) -> str:
        return str(self.args[0])


def scenario(name: str, **options) -> PlanningScenario:
    """Build the registered scenario ``name``; an unknown name lists the known ones."""
    try:
        build = SCENARIOS[name]
    except KeyError:
        raise UnknownDomain(f"unknown domain {name!r}; choose one of: {', '.join(SCENARIOS)}") from None
    return build(**options)


def load_planning_scenario(spec: str) -> PlanningScenario:
    """Build the scenario ``spec`` names.

    ``spec`` is a registered name (see :data:`SCENARIOS`),
    ``package.module:function`` or ``path/to/file.py:function``; the function
    is called without arguments and must return a :class:`PlanningScenario`.
    Raises :class:`UnknownDomain` when nothing has that name; a registered
    scenario whose module fails to import raises that ``ImportError``.
    """
    if spec in SCENARIOS:
        return scenario(spec)
    if ":" not in spec:
        raise UnknownDomain(f"unknown domain {spec!r}; choose one of: {', '.join(SCENARIOS)} "
                            "(or module:function, path/to/file.py:function)")
    where, _, function = spec.rpartition(":")
    if where.endswith(".py"):
        if not Path(where).is_file():
            raise UnknownDomain(f"unknown domain {spec!r}: no such file {where}")
        module = _module_from_file(Path(where))
    else:
        try:
            module = importlib.import_module(where)
        except ModuleNotFoundError as missing:
            if missing.name is None or not where.startswith(missing.name):
                raise
            raise UnknownDomain(f"unknown domain {spec!r}: no module named {missing.name!r}") from None
    build = getattr(module, function, None)
    if build is None:
        raise UnknownDomain(f"unknown domain {spec!r}: {where} defines no function {function!r}")
    result = build()
    if not isinstance(result, PlanningScenario):
        raise TypeError(f"{spec} returned a {type(result).__name__}, not a PlanningScenario")
    return result


def _module_from_file(path: Path):
    """Import a scenario file once per process, under a name derived from its path."""
    path = path.resolve()
    name = "_groundplan_scenario_" + hashlib.sha1(str(path).encode()).hexdigest()[:12]
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module
