"""Learned symbols as a grounder (dissertation ch. 7), and the model-file readers of every grounder kind.

:class:`SymbolsGrounder` grounds an instruction to a
:class:`~groundplan.planning.task_spec.SymbolSequenceSpec` by its symbol
model's translator (:mod:`.model`). :data:`ALL_READERS` is grounding's
readers (:data:`groundplan.grounding.grounders.READERS`) with the symbol
models added: the CLI reads any model file through it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..grounding.grounders import READERS, SYMBOLS
from ..grounding.result import DEFAULT_THRESHOLD
from ..planning.oomdp import OOState
from . import model as symbol_model


@dataclass
class SymbolsGrounder:
    """A learned symbol model (:mod:`groundplan.symbols.model`) as a grounder: instructions to symbol sequences."""

    model: symbol_model.SymbolModel
    threshold: float = DEFAULT_THRESHOLD
    kind = SYMBOLS

    def ground(self, text: str, world: OOState | None = None) -> symbol_model.SymbolGrounding:
        return self.model.ground(text, world, self.threshold)


def _read(payload: dict, path: str | Path, threshold: float) -> SymbolsGrounder:
    return SymbolsGrounder(symbol_model.SymbolModel.from_payload(payload, path), threshold)


ALL_READERS = {**READERS, symbol_model.KIND: (SYMBOLS, _read)}
"""Every model-file kind groundplan grounds with -> (its grounder kind, its reader)."""
