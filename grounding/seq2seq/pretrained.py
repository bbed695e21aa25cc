"""Frozen pretrained word embeddings for the encoder (dissertation ch. 5, optional input).

Two sources, both offline, both returning a builder that maps the source
vocabulary to an embedding matrix for :meth:`.translator.LtlTranslator.fit`:

- GloVe-format text vectors (Pennington et al. 2014) read by
  :func:`groundplan.grounding.embeddings.load_glove`; words the file lacks
  get small seeded random vectors, frozen like the rest.
- The all-MiniLM-L6-v2 sentence encoder of
  :class:`groundplan.grounding.embeddings.SentenceEncoder`, applied to each
  vocabulary word on its own: a 384-dimensional vector per word.

The padding row is zero in both.
"""

from __future__ import annotations

from functools import partial
from pathlib import Path
from typing import Callable, Optional

import numpy as np
import torch

from ..embeddings import SentenceEncoder, load_glove
from .vocabulary import PAD_ID, SPECIALS, Vocabulary

EmbeddingBuilder = Callable[[Vocabulary], torch.Tensor]


def glove_embeddings(path: str | Path, seed: int = 0) -> EmbeddingBuilder:
    """A builder reading ``path`` for the vocabulary's words (picklable: a sweep's workers get it too)."""
    return partial(_glove_matrix, str(path), seed)


def _glove_matrix(path: str, seed: int, vocabulary: Vocabulary) -> torch.Tensor:
    vectors = load_glove(path, vocabulary.tokens[len(SPECIALS):])
    matrix, _ = vectors.matrix_for(vocabulary.tokens, np.random.default_rng(seed))
    matrix[PAD_ID] = 0.0
    return torch.from_numpy(matrix)


def sentence_encoder_embeddings(encoder: Optional[SentenceEncoder] = None) -> EmbeddingBuilder:
    """A builder encoding every word with the frozen sentence encoder (special tokens get zero rows;
    picklable like :func:`glove_embeddings`'s)."""
    return partial(_encoder_matrix, encoder or SentenceEncoder())


def _encoder_matrix(encoder: SentenceEncoder, vocabulary: Vocabulary) -> torch.Tensor:
    words = list(vocabulary.tokens[len(SPECIALS):])
    matrix = np.zeros((len(vocabulary), encoder.dim), dtype=np.float32)
    if words:
        matrix[len(SPECIALS):] = encoder.encode(words)
    return torch.from_numpy(matrix)
