"""A trained command-to-formula translator: vocabularies, grammar and encoder-decoder.

:meth:`LtlTranslator.fit` builds the vocabularies from the training pairs
(the propositions are whatever non-operator tokens the targets use), trains
the network of :mod:`.model` and keeps everything needed to translate new
commands; :func:`save_translator` and :func:`load_translator` keep it in a grounding
model file of kind ``seq2seq-ltl``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable, Mapping, Optional, Sequence

import torch

from ...planning.ltl.formula import FormulaError
from ..model_file import FORMAT, FORMAT_VERSION, ModelFileError, read_model_file
from .decoding import decode_scored
from .grammar import PrefixGrammar
from .model import ModelConfig, Seq2Seq
from .propositions import parse_declared
from .training import EpochReport, TrainingConfig, epochs_used, train_model
from .vocabulary import Vocabulary, tokenize_command, tokenize_formula

KIND = "seq2seq-ltl"
# Room for formulas longer than any seen in training, within the decoder's reach.
TARGET_LENGTH_MARGIN = 4


class TrainingDataError(ValueError):
    """Training pairs that cannot be learned from; the message names the pair."""


@dataclass
class LtlTranslator:
    """Translates commands into prefix LTL formulas (dissertation ch. 5)."""

    source_vocabulary: Vocabulary
    target_vocabulary: Vocabulary
    model: Seq2Seq
    max_target_length: int
    training: TrainingConfig
    declared: tuple[str, ...] = ()
    epochs_used: int = 0

    def source_ids(self, commands: Sequence[str]) -> list[list[int]]:
        """What the encoder reads: word ids of the source vocabulary, or MiniLM word pieces (``minilm-ft``)."""
        return _source_ids(self.model.config, commands, self.source_vocabulary, self.target_vocabulary,
                           self.declared)

    @property
    def grammar(self) -> PrefixGrammar:
        return PrefixGrammar(self.target_vocabulary, self.declared)

    @property
    def propositions(self) -> tuple[str, ...]:
        return self.grammar.propositions

    @classmethod
    def fit(cls, commands: Sequence[str], formulas: Sequence[str], attention: str = "none",
            training: TrainingConfig = TrainingConfig(),
            embeddings: Optional[Callable[[Vocabulary], torch.Tensor]] = None,
            on_epoch: Optional[Callable[[EpochReport], None]] = None, declared: Sequence[str] = (),
            **architecture) -> "LtlTranslator":
        """Train on ``commands`` paired with prefix ``formulas``.

        ``embeddings`` maps the source vocabulary to a frozen embedding matrix
        (:mod:`.pretrained`); ``architecture`` overrides :class:`.ModelConfig`
        fields (``hidden_size`` ...). A malformed formula is refused, naming
        its position in ``formulas``. ``declared`` names are propositions even where they share an
        operator's letter (:mod:`.propositions`); the model file keeps them.
        """
        if len(commands) != len(formulas):
            raise TrainingDataError(f"{len(commands)} commands but {len(formulas)} formulas")
        if not commands:
            raise TrainingDataError("no training pairs")
        for number, formula in enumerate(formulas, start=1):
            try:
                parse_declared(formula, declared)
            except FormulaError as error:
                raise TrainingDataError(f"formula {number} ({formula!r}): {error}") from None
        targets = [tokenize_formula(f) for f in formulas]
        words = [tokenize_command(c) for c in commands]
        source_vocabulary, target_vocabulary = Vocabulary.build(words), Vocabulary.build(targets)
        if not PrefixGrammar(target_vocabulary, tuple(declared)).propositions:
            raise TrainingDataError("the formulas use no proposition")
        pretrained = embeddings(source_vocabulary) if embeddings is not None else None
        config = ModelConfig(len(source_vocabulary), len(target_vocabulary), attention=attention, **architecture)
        sources = _source_ids(config, commands, source_vocabulary, target_vocabulary, tuple(declared))
        config = replace(config, max_source_length=max(1, max(len(s[0] if config.decoder == "transformer" else s)
                                                                for s in sources)))
        if pretrained is not None:
            config = replace(config, embedding_size=int(pretrained.shape[1]), frozen_embeddings=True)
        torch.manual_seed(training.seed)
        model = Seq2Seq(config, pretrained)
        reports = train_model(model, sources, [target_vocabulary.encode(t) for t in targets], training, on_epoch)
        return cls(source_vocabulary, target_vocabulary, model,
                   max(len(t) for t in targets) + TARGET_LENGTH_MARGIN, training, tuple(declared),
                   epochs_used(reports))

    def translate(self, commands: Sequence[str], constrained: bool = True, batch_size: int = 256) -> list[str]:
        """The formula for each command; ``constrained`` guarantees well-formed output."""
        return [formula for formula, _ in self.translate_scored(commands, constrained, batch_size)]

    def translate_scored(self, commands: Sequence[str], constrained: bool = True,
                         batch_size: int = 256) -> list[tuple[str, float]]:
        """The formula for each command and the decoder's probability of it (:func:`.decoding.decode_scored`)."""
        grammar = self.grammar if constrained else None
        out = []
        for begin in range(0, len(commands), batch_size):
            source, lengths = self.model.sources(self.source_ids(commands[begin:begin + batch_size]))
            for row, log_probability in decode_scored(self.model, source, lengths, self.max_target_length, grammar):
                out.append((" ".join(self.target_vocabulary.decode(row)), math.exp(log_probability)))
        return out

    def known_fraction(self, command: str) -> float:
        """The share of ``command``'s words the source vocabulary has (0 for a command with no word)."""
        words = tokenize_command(command)
        return sum(w in self.source_vocabulary for w in words) / len(words) if words else 0.0

    def to_payload(self, corpus: str = "") -> dict:
        """The grounding model-file layout (:mod:`groundplan.grounding.model_file`), kind ``seq2seq-ltl``:
        plain data and tensors only, loadable with ``torch.load(weights_only=True)``."""
        return {
            "format": FORMAT, "format_version": FORMAT_VERSION, "kind": KIND,
            "architecture": architecture_name(self.model.config), "corpus": corpus,
            "vocabulary": list(self.source_vocabulary.tokens),
            "labels": list(self.target_vocabulary.tokens),
            "hyperparameters": {"model": self.model.config.to_dict(), "training": self.training.to_dict(),
                                "max_target_length": self.max_target_length,
                                "declared_propositions": list(self.declared), "epochs_used": self.epochs_used},
            "weights": self.model.state_dict(),
        }

    @classmethod
    def from_payload(cls, payload: Mapping, path: str | Path = "<model>") -> "LtlTranslator":
        if payload.get("kind") != KIND:
            raise ModelFileError(f"{path} holds a {payload.get('kind')!r} model, not a {KIND} translator")
        try:
            hyperparameters = payload["hyperparameters"]
            config = ModelConfig.from_dict(hyperparameters["model"])
            model = Seq2Seq(config, pretrained_transformer=False)
            model.load_state_dict(payload["weights"])
            model.eval()
            return cls(Vocabulary(tuple(payload["vocabulary"])), Vocabulary(tuple(payload["labels"])), model,
                       int(hyperparameters["max_target_length"]), TrainingConfig.from_dict(hyperparameters["training"]),
                       tuple(str(p) for p in hyperparameters.get("declared_propositions", ())),
                       int(hyperparameters.get("epochs_used", 0)))
        except (KeyError, TypeError, ValueError, RuntimeError) as error:
            raise ModelFileError(f"{path}: inconsistent {KIND} model file ({type(error).__name__}: {error})") from None


