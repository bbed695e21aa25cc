"""The labelled scenarios temporal formulas are planned in, by name (``--domain NAME``)."""

from __future__ import annotations

from typing import Callable

from ..ltl.labelled import LabelledScenario
from . import cleanup_4room, pick_place


LABELLED_SCENARIOS: dict[str, Callable[..., LabelledScenario]] = {
    "cleanup-4room": cleanup_4room.labelled_scenario,
    "pick-place": pick_place.labelled_scenario,
}


class UnknownLabelledScenario(KeyError):
    """A name that is no labelled scenario; the message lists the known ones."""

    def __str__(self) -> str:
        return self.args[0]


def labelled_scenario(name: str, **options) -> LabelledScenario:
    """Build the named scenario; an unknown name lists the known ones."""
    try:
        build = LABELLED_SCENARIOS[name]
    except KeyError:
        raise UnknownLabelledScenario(
            f"no temporal-task scenario {name!r}; choose one of: {', '.join(LABELLED_SCENARIOS)}") from None
    return build(**options)
