"""Each robot's default symbol model: recorded and trained once, then read from the cache (dissertation ch. 7).

``groundplan demo`` in a corridor world without ``--model`` grounds its
command with the robot's default symbol model: the scripted demonstrator
records the robot's behaviours over the five training maps (the Turtlebot
150 demonstrations, the Movo its published 75), the pipeline learns skills,
symbols and the translator (under a minute), and the model file is kept
under the cache's ``models/`` folder (:func:`groundplan.cache.cache_root`).
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from ..cache import cache_root

if TYPE_CHECKING:
    from .robots import DemoRobot

RECIPE_VERSION = 1
"""Bump when the recording or training below changes, so a cached default is rebuilt."""


def default_model_path(robot: str) -> Path:
    return cache_root() / "models" / f"symbols-{robot}-v{RECIPE_VERSION}.pt"


def ensure_default_symbol_model(profile: "DemoRobot", record: Callable[[Path, int], None],
                                on_stage: Callable[[str], None] | None = None, seed: int = 0) -> Path:
    """The cached default model of the robot ``profile`` describes (:mod:`.robots`), built first if missing:
    ``record(folder, count)`` writes its ``default_demonstrations`` (the CLI's recorder over the training
    maps), then the robot's pipeline trains on them."""
    import torch

    from .demos import load_demos
    from .model import save_symbol_model
    from .pipeline import train_symbol_model
    path = default_model_path(profile.name)
    if path.exists():
        return path
    torch.set_num_threads(1)
    with tempfile.TemporaryDirectory() as folder:
        record(Path(folder), profile.default_demonstrations)
        model, _ = train_symbol_model(load_demos(Path(folder)), profile.pipeline_config(seed), profile.scanner,
                                      on_stage=on_stage)
    partial = path.with_suffix(".partial")
    save_symbol_model(model, partial, f"default: {profile.default_demonstrations} recorded demonstrations, seed {seed}")
    partial.replace(path)
    return path
