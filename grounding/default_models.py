"""Default grounders: trained once, on first use, from data the package ships, then read from a cache.

- ``classifier``: Single-RNN (Arumugam et al., RSS 2017; dissertation 4.4)
  on the whole shipped RSS 2017 Cleanup corpus (``groundplan.datasets``,
  all three levels, labels lifted in the corpus's world), the published
  optimiser settings and 20 epochs.
- ``parser``: the weakly supervised CCG parser (Williams et al., ICRA 2018;
  dissertation ch. 6) learned from the shipped ICRA 2018 corpus of commands
  with state pairs (``groundplan.datasets``), the published 15 epochs.
- ``seq2seq``: the GRU encoder-decoder (Gopalan et al., RSS 2018;
  dissertation ch. 5) on a seeded synthetic ``cleanup-4room`` corpus from
  :mod:`.ltl_corpus_gen` (rooms R, C, B, Y and the chair), so that "go to the
  blue room but avoid the red room" becomes ``& F B G ! R``. Hidden size 128
  (the published 256 trains twice as slowly for no gain on this corpus).

A model file lives in :func:`cache_dir` (``models/`` of the cache root,
``$GROUNDPLAN_CACHE`` else ``~/.cache/groundplan``) under a name keyed by the SHA-256 of the
recipe, :data:`RECIPE_VERSION`, the model-file format version and the
training data itself, so a changed corpus or recipe trains a new model and
the same inputs reuse the file. It is written to a temporary file beside
its final name and renamed, so an interrupted or concurrent run never
leaves half a model. Seeds are fixed and training runs on one torch thread,
so the same recipe gives the same weights.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable, Iterator, Mapping, Sequence, Union

import torch

from ..cache import cache_root
from ..datasets import ICRA2018_CORPUS, RSS2017_CORPUS
from ..planning.domains import cleanup_4room
from .dataset import load_multilevel_corpus
from .grounders import CLASSIFIER, GROUNDER_KINDS, PARSER, READERS, SEQ2SEQ, Grounder, Reader, load_grounder
from .ltl_corpus_gen import GENERATORS
from .model_file import FORMAT_VERSION, ModelFileError, classifier_payload
from .prediction import LiftedExample
from .result import DEFAULT_THRESHOLD
from .seq2seq.training import TrainingConfig
from .seq2seq.translator import LtlTranslator
from .training import train_classifier
from .vocabulary import LabelSpace

RECIPE_VERSION = 1
"""Bump when the training code changes what a recipe produces, so cached models are retrained."""


class GrounderError(ValueError):
    """A ``--grounder`` / ``--model`` choice that names no usable grounder; the message says why."""


@dataclass(frozen=True)
class ClassifierRecipe:
    """How the default classifier is trained (on the shipped RSS 2017 corpus)."""

    model: str = "single-rnn"
    epochs: int = 20
    seed: int = 0

    def data(self) -> tuple[list[LiftedExample], LabelSpace]:
        corpus = load_multilevel_corpus(RSS2017_CORPUS)
        return list(corpus.examples), corpus.labels

    def steps(self) -> int:
        return 1 if self.model == "ibm2" else self.epochs


@dataclass(frozen=True)
class Seq2SeqRecipe:
    """How the default LTL translator is trained (on a seeded synthetic corpus of ``domain``)."""

    domain: str = cleanup_4room.NAME
    commands: int = 3000
    corpus_seed: int = 0
    attention: str = "none"
    hidden_size: int = 128
    epochs: int = 25
    batch_size: int = 32
    seed: int = 0

    def data(self) -> list[tuple[str, str]]:
        return [(p.command, p.formula) for p in GENERATORS[self.domain](self.commands, seed=self.corpus_seed)]

    def steps(self) -> int:
        return self.epochs


@dataclass(frozen=True)
class ParserRecipe:
    """How the default semantic parser is learned (on the shipped ICRA 2018 corpus)."""

    epochs: int = 15
    seed: int = 0

    def data(self) -> str:
        return ICRA2018_CORPUS.read_text(encoding="utf-8")

    def steps(self) -> int:
        return self.epochs


Recipe = Union[ClassifierRecipe, Seq2SeqRecipe, ParserRecipe]
DEFAULT_RECIPES: dict[str, Recipe] = {CLASSIFIER: ClassifierRecipe(), SEQ2SEQ: Seq2SeqRecipe(), PARSER: ParserRecipe()}
"""The grounder kinds that have a default model, and how each is trained."""


def cache_dir() -> Path:
    """Where default models are kept: ``models/`` of the cache root (:func:`groundplan.cache.cache_root`)."""
    return cache_root() / "models"


def _recipe(kind: str, recipe: Recipe | None) -> Recipe:
    if kind not in DEFAULT_RECIPES:
        raise GrounderError(f"no default model for grounder kind {kind!r}: defaults exist for "
                            f"{', '.join(DEFAULT_RECIPES)}")
    recipe = DEFAULT_RECIPES[kind] if recipe is None else recipe
    if type(recipe) is not type(DEFAULT_RECIPES[kind]):
        raise GrounderError(f"a {type(recipe).__name__} does not train a {kind} grounder")
    return recipe


def _training_text(recipe: Recipe) -> str:
    """Exactly what training sees, as text: the hashed part of the cache key."""
    if isinstance(recipe, ParserRecipe):
        return recipe.data()
    if isinstance(recipe, ClassifierRecipe):
        examples, labels = recipe.data()
        return "\n".join([*(f"{e.level}\t{e.lifted}\t{e.text}" for e in examples),
                          *(f"label {level}\t{goal}" for level, goal in labels.labels)])
    return "\n".join(f"{formula}\t{command}" for command, formula in recipe.data())


def default_model_path(kind: str, recipe: Recipe | None = None, cache: Path | None = None) -> Path:
    """The cache file of ``kind``'s default model trained by ``recipe`` (whether or not it exists yet)."""
    recipe = _recipe(kind, recipe)
    header = json.dumps({"kind": kind, "recipe_version": RECIPE_VERSION, "model_format": FORMAT_VERSION,
                         "recipe": asdict(recipe)}, sort_keys=True)
    digest = hashlib.sha256((header + "\n" + _training_text(recipe)).encode("utf-8")).hexdigest()
    return (cache_dir() if cache is None else Path(cache)) / f"{kind}-{digest[:16]}.pt"


