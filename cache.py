"""Where groundplan keeps what it builds once and reuses: trained default models, converted robot models.

The root is ``$GROUNDPLAN_CACHE``, else ``~/.cache/groundplan``; each kind of
artefact has its own folder below it (``models/``, ``robots/``).
"""

from __future__ import annotations

import os
from pathlib import Path

CACHE_ENV = "GROUNDPLAN_CACHE"


def cache_root() -> Path:
    """``$GROUNDPLAN_CACHE``, else ``~/.cache/groundplan``."""
    return Path(os.environ.get(CACHE_ENV) or Path.home() / ".cache" / "groundplan")
