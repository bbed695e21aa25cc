"""The GRU encoder-decoder of dissertation ch. 5 (Gopalan et al. RSS 2018).

Embeddings of size 50, one GRU layer of 256 units on each side, dropout
(keep probability 0.8) on the input and the output of both GRUs, and the
source command fed in reverse (Sutskever et al. 2014). The decoder runs one
token at a time from the encoder's final state, with no attention, Bahdanau
attention or the encoder-agnostic attention (:mod:`.attention`). With
``encoder="minilm-ft"`` the GRU encoder is replaced by the fine-tuned MiniLM
transformer (:mod:`.transformer_encoder`), which reads the command in order;
with ``decoder="transformer"`` (attention ``copy``) the GRU decoder is
replaced by a Transformer decoder with copy attention (:mod:`.copy_decoder`),
and each source position carries the target id its word copies to. The two
together are ``--arch pretrained``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Mapping, Optional

import torch
from torch import nn
from torch.nn.utils.rnn import pack_padded_sequence, pad_packed_sequence

from .attention import BahdanauAttention, EncoderAgnosticAttention
from .batching import source_batch
from .vocabulary import PAD_ID

ATTENTIONS = ("none", "bahdanau", "agnostic")
ENCODERS = ("gru", "minilm-ft")
DECODERS = ("gru", "transformer")
COPY = "copy"


@dataclass(frozen=True)
class ModelConfig:
    """Architecture of one encoder-decoder; stored in the model file."""

    source_vocabulary_size: int
    target_vocabulary_size: int
    attention: str = "none"
    embedding_size: int = 50
    hidden_size: int = 256
    keep_probability: float = 0.8
    max_source_length: int = 64
    frozen_embeddings: bool = False
    encoder: str = "gru"
    decoder: str = "gru"
    frozen_layers: int = 0

    def __post_init__(self) -> None:
        if self.decoder not in DECODERS:
            raise ValueError(f"decoder must be one of {', '.join(DECODERS)}, got {self.decoder!r}")
        if self.decoder == "transformer" and (self.attention != COPY or self.encoder != "minilm-ft"):
            raise ValueError(f"the transformer decoder reads minilm-ft's word pieces with {COPY!r} attention, got "
                             f"encoder {self.encoder!r} and attention {self.attention!r}")
        if self.decoder == "gru" and self.attention not in ATTENTIONS:
            raise ValueError(f"attention must be one of {', '.join(ATTENTIONS)}, got {self.attention!r}")
        if self.encoder not in ENCODERS:
            raise ValueError(f"encoder must be one of {', '.join(ENCODERS)}, got {self.encoder!r}")
        if not 0.0 < self.keep_probability <= 1.0:
            raise ValueError(f"keep_probability must be in (0, 1], got {self.keep_probability}")

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping) -> "ModelConfig":
        return cls(**data)


class Encoder(nn.Module):
    """Embeds the (already reversed) command and runs the GRU over it."""

    def __init__(self, config: ModelConfig, pretrained: Optional[torch.Tensor] = None) -> None:
        super().__init__()
        self.embedding = nn.Embedding(config.source_vocabulary_size, config.embedding_size, padding_idx=PAD_ID)
        if pretrained is not None:
            if tuple(pretrained.shape) != (config.source_vocabulary_size, config.embedding_size):
                raise ValueError(f"pretrained embeddings have shape {tuple(pretrained.shape)}, expected "
                                 f"{(config.source_vocabulary_size, config.embedding_size)}")
            self.embedding.weight.data.copy_(pretrained)
        self.embedding.weight.requires_grad_(not config.frozen_embeddings)
        self.dropout = nn.Dropout(1.0 - config.keep_probability)
        self.gru = nn.GRU(config.embedding_size, config.hidden_size, batch_first=True)

    def forward(self, source: torch.Tensor, lengths: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Outputs (batch x time x hidden) and the final state (batch x hidden), both after dropout."""
        embedded = self.dropout(self.embedding(source))
        packed = pack_padded_sequence(embedded, lengths.cpu(), batch_first=True, enforce_sorted=False)
        outputs, final = self.gru(packed)
        outputs, _ = pad_packed_sequence(outputs, batch_first=True, total_length=source.shape[1])
        return self.dropout(outputs), self.dropout(final[0])


