"""Demonstrations on disk: the design's ``.npz`` trajectories with an instruction and a label sidecar.

A demonstration ``NAME`` is three files in one folder (DESIGN.md, "Data
formats"):

- ``NAME.npz``: ``observations`` (T_o x D, LIDAR ranges in metres, misses
  inf), ``t_observations`` (T_o, s), ``actions`` (T_a x A, twist commands
  v, omega), ``t_actions`` (T_a, s). Sensors and commands run at different
  rates (the Turtlebot's LIDAR at 30 Hz, its commands at 20 Hz), so each
  stream has its own time stamps.
- ``NAME.txt``: the instruction, one line.
- ``NAME.label.json`` (optional): the behaviour, the world, and when each
  phase of the demonstration ended and where (``phase_ends``,
  ``phase_places``). Labels are used only to score the unsupervised
  learning, never by it.

:func:`load_demos` reads a folder and refuses anything malformed with a
:class:`DemoError` naming the file and what is wrong (a missing sidecar, a
missing array, shapes or time stamps that disagree, a rate far from the
folder's others).
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..planning.domains.corridor import ALL_BEHAVIOURS

ARRAYS = ("observations", "t_observations", "actions", "t_actions")
RATE_TOLERANCE = 0.2
"""A demonstration's stream rate may differ from the folder's median rate by this fraction at most."""


class DemoError(ValueError):
    """A demonstration that cannot be used; the message names the file."""


@dataclass(frozen=True)
class DemoLabel:
    """The ground truth of a demonstration (scoring only): behaviour, world, and each phase's end time and place."""

    behaviour: str
    world: str
    phase_ends: tuple[float, ...]
    phase_places: tuple[str, ...]

    def to_dict(self) -> dict:
        return {"behaviour": self.behaviour, "world": self.world, "phase_ends": list(self.phase_ends),
                "phase_places": list(self.phase_places)}


@dataclass
class Demonstration:
    name: str
    observations: np.ndarray
    t_observations: np.ndarray
    actions: np.ndarray
    t_actions: np.ndarray
    instruction: str
    label: DemoLabel | None = None
    source: str = field(default="", compare=False)

    @property
    def action_rate_hz(self) -> float:
        return float(1.0 / np.median(np.diff(self.t_actions)))

    @property
    def observation_rate_hz(self) -> float:
        return float(1.0 / np.median(np.diff(self.t_observations)))

    def observation_at(self, t: float) -> np.ndarray:
        """The latest scan taken at or before ``t`` (the first one if none is)."""
        index = int(np.searchsorted(self.t_observations, t + 1e-9, side="right")) - 1
        return self.observations[max(index, 0)]