@contextlib.contextmanager
def _one_thread() -> Iterator[None]:
    """Train on one torch thread (the same seed then gives bit-identical weights), restoring the setting after."""
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def _train(recipe: Recipe, on_step: Callable[[float], None]) -> dict:
    """Train ``recipe`` and return its model-file payload; ``on_step(loss)`` after every epoch."""
    with _one_thread():
        if isinstance(recipe, ParserRecipe):
            return _train_parser(recipe, on_step)
        if isinstance(recipe, ClassifierRecipe):
            examples, labels = recipe.data()
            model = train_classifier(recipe.model, examples, labels, seed=recipe.seed, epochs=recipe.epochs,
                                     on_epoch=lambda epoch, loss: on_step(loss))
            return classifier_payload(model, corpus=f"groundplan.datasets/{RSS2017_CORPUS.name}")
        commands, formulas = zip(*recipe.data())
        translator = LtlTranslator.fit(
            list(commands), list(formulas), attention=recipe.attention, hidden_size=recipe.hidden_size,
            training=TrainingConfig(epochs=recipe.epochs, batch_size=recipe.batch_size, seed=recipe.seed),
            on_epoch=lambda report: on_step(report.loss))
        return translator.to_payload(corpus=f"ltl_corpus_gen {recipe.domain} x{recipe.commands} "
                                            f"seed {recipe.corpus_seed}")


def _train_parser(recipe: ParserRecipe, on_step: Callable[[float], None]) -> dict:
    """The parser's payload; ``on_step`` after every epoch with the share of commands whose top parse fails."""
    from .parser.corpus import load_corpus
    from .parser.learning import train
    from .parser.model import ParserSettings
    from .parser.model_file import parser_payload

    examples = load_corpus(ICRA2018_CORPUS)
    model, _ = train(examples, ParserSettings(epochs=recipe.epochs, seed=recipe.seed),
                     on_epoch=lambda row: on_step(1.0 - row["top_parse_valid"] / len(examples)))
    return parser_payload(model, corpus=f"groundplan.datasets/{ICRA2018_CORPUS.parent.name}")