class Decoder(nn.Module):
    """One GRU step per output token, with the configured attention."""

    def __init__(self, config: ModelConfig) -> None:
        super().__init__()
        self.attention_kind = config.attention
        hidden, embedding = config.hidden_size, config.embedding_size
        self.embedding = nn.Embedding(config.target_vocabulary_size, embedding, padding_idx=PAD_ID)
        self.dropout = nn.Dropout(1.0 - config.keep_probability)
        if config.attention == "none":
            self.attention = None
            self.gru = nn.GRUCell(embedding, hidden)
            self.out = nn.Linear(hidden, config.target_vocabulary_size)
        elif config.attention == "bahdanau":
            self.attention = BahdanauAttention(hidden)
            self.gru = nn.GRUCell(embedding + hidden, hidden)
            self.out = nn.Linear(2 * hidden, config.target_vocabulary_size)
        else:
            self.attention = EncoderAgnosticAttention(hidden, embedding, config.max_source_length)
            self.combine = nn.Linear(embedding + hidden, embedding)
            self.gru = nn.GRUCell(embedding, hidden)
            self.out = nn.Linear(hidden, config.target_vocabulary_size)

    def initial(self, start: torch.Tensor) -> torch.Tensor:
        """The state before the first step: the encoder's final state."""
        return start

    def keys(self, encoder_outputs: torch.Tensor) -> Optional[torch.Tensor]:
        return None if self.attention is None else self.attention.keys(encoder_outputs)

    def step(self, previous: torch.Tensor, state: torch.Tensor, encoder_outputs: torch.Tensor,
             encoder_keys: Optional[torch.Tensor], mask: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Logits over the target vocabulary and the new state, from the previous token ids."""
        embedded = self.dropout(self.embedding(previous))
        if self.attention is None:
            state = self.gru(embedded, state)
            return self.out(self.dropout(state)), state
        context, _ = self.attention(state, embedded, encoder_outputs, encoder_keys, mask)
        if self.attention_kind == "bahdanau":
            state = self.gru(torch.cat([embedded, context], dim=-1), state)
            return self.out(self.dropout(torch.cat([state, context], dim=-1))), state
        state = self.gru(torch.relu(self.combine(torch.cat([embedded, context], dim=-1))), state)
        return self.out(self.dropout(state)), state


class Seq2Seq(nn.Module):
    """Encoder and decoder together; decoding loops live in :mod:`.decoding` and :mod:`.training`."""

    def __init__(self, config: ModelConfig, pretrained: Optional[torch.Tensor] = None,
                 pretrained_transformer: bool = True) -> None:
        """``pretrained``: word embeddings for the GRU encoder; ``pretrained_transformer``: start a
        ``minilm-ft`` encoder from MiniLM's weights (``False`` when a model file brings its own)."""
        super().__init__()
        self.config = config
        if config.encoder == "minilm-ft":
            from .transformer_encoder import TransformerEncoder

            self.encoder = TransformerEncoder(config.hidden_size, config.keep_probability, pretrained_transformer,
                                              config.frozen_layers)
        else:
            self.encoder = Encoder(config, pretrained)
        if config.decoder == "transformer":
            from .copy_decoder import CopyTransformerDecoder

            self.decoder = CopyTransformerDecoder(config.target_vocabulary_size, config.hidden_size,
                                                  config.keep_probability)
        else:
            self.decoder = Decoder(config)

    @property
    def copies(self) -> bool:
        """Whether a source is (ids, copy target ids), as the copy decoder reads it."""
        return self.config.decoder == "transformer"

    def sources(self, ids) -> tuple[torch.Tensor, torch.Tensor]:
        """A padded source batch as this encoder reads it: reversed for the GRU, in order for the transformer;
        for the copy decoder (batch x time x 2), the ids and their copy targets."""
        reverse = self.config.encoder == "gru"
        if not self.copies:
            return source_batch(ids, self.config.max_source_length, reverse=reverse)
        pieces, lengths = source_batch([p for p, _ in ids], self.config.max_source_length, reverse=reverse)
        copies, _ = source_batch([c for _, c in ids], self.config.max_source_length, reverse=reverse)
        return torch.stack([pieces, copies], dim=-1), lengths

    def encode(self, source: torch.Tensor, lengths: torch.Tensor):
        """Encoder outputs, their attention keys (the copy targets for the copy decoder), the padding mask and
        the decoder's start state."""
        mask = torch.arange(source.shape[1])[None, :] < lengths[:, None]
        if self.copies:
            outputs, final = self.encoder(source[..., 0], lengths)
            return outputs, self.decoder.keys(outputs, source[..., 1]), mask, self.decoder.initial(final)
        outputs, final = self.encoder(source, lengths)
        return outputs, self.decoder.keys(outputs), mask, self.decoder.initial(final)
