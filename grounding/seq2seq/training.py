"""Training the encoder-decoder: Adam 0.001, per-sample teacher forcing (dissertation ch. 5).

Batches group commands of similar length (:func:`length_bucketed_batches`).
Each sample of a batch is fed, for the whole sequence, either the reference
previous token (teacher forcing, probability 0.5 as published) or the
model's own previous prediction. The loss is the mean cross-entropy of the
reference tokens and the end symbol. Everything random (initial weights,
dropout, batch order, teacher forcing, the validation split) is drawn from
the seed, so one seed gives one model.

A fixed epoch count undertrains small real corpora (and synthetic language
is too easy to show it), so training can stop early instead: with
``patience`` > 0, a seeded ``validation`` share of the training pairs is
held out, the model is scored on it after every epoch (exact match under
greedy decoding, then the held-out loss to break ties), and training stops
once ``patience`` epochs in a row bring no improvement, or at ``epochs``
(the ceiling); the best epoch's weights are kept.

On a few hundred real commands a model can sit on the majority formula for
its first epochs and learn only later, so the rule can wait longer: it never
stops before ``min_epochs``, its patience grows with the epoch of the best
model so far (``patience_growth`` x that epoch, when that is more than
``patience``), and with ``lr_decay`` < 1 each stretch of half a patience
without gain multiplies the learning rates by it (a plateau schedule) before
training gives up.
"""

from __future__ import annotations

import copy
import time
from dataclasses import asdict, dataclass
from typing import Callable, Mapping, Optional, Sequence

import numpy as np
import torch
from torch import nn

from ..finetuned import bf16_available
from .batching import target_batch
from .decoding import decode
from .model import Seq2Seq
from .vocabulary import PAD_ID, SOS_ID


@dataclass(frozen=True)
class TrainingConfig:
    """Optimisation settings; the published ones are the defaults except epochs and batch size.

    ``patience`` 0 trains exactly ``epochs``; otherwise ``epochs`` is the
    ceiling of early stopping on a ``validation`` share of the pairs.
    ``encoder_learning_rate`` is that of a fine-tuned transformer encoder;
    ``mixed_precision`` trains in bfloat16 autocast (weights and loss in float32) where the CPU computes
    bf16 natively (:func:`groundplan.grounding.finetuned.bf16_available`), in float32 elsewhere.
    """

    epochs: int = 20
    batch_size: int = 32
    learning_rate: float = 0.001
    teacher_forcing: float = 0.5
    seed: int = 0
    patience: int = 0
    validation: float = 0.1
    encoder_learning_rate: float = 5e-5
    min_epochs: int = 0
    patience_growth: float = 0.0
    lr_decay: float = 1.0
    mixed_precision: bool = False

    def __post_init__(self) -> None:
        if self.epochs < 1 or self.batch_size < 1:
            raise ValueError(f"epochs and batch_size must be at least 1, got {self.epochs}, {self.batch_size}")
        if not 0.0 <= self.teacher_forcing <= 1.0:
            raise ValueError(f"teacher_forcing must be a probability, got {self.teacher_forcing}")
        if self.patience < 0 or not 0.0 < self.validation < 1.0:
            raise ValueError(f"patience must be >= 0 and validation in (0, 1), got {self.patience}, {self.validation}")
        if self.min_epochs < 0 or self.patience_growth < 0 or not 0.0 < self.lr_decay <= 1.0:
            raise ValueError(f"min_epochs and patience_growth must be >= 0 and lr_decay in (0, 1], got "
                             f"{self.min_epochs}, {self.patience_growth}, {self.lr_decay}")

    def patience_at(self, best_epoch: int) -> int:
        """Epochs without gain that end training when the best model so far is from ``best_epoch``."""
        return max(self.patience, int(np.ceil(self.patience_growth * best_epoch)))

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping) -> "TrainingConfig":
        """A config from :meth:`to_dict`; files written before a field existed get its default."""
        return cls(**data)


@dataclass(frozen=True)
class EpochReport:
    """One epoch: training loss, time and, when stopping early, the held-out exact match and loss."""

    epoch: int
    loss: float
    seconds: float
    validation_accuracy: Optional[float] = None
    validation_loss: Optional[float] = None


def batch_loss(model: Seq2Seq, source: torch.Tensor, lengths: torch.Tensor, target: torch.Tensor,
               forced: torch.Tensor) -> torch.Tensor:
    """Mean token cross-entropy; rows with ``forced`` True are teacher-forced, the others free-running.
    The copy decoder (:mod:`.copy_decoder`) is always teacher-forced, in one pass."""
    outputs, keys, mask, state = model.encode(source, lengths)
    if model.copies:
        return model.decoder.forced_loss(target, outputs, mask, keys)
    previous = torch.full((source.shape[0],), SOS_ID, dtype=torch.long)
    step_logits = []
    for t in range(target.shape[1]):
        logits, state = model.decoder.step(previous, state, outputs, keys, mask)
        step_logits.append(logits)
        previous = torch.where(forced, target[:, t], logits.detach().argmax(dim=-1))
    logits = torch.stack(step_logits, dim=1)
    return nn.functional.cross_entropy(logits.reshape(-1, logits.shape[-1]), target.reshape(-1),
                                       ignore_index=PAD_ID)


