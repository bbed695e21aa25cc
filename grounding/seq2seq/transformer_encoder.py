"""``--encoder minilm-ft``: the MiniLM transformer as the translator's encoder, fine-tuned with it.

Instead of the GRU over learned word embeddings (dissertation ch. 5), the
command's word pieces go through all-MiniLM-L6-v2 (Reimers and Gurevych
2019; :mod:`groundplan.grounding.finetuned` loads it offline), whose last
hidden states, projected to the decoder's size, are the encoder outputs the
attention reads; their masked mean, projected, starts the decoder. Every
transformer weight is trained with the translator, at the smaller
``encoder_learning_rate`` of :class:`.training.TrainingConfig`. The
transformer sees the command in order (no reversal: it attends both ways).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Mapping

import torch
from torch import nn

from ..finetuned import load_tokenizer, load_transformer, run_layers

KIND = "minilm-ft"
TRANSFORMER_PREFIX = "encoder.transformer."


class TransformerEncoder(nn.Module):
    """MiniLM over word-piece ids: outputs (batch x time x hidden) and a start state (batch x hidden)."""

    def __init__(self, hidden_size: int, keep_probability: float, pretrained: bool = True,
                 frozen_layers: int = 0) -> None:
        """``frozen_layers``: the embeddings and that many lowest layers keep their pretrained weights and run
        without gradients (0: all of MiniLM is fine-tuned)."""
        super().__init__()
        self.transformer = load_transformer(pretrained)
        self.frozen_layers = min(frozen_layers, len(self.transformer.encoder.layer))
        if self.frozen_layers:
            for module in (self.transformer.embeddings, *self.transformer.encoder.layer[:self.frozen_layers]):
                module.requires_grad_(False)
        width = self.transformer.config.hidden_size
        self.project = nn.Linear(width, hidden_size)
        self.start = nn.Linear(width, hidden_size)
        self.dropout = nn.Dropout(1.0 - keep_probability)

    def forward(self, source: torch.Tensor, lengths: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        mask = (torch.arange(source.shape[1])[None, :] < lengths[:, None]).long()
        if self.frozen_layers:
            with torch.no_grad():
                hidden = run_layers(self.transformer, self.transformer.embeddings(input_ids=source), mask, 0,
                                    self.frozen_layers)
            hidden = run_layers(self.transformer, hidden, mask, self.frozen_layers, len(self.transformer.encoder.layer))
        else:
            hidden = self.transformer(input_ids=source, attention_mask=mask).last_hidden_state
        weights = mask.unsqueeze(-1).to(hidden.dtype)
        pooled = (hidden * weights).sum(1) / weights.sum(1).clamp(min=1.0)
        return self.dropout(torch.tanh(self.project(hidden))), self.dropout(torch.tanh(self.start(pooled)))


class WordPieces:
    """Commands as the transformer's word-piece ids ([CLS] ... [SEP]), cut at ``max_length``."""

    def __init__(self, max_length: int = 64) -> None:
        self.max_length = max_length
        self.tokenizer = load_tokenizer()

    def encode(self, commands: list[str]) -> list[list[int]]:
        return [self.tokenizer(c, truncation=True, max_length=self.max_length)["input_ids"] for c in commands]

    def encode_with_copies(self, commands: list[str],
                           copyable: Mapping[str, int]) -> list[tuple[list[int], list[int]]]:
        """Word pieces and, per piece, the target id its whole word copies to (``copyable``: lower-cased
        word to target id; 0, the padding id, for a piece whose word is not there or for [CLS]/[SEP])."""
        rows = []
        for command in commands:
            encoded = self.tokenizer(command, truncation=True, max_length=self.max_length,
                                     return_offsets_mapping=True)
            spans: dict[int, list[int]] = {}
            for word, (begin, end) in zip(encoded.word_ids(), encoded["offset_mapping"]):
                if word is not None:
                    spans.setdefault(word, [begin, end])[1] = end
            copies = [0 if word is None else copyable.get(command[spans[word][0]:spans[word][1]].lower(), 0)
                      for word in encoded.word_ids()]
            rows.append((encoded["input_ids"], copies))
        return rows


@lru_cache(maxsize=None)
def word_pieces() -> WordPieces:
    """The shared :class:`WordPieces`, loaded once a process (reading the tokenizer costs more than a translation)."""
    return WordPieces()
