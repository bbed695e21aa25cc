"""Greedy and grammar-constrained decoding of a batch of commands.

Greedy decoding (as published, Gopalan et al. RSS 2018) takes the most
likely token at every step until the end symbol. Constrained decoding takes
the most likely token among those :class:`.grammar.PrefixGrammar` allows, so
every output is a well-formed prefix formula over the training
propositions. :func:`decode_scored` also gives each output's log
probability under the decoder (renormalised over the allowed tokens when
constrained), the confidence a grounder reports.
"""

from __future__ import annotations

import torch

from .grammar import PrefixGrammar
from .model import Seq2Seq
from .vocabulary import EOS_ID, PAD_ID, SOS_ID


def decode(model: Seq2Seq, source: torch.Tensor, lengths: torch.Tensor, max_length: int,
           grammar: PrefixGrammar | None = None) -> list[list[int]]:
    """Target ids per command (without EOS); ``grammar`` switches on constrained decoding.

    Outputs stop at EOS or after ``max_length`` tokens; constrained ones
    are then always one complete formula, since no token is allowed that
    leaves more open slots than tokens to come.
    """
    return [ids for ids, _ in decode_scored(model, source, lengths, max_length, grammar)]


@torch.no_grad()
def decode_scored(model: Seq2Seq, source: torch.Tensor, lengths: torch.Tensor, max_length: int,
                  grammar: PrefixGrammar | None = None) -> list[tuple[list[int], float]]:
    """As :func:`decode`, with the log probability of each output: the sum over its steps (EOS included)
    of the chosen token's log softmax, over the tokens ``grammar`` allows when given."""
    model.eval()
    outputs, keys, mask, state = model.encode(source, lengths)
    batch = source.shape[0]
    previous = torch.full((batch,), SOS_ID, dtype=torch.long)
    finished = torch.zeros(batch, dtype=torch.bool)
    emitted = torch.zeros((batch, max_length), dtype=torch.long)
    log_probability = torch.zeros(batch)
    if grammar is not None:
        arities = grammar.arities()
        open_slots = torch.ones(batch, dtype=torch.long)
    for t in range(max_length):
        logits, state = model.decoder.step(previous, state, outputs, keys, mask)
        if grammar is not None:
            remaining = torch.full((batch,), max_length - t - 1, dtype=torch.long)
            allowed = grammar.allowed(open_slots, remaining, arities)
            logits = logits.masked_fill(~allowed, float("-inf"))
        token = logits.argmax(dim=-1)
        chosen = torch.log_softmax(logits, dim=-1).gather(1, token[:, None])[:, 0]
        log_probability += torch.where(finished, torch.zeros_like(chosen), chosen)
        token = torch.where(finished, torch.full_like(token, PAD_ID), token)
        finished |= token == EOS_ID
        emitted[:, t] = torch.where(finished, torch.full_like(token, EOS_ID), token)
        if grammar is not None:
            open_slots = torch.where(finished, open_slots, open_slots - 1 + arities[token].clamp(min=0))
        if bool(finished.all()):
            break
        previous = token
    rows = emitted.tolist()
    return [(row[:row.index(EOS_ID)] if EOS_ID in row else row, float(score))
            for row, score in zip(rows, log_probability.tolist())]