def length_bucketed_batches(source_lengths: np.ndarray, target_lengths: np.ndarray, batch_size: int,
                            rng: np.random.Generator, pool: int = 50) -> list[np.ndarray]:
    """Shuffled batches of similar lengths, so little of each batch is padding.

    The shuffled corpus is cut into pools of ``pool`` batches; each pool is
    sorted by target then source length and cut into batches, and the
    batches are shuffled. Every sample appears once per epoch.
    """
    order = rng.permutation(len(source_lengths))
    batches = []
    for begin in range(0, len(order), batch_size * pool):
        chunk = order[begin:begin + batch_size * pool]
        chunk = chunk[np.lexsort((source_lengths[chunk], target_lengths[chunk]))]
        batches.extend(chunk[i:i + batch_size] for i in range(0, len(chunk), batch_size))
    return [batches[i] for i in rng.permutation(len(batches))]


def validation_split(count: int, config: TrainingConfig) -> tuple[np.ndarray, np.ndarray]:
    """(training rows, held-out rows) for early stopping, drawn from the seed; all rows train without it."""
    if config.patience == 0 or count < 2:
        return np.arange(count), np.arange(0)
    order = np.random.default_rng([config.seed, 1]).permutation(count)
    held = max(1, int(round(config.validation * count)))
    return np.sort(order[held:]), np.sort(order[:held])


@torch.no_grad()
def _score(model: Seq2Seq, sources: Sequence[Sequence[int]], targets: Sequence[Sequence[int]]) -> tuple[float, float]:
    """Exact match under greedy decoding and the teacher-forced loss on held-out pairs."""
    model.eval()
    source, lengths = model.sources(sources)
    target = target_batch(targets)
    predicted = decode(model, source, lengths, target.shape[1] + 4)
    accuracy = float(np.mean([p == list(t) for p, t in zip(predicted, targets)]))
    loss = batch_loss(model, source, lengths, target, torch.ones(len(sources), dtype=torch.bool))
    return accuracy, float(loss)


def train_model(model: Seq2Seq, sources: Sequence[Sequence[int]], targets: Sequence[Sequence[int]],
                config: TrainingConfig,
                on_epoch: Optional[Callable[[EpochReport], None]] = None) -> list[EpochReport]:
    """Train ``model`` in place on id sequences; returns every epoch's report. With early stopping
    (``config.patience``) the model ends with the weights of its best held-out epoch, and the last
    report's ``epoch`` is the one kept only when it was the best (see :func:`epochs_used`)."""
    if len(sources) != len(targets) or not sources:
        raise ValueError(f"need equally many sources and targets, at least one; got {len(sources)}, {len(targets)}")
    torch.manual_seed(config.seed)
    rng = np.random.default_rng(config.seed)
    named = [(n, p) for n, p in model.named_parameters() if p.requires_grad]
    transformer = [p for n, p in named if n.startswith("encoder.transformer.")]
    groups = [{"params": [p for n, p in named if not n.startswith("encoder.transformer.")]}]
    if transformer:
        groups.append({"params": transformer, "lr": config.encoder_learning_rate})
    optimiser = torch.optim.Adam(groups, lr=config.learning_rate)
    max_source = model.config.max_source_length
    train_rows, held_rows = validation_split(len(sources), config)
    held_sources, held_targets = [sources[i] for i in held_rows], [targets[i] for i in held_rows]
    sources, targets = [sources[i] for i in train_rows], [targets[i] for i in train_rows]
    source_lengths = np.array([min(len(s[0] if model.copies else s), max_source) for s in sources])
    target_lengths = np.array([len(t) for t in targets])
    mixed = config.mixed_precision and bf16_available()
    reports: list[EpochReport] = []
    best, best_state, since_best = None, None, 0
    for epoch in range(1, config.epochs + 1):
        model.train()
        start, total, count = time.perf_counter(), 0.0, 0
        for rows in length_bucketed_batches(source_lengths, target_lengths, config.batch_size, rng):
            source, lengths = model.sources([sources[i] for i in rows])
            target = target_batch([targets[i] for i in rows])
            forced = torch.from_numpy(rng.random(len(rows)) < config.teacher_forcing)
            with torch.autocast("cpu", dtype=torch.bfloat16, enabled=mixed):
                loss = batch_loss(model, source, lengths, target, forced)
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total, count = total + loss.item() * len(rows), count + len(rows)
        accuracy = held_loss = None
        if len(held_rows):
            accuracy, held_loss = _score(model, held_sources, held_targets)
        report = EpochReport(epoch, total / count, time.perf_counter() - start, accuracy, held_loss)
        reports.append(report)
        if on_epoch is not None:
            on_epoch(report)
        if accuracy is None:
            continue
        if best is None or (accuracy, -held_loss) > best[1:]:
            best, best_state, since_best = (epoch, accuracy, -held_loss), copy.deepcopy(model.state_dict()), 0
            continue
        since_best += 1
        patience = config.patience_at(best[0])
        if config.lr_decay < 1.0 and since_best % max(1, patience // 2) == 0:
            for group in optimiser.param_groups:
                group["lr"] *= config.lr_decay
        if since_best >= patience and epoch >= config.min_epochs:
            break
    if best_state is not None:
        model.load_state_dict(best_state)
    return reports


def epochs_used(reports: Sequence[EpochReport]) -> int:
    """The epoch whose weights training kept: the best held-out one when stopping early, else the last."""
    scored = [r for r in reports if r.validation_accuracy is not None]
    if not scored:
        return len(reports)
    return max(scored, key=lambda r: (r.validation_accuracy, -r.validation_loss, -r.epoch)).epoch
