"""The typed schema of scenario and world files: types, ranges and units, checked before anything is built.

Scenario and world files are read into dataclasses (:mod:`.scenario`; the
world kinds :mod:`.cleanup`, :mod:`.corridor`, :mod:`.table`) by Drake's
``yaml_load_typed`` (:mod:`.files`, YAML 1.2). Before that, :func:`check_types` walks the raw YAML
against the dataclasses' field types and names the key path of the first
value of the wrong type (``perturbation.after_push_s: expected a number,
got 'soon'``; ``lidar.enabled: expected true or false, got 'maybe'``).
After it,
:func:`check_ranges` holds every number to its range and unit
(:data:`RANGES`), and :func:`check_budget` bounds the work a run can ask
for, so no value in a file can hang a simulation or allocate terabytes
(``plant.time_step: 1e-12``, ``planner_rate_hz: 1e12``, ``cell_size:
1000``): at most :data:`MAX_UPDATES` discrete updates per run and worlds
at most :data:`MAX_WORLD_M` across.
"""

# No `from __future__ import annotations`: the field types are read as objects.
import dataclasses
import math
import typing


class ScenarioError(ValueError):
    """A scenario or world that cannot be used; the message names the file and the key or element."""

MAX_UPDATES = 2e8
"""The most discrete updates (plant steps, planner and sensor ticks) one run may schedule."""
MAX_WORLD_M = 100.0
"""The widest a world may be (m): its occupancy grids stay a few megabytes."""

_XY = (-MAX_WORLD_M, MAX_WORLD_M, "m")
_CELLS = (0, 300, "cells")
RANGES: dict[str, dict[str, tuple[float, float, str]]] = {
    "Scenario": {"planner_rate_hz": (0.1, 1000.0, "Hz"), "planning_latency_s": (0.0, 60.0, "s"),
                 "max_sim_s": (0.01, 86400.0, "s"), "skill_retries": (0, 1000, "tries")},
    "MultibodyPlantConfig": {"time_step": (1e-5, 0.1, "s"), "penetration_allowance": (1e-6, 1.0, "m"),
                             "stiction_tolerance": (1e-6, 1.0, "m/s")},
    "Start": {"x": _XY, "y": _XY, "yaw_deg": (-720.0, 720.0, "deg")},
    "Task": {"gltl_mu": (1e-9, 1.0 - 1e-9, "")},
    "Lidar": {"rays": (1, 4096, "rays"), "fov_deg": (1.0, 360.0, "deg"), "range_max": (0.05, 100.0, "m"),
              "noise_std": (0.0, 1.0, "m"), "rate_hz": (0.1, 1000.0, "Hz")},
    "Perturbation": {"after_push_s": (0.0, 86400.0, "s"), "x": _XY, "y": _XY},
    "BehaviourGoal": {"x0": _XY, "y0": _XY, "x1": _XY, "y1": _XY, "yaw_deg": (-720.0, 720.0, "deg"),
                      "yaw_tol_deg": (0.0, 180.0, "deg"), "straight_m": (0.0, MAX_WORLD_M, "m"),
                      "turn_deg": (-720.0, 720.0, "deg")},
    "CleanupWorld": {"cell_size": (0.05, 2.0, "m"), "wall_thickness": (0.001, 1.0, "m"),
                     "wall_height": (0.01, 5.0, "m"), "door_width": (0.05, 4.0, "m")},
    "CorridorWorld": {"wall_thickness": (0.001, 1.0, "m"), "wall_height": (0.01, 5.0, "m")},
    "Room": {"left": _CELLS, "bottom": _CELLS, "right": _CELLS, "top": _CELLS},
    "Door": {"x": _CELLS, "y": _CELLS},
    "Corridor": {"x0": _XY, "y0": _XY, "x1": _XY, "y1": _XY},
    "Block": {"x": _XY, "y": _XY, "yaw_deg": (-720.0, 720.0, "deg"), "size": (0.01, 2.0, "m"),
              "tag_id": (0, 586, "")},
    "OverheadCamera": {"height_m": (0.1, 50.0, "m"), "focal_px": (1.0, 1e5, "px"),
                       "position_noise_std": (0.0, 1.0, "m"), "yaw_noise_std": (0.0, math.pi, "rad")},
    "CameraConfig": {"width": (1, 4096, "px"), "height": (1, 4096, "px"), "fps": (0.1, 1000.0, "Hz")},
    "Area": {"x": _XY, "y": _XY, "length": (0.01, 10.0, "m"), "width": (0.01, 10.0, "m")},
    "Table": {"x": _XY, "y": _XY, "z": (0.0, 5.0, "m"), "length": (0.05, 10.0, "m"), "width": (0.05, 10.0, "m"),
              "thickness": (0.001, 1.0, "m")},
    "Bin": {"x": _XY, "y": _XY, "length": (0.02, 5.0, "m"), "width": (0.02, 5.0, "m"),
            "wall_height": (0.005, 2.0, "m"), "wall_thickness": (0.001, 0.5, "m"),
            "floor_thickness": (0.001, 0.5, "m")},
    "WristCamera": {"width": (1, 4096, "px"), "height": (1, 4096, "px"), "fov_y_deg": (1.0, 179.0, "deg"),
                    "depth_min": (0.001, 10.0, "m"), "depth_max": (0.01, 100.0, "m")},
    "TabletopWorld": {"block_size": (0.005, 1.0, "m"), "tag_edge": (0.001, 1.0, "m")},
}
"""Per schema class, per field: ``(lowest, highest, unit)``, both ends allowed."""


