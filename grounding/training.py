"""One entry point to train any reward-function classifier by name (IBM2, Multi-NN, Multi-RNN, Single-RNN,
and ``minilm-ft``, the fine-tuned sentence encoder, which is slow and so not among :data:`MODEL_NAMES`).

Any name may end in ``*N`` (``multi-rnn+minilm*5``): N seeds of that model, their probabilities averaged
(:mod:`.classifier_ensemble`)."""

from __future__ import annotations

from typing import Callable, Sequence

from .classifier_ensemble import MAX_MEMBERS, ClassifierEnsemble
from .classifiers import ARCHITECTURES, Hyperparameters, NeuralGrounder
from .embeddings import SentenceEncoder, WordVectors
from .finetuned import ARCHITECTURE as FINE_TUNED, FineTunedGrounder, FineTuneSettings
from .ibm2 import IBM2Grounder
from .prediction import LiftedExample
from .vocabulary import LabelSpace

ENCODER_SUFFIX = "+minilm"
TOKENS_SUFFIX = "+minilm-tokens"  # frozen MiniLM token embeddings into the GRU, and its sentence vector
MODEL_NAMES = ("ibm2", *ARCHITECTURES)
DISPLAY = {"ibm2": "IBM Model 2", "multi-nn": "Multi-NN", "multi-rnn": "Multi-RNN", "single-rnn": "Single-RNN",
           FINE_TUNED: "MiniLM fine-tuned"}


def split_members(name: str) -> tuple[str, int]:
    """A model name's single model and its number of seeds: ``multi-rnn*5`` is (``multi-rnn``, 5), ``ibm2`` (``ibm2``, 1).

    Raises ``ValueError`` for a count that is not a whole number from 2 to :data:`MAX_MEMBERS`."""
    base, star, count = name.rpartition("*")
    if not star:
        return name, 1
    if not count.isdigit() or not 2 <= int(count) <= MAX_MEMBERS:
        raise ValueError(f"{name!r}: an ensemble is NAME*N with N seeds, 2 <= N <= {MAX_MEMBERS} (got {count!r})")
    return base, int(count)


def check_model_name(name: str) -> None:
    """Raise ``ValueError`` for a name that is not a model (``ibm2``, ``single-rnn``, ``single-rnn+minilm``,
    ``multi-rnn*5``, ...)."""
    name, members = split_members(name)
    if members > 1 and name == "ibm2":
        raise ValueError("ibm2 is trained by EM from one fixed start: its seeds would all agree, so it has no ensemble")
    if name == FINE_TUNED:
        return
    base, suffix = _split(name)
    if base not in MODEL_NAMES or (base == "ibm2" and suffix) or (suffix == TOKENS_SUFFIX and not base.endswith("rnn")):
        choices = ", ".join([*MODEL_NAMES, FINE_TUNED, *(f"{m}{ENCODER_SUFFIX}" for m in ARCHITECTURES),
                             *(f"{m}{TOKENS_SUFFIX}" for m in ARCHITECTURES if m.endswith("rnn"))])
        raise ValueError(f"unknown model {name!r}; choose one of {choices} (NAME*N: N seeds of NAME)")


def _split(name: str) -> tuple[str, str]:
    """A model name's architecture and its encoder suffix (``""``, ``+minilm`` or ``+minilm-tokens``)."""
    for suffix in (TOKENS_SUFFIX, ENCODER_SUFFIX):
        if name.endswith(suffix):
            return name[: -len(suffix)], suffix
    return name, ""


def display_name(name: str) -> str:
    name, members = split_members(name)
    base, suffix = _split(name)
    seeds = f", {members} seeds" if members > 1 else ""
    return DISPLAY[base] + {"": "", ENCODER_SUFFIX: " + MiniLM", TOKENS_SUFFIX: " + MiniLM tokens"}[suffix] + seeds


def train_classifier(name: str, examples: Sequence[LiftedExample], labels: LabelSpace, seed: int = 0,
                     epochs: int | None = None, encoder: SentenceEncoder | None = None,
                     word_vectors: WordVectors | None = None, word_vectors_name: str = "",
                     on_epoch: Callable[[int, float], None] | None = None):
    """Train the model ``name`` on ``examples``; ``+minilm`` names add the frozen sentence encoder's vectors,
    ``+minilm-tokens`` names also feed its contextual token embeddings (one per word) to the GRU,
    ``word_vectors`` (GloVe format, named ``word_vectors_name``) initialise an RNN's word embeddings.
    ``NAME*N`` trains N members with seeds ``seed`` to ``seed + N - 1`` into a :class:`ClassifierEnsemble`
    (``on_epoch`` counts every member's epochs in turn)."""
    check_model_name(name)
    single, members = split_members(name)
    if members > 1:
        return ClassifierEnsemble([train_classifier(single, examples, labels, seed + i, epochs, encoder, word_vectors,
                                                    word_vectors_name, on_epoch) for i in range(members)])
    if name == "ibm2":
        return IBM2Grounder.fit(examples, labels)
    if name == FINE_TUNED:
        settings = FineTuneSettings(seed=seed, **({} if epochs is None else {"epochs": epochs}))
        return FineTunedGrounder.fit(examples, labels, settings, on_epoch=on_epoch)
    architecture, suffix = _split(name)
    with_encoder = bool(suffix)
    settings = {"architecture": architecture, "sentence_encoder": with_encoder,
                "token_encoder": suffix == TOKENS_SUFFIX, "seed": seed}
    if epochs is not None:
        settings["epochs"] = epochs
    if word_vectors is not None:
        settings["word_vectors"] = word_vectors_name or "given"
    return NeuralGrounder.fit(examples, labels, Hyperparameters(**settings), encoder=encoder if with_encoder else None,
                              word_vectors=word_vectors, on_epoch=on_epoch)
