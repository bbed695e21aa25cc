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
from typing import Callable

from ..cache import cache_root

RECIPE_VERSION = 1
"""Bump when the recording or training below changes, so a cached default is rebuilt."""
DEFAULT_DEMOS = {"turtlebot": 150, "movo": 75}


def default_model_path(robot: str) -> Path:
    return cache_root() / "models" / f"symbols-{robot}-v{RECIPE_VERSION}.pt"


def ensure_default_symbol_model(robot: str, record: Callable[[Path, int], None],
                                on_stage: Callable[[str], None] | None = None, seed: int = 0) -> Path:
    """The cached default model of ``robot``, built first if missing: ``record(folder, count)`` writes the
    demonstrations (the CLI's recorder over the training maps), then the robot's pipeline trains on them."""
    import torch

    from .demos import load_demos
    from .model import save_symbol_model
    from .pipeline import train_symbol_model
    from .robots import demo_robot

    path = default_model_path(robot)
    if path.exists():
        return path
    profile = demo_robot(robot)
    torch.set_num_threads(1)
    with tempfile.TemporaryDirectory() as folder:
        record(Path(folder), DEFAULT_DEMOS[robot])
        model, _ = train_symbol_model(load_demos(Path(folder)), profile.pipeline_config(seed), profile.scanner,
                                      on_stage=on_stage)
    partial = path.with_suffix(".partial")
    save_symbol_model(model, partial, f"default: {DEFAULT_DEMOS[robot]} recorded demonstrations, seed {seed}")
    partial.replace(path)
    return path