def _fields(schema) -> dict[str, typing.Any] | None:
    """A dataclass's or a Drake ``__fields__`` class's field types by name; None for anything else."""
    if dataclasses.is_dataclass(schema):
        return {f.name: f.type for f in dataclasses.fields(schema)}
    drake_fields = getattr(schema, "__fields__", None)
    if drake_fields is not None:
        return {f.name: f.type for f in drake_fields}
    return None


def _describe(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _wrong(path: str, expected: str, value) -> ScenarioError:
    return ScenarioError(f"{path or 'the file'}: expected {expected}, got {_describe(value)}")


def check_types(data, schema, path: str = "") -> None:
    """Refuse the first value in ``data`` (parsed YAML) that does not fit ``schema``, naming its key path."""
    origin, args = typing.get_origin(schema), typing.get_args(schema)
    if origin is typing.Union:
        if data is None and type(None) in args:
            return
        options = [a for a in args if a is not type(None)]
        if len(options) == 1:
            return check_types(data, options[0], path)
        raise ScenarioError(f"{path}: the schema's union {schema} is not supported")
    if origin in (list, typing.List):
        if not isinstance(data, list):
            raise _wrong(path, "a list", data)
        for i, item in enumerate(data):
            check_types(item, args[0] if args else typing.Any, f"{path}[{i}]")
        return
    if origin in (dict, typing.Dict):
        if not isinstance(data, dict):
            raise _wrong(path, "a mapping", data)
        for key, item in data.items():
            if not isinstance(key, str):
                raise _wrong(f"{path} key", "text", key)
            check_types(item, args[1] if args else typing.Any, f"{path}.{key}" if path else key)
        return
    if schema is typing.Any:
        return
    if schema is bool:
        if not isinstance(data, bool):
            raise _wrong(path, "true or false", data)
    elif schema is int:
        if isinstance(data, bool) or not isinstance(data, int):
            raise _wrong(path, "a whole number", data)
    elif schema is float:
        if isinstance(data, bool) or not isinstance(data, (int, float)):
            raise _wrong(path, "a number", data)
        if not math.isfinite(data):
            raise _wrong(path, "a finite number", data)
    elif schema is str:
        if not isinstance(data, str):
            raise _wrong(path, "text", data)
    else:
        fields = _fields(schema)
        if fields is None:
            return  # a type Drake's loader checks on its own
        if not isinstance(data, dict):
            raise _wrong(path, f"a mapping of {schema.__name__}'s keys", data)
        for key, item in data.items():
            where = f"{path}.{key}" if path else str(key)
            if key not in fields:
                raise ScenarioError(f"{where}: unknown key (known: {', '.join(fields)})")
            check_types(item, fields[key], where)


def check_ranges(value, path: str = "") -> None:
    """Refuse the first number in a loaded schema object outside its :data:`RANGES` entry, naming key and unit."""
    fields = _fields(type(value))
    if fields is None:
        if isinstance(value, (list, tuple)):
            for i, item in enumerate(value):
                check_ranges(item, f"{path}[{i}]")
        elif isinstance(value, dict):
            for key, item in value.items():
                check_ranges(item, f"{path}.{key}" if path else str(key))
        return
    limits = RANGES.get(type(value).__name__, {})
    for name in fields:
        item = getattr(value, name)
        where = f"{path}.{name}" if path else name
        if name in limits and item is not None:
            lo, hi, unit = limits[name]
            if not (isinstance(item, (int, float)) and math.isfinite(item) and lo <= item <= hi):
                raise ScenarioError(f"{where}: {item!r} {unit} is outside [{lo:g}, {hi:g}] {unit}".replace("  ", " "))
        else:
            check_ranges(item, where)


def check_budget(scenario) -> None:
    """Refuse a scenario whose run would schedule more than :data:`MAX_UPDATES` discrete updates."""
    rates = {"plant.time_step": 1.0 / scenario.plant.time_step, "planner_rate_hz": scenario.planner_rate_hz,
             "lidar.rate_hz": scenario.lidar.rate_hz if scenario.lidar.enabled else 0.0}
    updates = scenario.max_sim_s * sum(rates.values())
    if updates > MAX_UPDATES:
        fastest = max(rates, key=rates.get)
        raise ScenarioError(f"max_sim_s {scenario.max_sim_s:g} s at {fastest} ({rates[fastest]:g} updates/s) "
                            f"schedules {updates:.3g} updates, more than the budget of {MAX_UPDATES:.0e}: "
                            "shorten max_sim_s or slow the rate")


def check_world_extent(world) -> None:
    """Refuse a Cleanup World wider than :data:`MAX_WORLD_M` (its grids would not fit in memory)."""
    cells = max([max(r.right, r.top) for r in world.rooms] + [0])
    if cells * world.cell_size > MAX_WORLD_M:
        raise ScenarioError(f"cell_size: {cells} cells of {world.cell_size:g} m make the world "
                            f"{cells * world.cell_size:g} m across, more than {MAX_WORLD_M:g} m")
