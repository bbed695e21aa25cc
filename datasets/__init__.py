"""Corpora shipped inside the package, with their provenance in ``datasets/README.md``.

``RSS2017_CORPUS`` is the crowd-sourced multi-level Cleanup World corpus of
Arumugam et al. (RSS 2017, dissertation 4.3), the default training data of
the grounding verbs and of the default classifier grounder.
"""

from __future__ import annotations

from pathlib import Path

DATASETS = Path(__file__).resolve().parent
RSS2017_CORPUS = DATASETS / "cleanup-rss2017"
