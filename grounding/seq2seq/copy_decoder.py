"""``--arch pretrained``'s decoder: a Transformer decoder with copy attention over the command's words.

The decoder (Vaswani et al. 2017; pre-norm layers, learned positions) reads
the formula so far, attends to the encoder's outputs (the fine-tuned MiniLM
states of :mod:`.transformer_encoder`) and mixes two distributions over the
target vocabulary, as the pointer-generator does (See et al. 2017; Gu et al.
2016, CopyNet): the generator's softmax, and a copy distribution, an
attention over the source positions whose word is itself a target
proposition (a placeholder of a lifted command, a landmark whose name is its
proposition), each position's weight added to that proposition. A learned
gate weighs the two; where a command has no copyable word the output is the
generator's alone. The step's output is the log of the mixture, so
:mod:`.decoding`'s grammar mask and renormalisation apply unchanged.

Training is teacher-forced over the whole formula at once (one pass, a
causal mask); decoding runs one step at a time, re-reading the prefix (a
formula is at most a few dozen tokens).
"""

from __future__ import annotations

import math

import torch
from torch import nn

from .vocabulary import PAD_ID, SOS_ID

MAX_POSITIONS = 128
LAYERS = 2
HEADS = 4


class CopyTransformerDecoder(nn.Module):
    """Target tokens to log probabilities over the target vocabulary, with copying from the source."""

    def __init__(self, vocabulary_size: int, hidden_size: int, keep_probability: float) -> None:
        super().__init__()
        dropout = 1.0 - keep_probability
        self.embedding = nn.Embedding(vocabulary_size, hidden_size, padding_idx=PAD_ID)
        self.position = nn.Embedding(MAX_POSITIONS, hidden_size)
        layer = nn.TransformerDecoderLayer(hidden_size, HEADS, 2 * hidden_size, dropout, batch_first=True,
                                           norm_first=True)
        self.layers = nn.TransformerDecoder(layer, LAYERS, norm=nn.LayerNorm(hidden_size))
        self.generate = nn.Linear(hidden_size, vocabulary_size)
        self.copy_query = nn.Linear(hidden_size, hidden_size)
        self.gate = nn.Linear(2 * hidden_size, 1)

    def initial(self, start: torch.Tensor) -> torch.Tensor:
        """The decoding state before the first step: an empty prefix (the encoder's pooled state is unused)."""
        return torch.zeros((start.shape[0], 0), dtype=torch.long)

    def keys(self, encoder_outputs: torch.Tensor, copies: torch.Tensor) -> torch.Tensor:
        """What each step reads besides the outputs: the copy targets of the source positions."""
        return copies

    def log_probabilities(self, previous: torch.Tensor, memory: torch.Tensor, mask: torch.Tensor,
                          copies: torch.Tensor) -> torch.Tensor:
        """Log p(next token) at every position of ``previous`` (batch x time, starting with SOS).

        ``memory``: encoder outputs (batch x source x hidden); ``mask``: True at real source positions;
        ``copies``: per source position the target id its word copies to, PAD_ID where none.
        """
        steps = previous.shape[1]
        positions = torch.arange(steps)
        embedded = self.embedding(previous) * math.sqrt(self.embedding.embedding_dim) + self.position(positions)
        causal = torch.triu(torch.ones(steps, steps, dtype=torch.bool), diagonal=1)
        hidden = self.layers(embedded, memory, tgt_mask=causal, memory_key_padding_mask=~mask)
        generated = torch.softmax(self.generate(hidden), dim=-1)
        copyable = mask & (copies != PAD_ID)
        scores = torch.einsum("btd,bsd->bts", self.copy_query(hidden), memory) / math.sqrt(hidden.shape[-1])
        scores = scores.masked_fill(~copyable[:, None, :], float("-inf"))
        has_copy = copyable.any(dim=1)
        attention = torch.softmax(scores.masked_fill(~has_copy[:, None, None], 0.0), dim=-1)
        attention = attention * has_copy[:, None, None]
        context = torch.einsum("bts,bsd->btd", attention, memory)
        gate = torch.sigmoid(self.gate(torch.cat([hidden, context], dim=-1)))
        gate = torch.where(has_copy[:, None, None], gate, torch.ones_like(gate))
        copied = torch.zeros_like(generated).scatter_add_(
            2, copies[:, None, :].expand(-1, steps, -1), attention)
        mixture = gate * generated + (1.0 - gate) * copied
        return torch.log(mixture.clamp(min=1e-12))

    def step(self, previous: torch.Tensor, state: torch.Tensor, encoder_outputs: torch.Tensor,
             copies: torch.Tensor, mask: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Log probabilities of the next token and the new state: ``state`` is the prefix so far (SOS first,
        from the first step's ``previous``), ``copies`` the copy targets from :meth:`keys`."""
        prefix = torch.cat([state, previous[:, None]], dim=1)
        return self.log_probabilities(prefix, encoder_outputs, mask, copies)[:, -1], prefix

    def forced_loss(self, target: torch.Tensor, memory: torch.Tensor, mask: torch.Tensor,
                    copies: torch.Tensor) -> torch.Tensor:
        """Mean negative log likelihood of ``target`` (batch x time, ended by EOS, PAD-padded), teacher-forced."""
        previous = torch.cat([torch.full((target.shape[0], 1), SOS_ID, dtype=torch.long), target[:, :-1]], dim=1)
        log_p = self.log_probabilities(previous, memory, mask, copies)
        return nn.functional.nll_loss(log_p.reshape(-1, log_p.shape[-1]), target.reshape(-1), ignore_index=PAD_ID)
