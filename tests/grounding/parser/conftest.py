"""A slice of the shipped ICRA 2018 corpus for the parser's tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from groundplan.datasets import ICRA2018_CORPUS

SLICE = 40


@pytest.fixture(scope="session")
def corpus_slice(tmp_path_factory) -> Path:
    """The first 40 lines of the shipped corpus as a file."""
    path = tmp_path_factory.mktemp("icra2018") / "slice.jsonl"
    path.write_text("".join(ICRA2018_CORPUS.read_text().splitlines(keepends=True)[:SLICE]))
    return path
