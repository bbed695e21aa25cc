"""Instructions to symbol sequences: the seq2seq of dissertation ch. 5 with symbol ids as its target vocabulary.

The encoder-decoder of :mod:`groundplan.grounding.seq2seq.model` (embedding
50, one GRU layer of 256, Bahdanau attention; frozen GloVe vectors as an
option) trained by its :func:`~groundplan.grounding.seq2seq.training.train_model`
on (instruction, the symbol sequence its demonstration reached)
(dissertation 7.3). Decoding is greedy and unconstrained (any sequence of
known symbols is well formed); the decoder's probability of the output is
the grounding's confidence.

The encoder (:data:`ENCODERS`) is the published GRU over learned word
embeddings (``gru``), the GRU over frozen all-MiniLM-L6-v2 word vectors
(``minilm``, :func:`~groundplan.grounding.seq2seq.pretrained.sentence_encoder_embeddings`),
or MiniLM itself over the instruction's word pieces, fine-tuned with the
translator (``minilm-ft``, :mod:`groundplan.grounding.seq2seq.transformer_encoder`),
which reads words (and misspellings) no training instruction had.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Callable, Mapping, Optional, Sequence

import torch

from ..grounding.seq2seq.decoding import decode_scored
from ..grounding.seq2seq.model import ModelConfig, Seq2Seq
from ..grounding.seq2seq.training import TrainingConfig, train_model
from ..grounding.seq2seq.vocabulary import Vocabulary, tokenize_command

LENGTH_MARGIN = 2
ENCODERS = ("gru", "minilm", "minilm-ft")
"""The translator's encoders: the GRU on learned or on frozen MiniLM word vectors, or MiniLM fine-tuned."""
EPOCHS = {"gru": 40, "minilm": 40, "minilm-ft": 20}
"""Training epochs per encoder. ``minilm-ft``'s 20 were chosen on the hand-written development commands
(``datasets/corridor-commands/dev``) and held-out generated phrasings of the default recordings: as accurate as
40 epochs (97.5% Turtlebot, 100% Movo, seed 0) in half the time."""


@dataclass
class SymbolTranslator:
    source_vocabulary: Vocabulary
    target_vocabulary: Vocabulary
    model: Seq2Seq
    max_target_length: int
    training: TrainingConfig
    encoder: str = "gru"
    """Which of :data:`ENCODERS` (``glove`` for a GRU on frozen GloVe vectors)."""

    @classmethod
    def fit(cls, instructions: Sequence[str], sequences: Sequence[Sequence[str]],
            training: TrainingConfig = TrainingConfig(epochs=40, batch_size=16), attention: str = "bahdanau",
            embeddings: Optional[Callable[[Vocabulary], torch.Tensor]] = None,
            encoder: str = "gru") -> "SymbolTranslator":
        """Train on ``instructions`` paired with symbol-id ``sequences`` (each at least one symbol);
        ``embeddings`` (frozen GloVe vectors) go with the ``gru`` encoder only."""
        if encoder not in ENCODERS:
            raise ValueError(f"encoder must be one of {', '.join(ENCODERS)}, got {encoder!r}")
        if embeddings is not None and encoder != "gru":
            raise ValueError(f"frozen word vectors go with the gru encoder, not {encoder!r}")
        if len(instructions) != len(sequences) or not instructions:
            raise ValueError(f"need as many symbol sequences as instructions, at least one; got "
                             f"{len(instructions)} and {len(sequences)}")
        sources = [tokenize_command(i) for i in instructions]
        targets = [list(s) for s in sequences]
        empty = next((i for i, t in enumerate(targets) if not t), None)
        if empty is not None:
            raise ValueError(f"instruction {empty + 1} ({instructions[empty]!r}) has an empty symbol sequence")
        source_vocabulary, target_vocabulary = Vocabulary.build(sources), Vocabulary.build(targets)
        label = "glove" if embeddings is not None else encoder
        if encoder == "minilm":
            from ..grounding.seq2seq.pretrained import sentence_encoder_embeddings

            embeddings = sentence_encoder_embeddings()
        pretrained = embeddings(source_vocabulary) if embeddings is not None else None
        network = "minilm-ft" if encoder == "minilm-ft" else "gru"
        ids = _source_ids(network, instructions, source_vocabulary)
        config = ModelConfig(len(source_vocabulary), len(target_vocabulary), attention=attention,
                             max_source_length=max(1, max(len(s) for s in ids)), encoder=network)
        if pretrained is not None:
            config = replace(config, embedding_size=int(pretrained.shape[1]), frozen_embeddings=True)
        torch.manual_seed(training.seed)
        model = Seq2Seq(config, pretrained)
        train_model(model, ids, [target_vocabulary.encode(t) for t in targets], training)
        return cls(source_vocabulary, target_vocabulary, model, max(len(t) for t in targets) + LENGTH_MARGIN, training,
                   label)

    def translate_scored(self, instructions: Sequence[str]) -> list[tuple[tuple[str, ...], float]]:
        """The symbol sequence for each instruction and the decoder's probability of it."""
        out = []
        for begin in range(0, len(instructions), 256):
            ids = _source_ids(self.model.config.encoder, instructions[begin:begin + 256], self.source_vocabulary)
            source, lengths = self.model.sources(ids)
            for row, log_probability in decode_scored(self.model, source, lengths, self.max_target_length):
                out.append((tuple(self.target_vocabulary.decode(row)), math.exp(log_probability)))
        return out

    def translate(self, instructions: Sequence[str]) -> list[tuple[str, ...]]:
        return [sequence for sequence, _ in self.translate_scored(instructions)]

    def known_fraction(self, instruction: str) -> float:
        words = tokenize_command(instruction)
        return sum(w in self.source_vocabulary for w in words) / len(words) if words else 0.0

    def to_payload(self) -> dict:
        return {"vocabulary": list(self.source_vocabulary.tokens), "labels": list(self.target_vocabulary.tokens),
                "model": self.model.config.to_dict(), "training": self.training.to_dict(),
                "max_target_length": self.max_target_length, "encoder": self.encoder, "weights": self.model.state_dict()}

    @classmethod
    def from_payload(cls, payload: Mapping) -> "SymbolTranslator":
        """The translator of :meth:`to_payload` (a file from before the encoder choice has the GRU)."""
        model = Seq2Seq(ModelConfig.from_dict(payload["model"]), pretrained_transformer=False)
        model.load_state_dict(payload["weights"])
        model.eval()
        return cls(Vocabulary(tuple(payload["vocabulary"])), Vocabulary(tuple(payload["labels"])), model,
                   int(payload["max_target_length"]), TrainingConfig.from_dict(payload["training"]),
                   str(payload.get("encoder", "gru")))


def _source_ids(network: str, instructions: Sequence[str], vocabulary: Vocabulary) -> list[list[int]]:
    """What the network's encoder reads: MiniLM word pieces (``minilm-ft``), else word ids of ``vocabulary``."""
    if network == "minilm-ft":
        from ..grounding.seq2seq.transformer_encoder import word_pieces

        return word_pieces().encode(list(instructions))
    return [vocabulary.encode(tokenize_command(i)) for i in instructions]
