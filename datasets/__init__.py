"""Corpora shipped inside the package, with their provenance in ``datasets/README.md``.

``RSS2017_CORPUS`` is the crowd-sourced multi-level Cleanup World corpus of
Arumugam et al. (RSS 2017, dissertation 4.3), the default training data of
the grounding verbs and of the default classifier grounder.
``RSS2017_LTL_CORPUS`` holds its commands whose goals read as LTL, with
their formulas (derived by :mod:`groundplan.grounding.ltl_from_goals`): real
language for the seq2seq translator.
``ICRA2018_CORPUS`` is the weakly supervised Cleanup corpus of Williams et
al. (ICRA 2018, dissertation ch. 6): commands with (start, end) state pairs,
the training data of the semantic parser.
"""

from __future__ import annotations

from pathlib import Path

DATASETS = Path(__file__).resolve().parent
RSS2017_CORPUS = DATASETS / "cleanup-rss2017"
RSS2017_LTL_CORPUS = DATASETS / "cleanup-rss2017-ltl"
ICRA2018_CORPUS = DATASETS / "cleanup-icra2018" / "train.jsonl"
