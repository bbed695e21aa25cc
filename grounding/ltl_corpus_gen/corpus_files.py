"""Writing a command-formula corpus in the parallel format of DESIGN.md (``NAME.en`` / ``NAME.ml``)."""

from __future__ import annotations

from pathlib import Path
from typing import Iterable


def write_corpus(pairs: Iterable[tuple[str, str]], directory: str | Path, name: str) -> tuple[Path, Path]:
    """Write ``name.en`` and ``name.ml`` (DESIGN.md parallel format) in ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    commands, formulas = [], []
    for number, (command, formula) in enumerate(pairs, start=1):
        if "\n" in command or "\n" in formula or not formula.strip():
            raise ValueError(f"pair {number} cannot be one line each: {command!r} / {formula!r}")
        commands.append(command)
        formulas.append(formula)
    text_path, label_path = directory / f"{name}.en", directory / f"{name}.ml"
    text_path.write_text("".join(c + "\n" for c in commands), encoding="utf-8")
    label_path.write_text("".join(f + "\n" for f in formulas), encoding="utf-8")
    return text_path, label_path