def architecture_name(config: ModelConfig) -> str:
    """The model file's ``architecture``: ``gru-<attention>`` (any encoder) or ``pretrained`` (MiniLM under
    the copy decoder)."""
    return "pretrained" if config.decoder == "transformer" else f"gru-{config.attention}"


def _source_ids(config: ModelConfig, commands: Sequence[str], vocabulary: Vocabulary, targets: Vocabulary,
                declared: tuple[str, ...]) -> list:
    """What the encoder reads (:meth:`LtlTranslator.source_ids`); for the copy decoder each command's ids come
    with the target id each word copies to: a proposition of the formulas whose name is that word."""
    if config.encoder == "minilm-ft":
        from .transformer_encoder import word_pieces

        pieces = word_pieces()
        if config.decoder == "transformer":
            copyable = {p.lower(): targets.index(p) for p in reversed(PrefixGrammar(targets, declared).propositions)}
            return pieces.encode_with_copies(list(commands), copyable)
        return pieces.encode(list(commands))
    return [vocabulary.encode(tokenize_command(c)) for c in commands]


def save_translator(translator: LtlTranslator, path: str | Path, corpus: str = "") -> Path:
    """Write ``translator`` to ``path`` (parent folders created)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save(translator.to_payload(corpus), path)
    return path


def load_translator(path: str | Path) -> LtlTranslator:
    """A translator from its model file; a file of another kind or version fails with :class:`ModelFileError`."""
    return LtlTranslator.from_payload(read_model_file(path), path)