def save_demo(demo: Demonstration, folder: Path) -> Path:
    """Write ``demo``'s three files into ``folder``; returns the ``.npz`` path."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{demo.name}.npz"
    np.savez_compressed(path, observations=demo.observations.astype(np.float32),
                        t_observations=demo.t_observations, actions=demo.actions.astype(np.float32),
                        t_actions=demo.t_actions)
    (folder / f"{demo.name}.txt").write_text(demo.instruction.strip() + "\n")
    if demo.label is not None:
        (folder / f"{demo.name}.label.json").write_text(json.dumps(demo.label.to_dict(), indent=1) + "\n")
    return path


def _label(path: Path) -> DemoLabel | None:
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text())
        label = DemoLabel(str(data["behaviour"]), str(data.get("world", "")),
                          tuple(float(t) for t in data["phase_ends"]), tuple(str(p) for p in data["phase_places"]))
    except (json.JSONDecodeError, KeyError, TypeError, ValueError) as err:
        raise DemoError(f"{path}: not a label sidecar ({type(err).__name__}: {err})") from None
    if label.behaviour not in ALL_BEHAVIOURS:
        raise DemoError(f"{path}: behaviour {label.behaviour!r} is none of {', '.join(ALL_BEHAVIOURS)}")
    if len(label.phase_ends) != len(label.phase_places):
        raise DemoError(f"{path}: {len(label.phase_ends)} phase_ends but {len(label.phase_places)} phase_places")
    return label


def _check_stream(path: Path, values: np.ndarray, times: np.ndarray, what: str) -> None:
    if values.ndim != 2 or values.shape[0] < 2 or values.shape[1] < 1:
        raise DemoError(f"{path}: {what} must be a (T, D) array with T >= 2, got shape {values.shape}")
    if times.ndim != 1 or len(times) != len(values):
        raise DemoError(f"{path}: t_{what} has shape {times.shape}, but {what} has {len(values)} rows")
    if not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0):
        raise DemoError(f"{path}: t_{what} must be finite and strictly increasing")


def load_demo(path: Path) -> Demonstration:
    """One demonstration from its ``.npz`` and sidecars, checked."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            missing = [key for key in ARRAYS if key not in data.files]
            if missing:
                raise DemoError(f"{path}: missing array {', '.join(missing)} (a demonstration has {', '.join(ARRAYS)})")
            arrays = {key: np.asarray(data[key], dtype=float) for key in ARRAYS}
    except (OSError, ValueError, zipfile.BadZipFile) as err:
        if isinstance(err, DemoError):
            raise
        raise DemoError(f"{path}: not a readable .npz file ({type(err).__name__}: {err})") from None
    _check_stream(path, arrays["observations"], arrays["t_observations"], "observations")
    _check_stream(path, arrays["actions"], arrays["t_actions"], "actions")
    if np.isnan(arrays["observations"]).any() or not np.all(np.isfinite(arrays["actions"])):
        raise DemoError(f"{path}: observations hold NaN or actions are not finite")
    text_path = path.with_suffix(".txt")
    if not text_path.exists():
        raise DemoError(f"{path}: its instruction sidecar {text_path.name} is missing")
    try:
        instruction = text_path.read_text(encoding="utf-8").strip()
    except UnicodeDecodeError as err:
        raise DemoError(f"{text_path}: not UTF-8 text (byte {err.start})") from None
    if not instruction:
        raise DemoError(f"{text_path}: the instruction is empty")
    return Demonstration(path.stem, arrays["observations"], arrays["t_observations"], arrays["actions"],
                         arrays["t_actions"], instruction, _label(path.with_name(f"{path.stem}.label.json")), str(path))


def load_demos(folder: Path) -> list[Demonstration]:
    """Every demonstration in ``folder`` (sorted by name), checked one by one and against each other."""
    folder = Path(folder)
    if not folder.is_dir():
        raise DemoError(f"{folder}: no such folder of demonstrations")
    paths = sorted(folder.glob("*.npz"))
    if not paths:
        raise DemoError(f"{folder}: no demonstrations (*.npz) in it")
    for label in sorted(folder.glob("*.label.json")):
        if not label.with_name(label.name.removesuffix(".label.json") + ".npz").exists():
            raise DemoError(f"{label}: a demonstration's label with no {label.name.removesuffix('.label.json')}.npz "
                            f"beside it (its trajectory is missing)")
    demos = [load_demo(p) for p in paths]
    for what in ("observations", "actions"):
        widths = {getattr(d, what).shape[1] for d in demos}
        if len(widths) > 1:
            first = demos[0]
            odd = next(d for d in demos if getattr(d, what).shape[1] != getattr(first, what).shape[1])
            raise DemoError(f"{odd.source}: {what} are {getattr(odd, what).shape[1]} wide, but "
                            f"{first.source}'s are {getattr(first, what).shape[1]}")
    for rate in ("action_rate_hz", "observation_rate_hz"):
        median = float(np.median([getattr(d, rate) for d in demos]))
        for d in demos:
            if abs(getattr(d, rate) - median) > RATE_TOLERANCE * median:
                raise DemoError(f"{d.source}: {rate.split('_')[0]} rate {getattr(d, rate):.1f} Hz, the folder's is "
                                f"{median:.1f} Hz")
    return demos
