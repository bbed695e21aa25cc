"""Each robot's default symbol model: recorded and trained once, then read from the cache (dissertation ch. 7).

``groundplan demo`` in a corridor world without ``--model`` grounds its
command with the robot's default symbol model: the scripted demonstrator
records the robot's behaviours over the five training maps (the Turtlebot
150 demonstrations, the Movo its published 75), the pipeline learns skills,
symbols and the translator, and the model file is kept under the cache's
``models/`` folder (:func:`groundplan.cache.cache_root`), one per translator
encoder. The default encoder is MiniLM fine-tuned (``minilm-ft``): on the
hand-written corridor commands it reads more than the published GRU (README,
learned symbols); it trains in one to two minutes on two busy cores, where
the GRU takes seconds.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from ..cache import cache_root

if TYPE_CHECKING:
    from .robots import DemoRobot

RECIPE_VERSION = 2
"""Bump when the recording or training below changes, so a cached default is rebuilt."""
DEFAULT_ENCODER = "minilm-ft"
"""The default models' translator encoder (:data:`.translator.ENCODERS`)."""


def default_model_path(robot: str, encoder: str = DEFAULT_ENCODER) -> Path:
    return cache_root() / "models" / f"symbols-{robot}-{encoder}-v{RECIPE_VERSION}.pt"


def ensure_default_symbol_model(profile: "DemoRobot", record: Callable[[Path, int], None],
                                on_stage: Callable[[str], None] | None = None, seed: int = 0,
                                encoder: str = DEFAULT_ENCODER) -> Path:
    """The cached default model of the robot ``profile`` describes (:mod:`.robots`) with the translator on
    ``encoder``, built first if missing: ``record(folder, count)`` writes its ``default_demonstrations`` (the
    CLI's recorder over the training maps), then the robot's pipeline trains on them."""
    import torch

    from .demos import load_demos
    from .model import save_symbol_model
    from .pipeline import train_symbol_model
    path = default_model_path(profile.name, encoder)
    if path.exists():
        return path
    torch.set_num_threads(1)
    with tempfile.TemporaryDirectory() as folder:
        record(Path(folder), profile.default_demonstrations)
        model, _ = train_symbol_model(load_demos(Path(folder)), profile.pipeline_config(seed, encoder=encoder),
                                      profile.scanner, on_stage=on_stage)
    partial = path.with_suffix(".partial")
    save_symbol_model(model, partial, f"default: {profile.default_demonstrations} recorded demonstrations, seed {seed}, "
                                      f"{encoder} encoder")
    partial.replace(path)
    return path
