"""Padded tensors from token-id lists: sources reversed, targets ended by EOS."""

from __future__ import annotations

from typing import Sequence

import torch

from .vocabulary import EOS_ID, PAD_ID


def source_batch(sequences: Sequence[Sequence[int]], max_length: int,
                 reverse: bool = True) -> tuple[torch.Tensor, torch.Tensor]:
    """Each command's first ``max_length`` ids, reversed (Sutskever et al. 2014) unless ``reverse`` is off,
    padded; and the lengths.

    An empty command becomes the single padding id, so the encoder always
    sees at least one step.
    """
    rows = [(list(reversed(list(s)[:max_length])) if reverse else list(s)[:max_length]) or [PAD_ID]
            for s in sequences]
    lengths = torch.tensor([len(r) for r in rows], dtype=torch.long)
    batch = torch.full((len(rows), int(lengths.max())), PAD_ID, dtype=torch.long)
    for i, row in enumerate(rows):
        batch[i, :len(row)] = torch.tensor(row, dtype=torch.long)
    return batch, lengths


def target_batch(sequences: Sequence[Sequence[int]]) -> torch.Tensor:
    """Each formula's ids followed by EOS, padded with PAD (ignored by the loss)."""
    rows = [list(s) + [EOS_ID] for s in sequences]
    batch = torch.full((len(rows), max(len(r) for r in rows)), PAD_ID, dtype=torch.long)
    for i, row in enumerate(rows):
        batch[i, :len(row)] = torch.tensor(row, dtype=torch.long)
    return batch
