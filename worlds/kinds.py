"""World files by kind: ``kind:`` names the module that reads the rest (declared, never inferred).

:func:`load_world` reads an embedded world by name (``models/worlds/``) or a
world file, looks up its ``kind`` in :data:`WORLD_KINDS` and loads the file
into that kind's dataclass, then validates it; a file without ``kind``, or
with an unknown one, is refused naming the file and the known kinds.
"""

from __future__ import annotations

from pathlib import Path

from .cleanup import CleanupWorld
from .corridor import CorridorWorld
from .files import WORLDS, read_yaml, read_yaml_file, resolve_embedded
from .schema import ScenarioError
from .table import TabletopWorld
from .world import World

WORLD_KINDS: dict[str, type] = {"cleanup": CleanupWorld, "corridor": CorridorWorld, "table": TabletopWorld}
"""Every world kind by the name its files declare."""


def load_world(name_or_path: str | Path) -> World:
    """An embedded world by name (``cleanup-4room``) or a world YAML file, of the kind it declares, validated."""
    path = resolve_embedded(name_or_path, WORLDS, "world")
    read = read_yaml_file(path, "world")
    kind = read[1].get("kind") if isinstance(read[1], dict) else None
    if kind not in WORLD_KINDS:
        given = "no 'kind' key" if kind is None else f"kind {kind!r}"
        raise ScenarioError(f"{path}: {given}: a world file declares its kind, one of {', '.join(WORLD_KINDS)}")
    world = read_yaml(path, WORLD_KINDS[kind], f"{kind} world", read)
    world.validate(str(path))
    return world