def _save_atomically(payload: dict, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.stem}-", suffix=".part", dir=path.parent)
    try:
        with os.fdopen(handle, "wb") as stream:
            torch.save(payload, stream)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


@contextlib.contextmanager
def _progress_bar(enabled: bool, title: str, total: int) -> Iterator[Callable[[float], None]]:
    """A rich progress bar on stderr, one step per epoch; a no-op callback when not ``enabled``."""
    if not enabled:
        yield lambda loss: None
        return
    from rich.console import Console
    from rich.markup import escape
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    console = Console(stderr=True, highlight=False)
    console.print(escape(title), soft_wrap=True)
    with Progress(TextColumn("epoch"), BarColumn(), MofNCompleteColumn(), TextColumn("loss {task.fields[loss]}"),
                  TimeElapsedColumn(), console=console) as progress:
        task = progress.add_task("train", total=total, loss="—")
        yield lambda loss: progress.update(task, advance=1, loss=f"{loss:.3f}")


def ensure_default_model(kind: str, progress: bool = True, *, recipe: Recipe | None = None,
                         cache: Path | None = None, retrain: bool = False) -> Path:
    """The cached model file of ``kind``'s default grounder, trained now when missing (or ``retrain``)."""
    recipe = _recipe(kind, recipe)
    path = default_model_path(kind, recipe, cache)
    if retrain or not path.is_file():
        title = f"first use: training the default {kind} grounder, then keeping it in {path}"
        with _progress_bar(progress, title, recipe.steps()) as on_step:
            payload = _train(recipe, on_step)
        payload["default_model"] = {"recipe": asdict(recipe), "recipe_version": RECIPE_VERSION}
        _save_atomically(payload, path)
    return path


def default_grounder(kind: str, progress: bool = True, *, recipe: Recipe | None = None, cache: Path | None = None,
                     threshold: float = DEFAULT_THRESHOLD) -> Grounder:
    """``kind``'s default grounder (``classifier`` or ``seq2seq``), trained on first use with a progress
    bar (``progress``) and read from the cache afterwards."""
    path = ensure_default_model(kind, progress, recipe=recipe, cache=cache)
    try:
        return load_grounder(path, threshold)
    except ModelFileError as err:
        raise GrounderError(f"the cached default model is unusable ({err}); delete {path} to retrain it") from None


def grounder_for(kind: str | None = None, model: str | Path | None = None, progress: bool = True, *,
                 threshold: float = DEFAULT_THRESHOLD, cache: Path | None = None,
                 expected_labels: Sequence[tuple[int, str]] | None = None, recipe: Recipe | None = None,
                 readers: Mapping[str, tuple[str, Reader]] = READERS) -> Grounder:
    """The grounder the CLI's ``--grounder KIND`` / ``--model FILE`` name.

    A model file's kind is read from the file (``kind`` then only has to
    agree); without a file, ``kind`` (``classifier`` when None) picks its
    default grounder (``recipe`` another default of that kind, e.g. the
    seq2seq translator of the pick-and-place domain); ``expected_labels``
    refuses a classifier file trained for other labels; ``readers`` the model-file kinds it reads. Raises :class:`GrounderError` for an unknown kind, a
    kind that disagrees with the file or has no default, and
    :class:`.model_file.ModelFileError` for a missing or bad file.
    """
    if kind is not None and kind not in GROUNDER_KINDS:
        raise GrounderError(f"unknown grounder {kind!r}; choose one of {', '.join(GROUNDER_KINDS)}")
    known = [grounder_kind for grounder_kind, _ in readers.values()]
    if kind is not None and kind not in known:
        raise GrounderError(f"the {kind} grounder is not built yet; choose one of {', '.join(known)}")
    if model is not None:
        grounder = load_grounder(model, threshold, expected_labels, readers)
        if kind is not None and kind != grounder.kind:
            raise GrounderError(f"--grounder {kind} but {model} holds a {grounder.kind} model")
        return grounder
    return default_grounder(kind or CLASSIFIER, progress, recipe=recipe, cache=cache, threshold=threshold)
