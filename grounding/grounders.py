"""One protocol for every grounder, and a model file to a grounder by the kind the file records.

A :class:`Grounder` has a ``kind`` (the CLI's ``--grounder`` vocabulary:
``classifier``, ``seq2seq``; ``parser`` and ``symbols`` join later) and
``ground(text, world=None) -> Grounding``, whose ``spec`` is the task spec
the planner consumes (design card, Key interfaces):

- :class:`ClassifierGrounder`: a multi-level reward-function classifier
  (Arumugam et al., RSS 2017; dissertation 4.3, 4.4) gives a lifted
  :class:`GoalSpec` at its predicted AMDP level; ``world`` is where its goal
  is bound for display (the corpus's world by default).
- :class:`Seq2SeqGrounder`: the GRU encoder-decoder (Gopalan et al., RSS
  2018; dissertation ch. 5) gives a :class:`FormulaSpec`; its propositions
  name regions of the scenario, so ``world`` is not used.
- :class:`.parser.grounder.ParserGrounder`: the weakly supervised CCG
  parser (Williams et al., ICRA 2018; dissertation ch. 6) gives a
  :class:`LogicalGoalSpec`, its references resolved in ``world`` for display.
- learned symbols (dissertation ch. 7, :class:`groundplan.symbols.grounder.SymbolsGrounder`)
  give a :class:`SymbolSequenceSpec` carrying its symbol model.

:func:`load_grounder` reads a grounding model file (:mod:`.model_file`,
checked and loaded with ``torch.load(weights_only=True)``) and dispatches
on its ``kind`` field to a reader in ``readers`` (:data:`READERS`, this
package's kinds; :data:`groundplan.symbols.grounder.ALL_READERS` adds the
symbol models, so grounding/ never imports symbols/).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Mapping, Protocol, Sequence

from ..planning.oomdp import OOState
from . import model_file
from .classifier_grounding import ground_command
from .model_file import Classifier, ModelFileError, check_labels, classifier_from_payload, read_model_file
from .parser import grounder as parser_grounder
from .parser import model_file as parser_model_file
from .parser.grounder import ParserGrounder
from .result import DEFAULT_THRESHOLD, FormulaGrounding, GoalGrounding, Grounding
from .seq2seq import translator as seq2seq_translator
from .seq2seq.end_to_end import ground_formula
from .seq2seq.lifted import translator_from_payload
from .seq2seq.translator import LtlTranslator

CLASSIFIER, SEQ2SEQ, PARSER, SYMBOLS = "classifier", "seq2seq", parser_grounder.KIND, "symbols"
GROUNDER_KINDS = (CLASSIFIER, SEQ2SEQ, PARSER, SYMBOLS)
"""Every ``--grounder`` kind of the CLI."""


class Grounder(Protocol):
    """Anything that grounds a command to a task spec."""

    kind: str

    def ground(self, text: str, world: OOState | None = None) -> Grounding:
        """The task spec ``text`` names (in ``world``, where the kind uses one), with its probability."""


@dataclass
class ClassifierGrounder:
    """A trained reward-function classifier (:mod:`.classifiers`, :mod:`.ibm2`) as a grounder."""

    model: Classifier
    threshold: float = DEFAULT_THRESHOLD
    kind = CLASSIFIER

    def ground(self, text: str, world: OOState | None = None) -> GoalGrounding:
        return ground_command(self.model, text, world, self.threshold)


@dataclass
class Seq2SeqGrounder:
    """A trained command-to-LTL translator (:mod:`.seq2seq.translator`, or lifted: :mod:`.seq2seq.lifted`) as a
    grounder."""

    translator: LtlTranslator
    threshold: float = DEFAULT_THRESHOLD
    kind = SEQ2SEQ

    def ground(self, text: str, world: OOState | None = None) -> FormulaGrounding:
        return ground_formula(self.translator, text, self.threshold)


Reader = Callable[[dict, "str | Path", float], Grounder]
"""A model file's checked payload, its path (for errors) and the threshold -> its grounder."""

READERS: Mapping[str, tuple[str, Reader]] = {
    model_file.CLASSIFIER: (CLASSIFIER, lambda p, path, t: ClassifierGrounder(classifier_from_payload(p, path), t)),
    seq2seq_translator.KIND: (SEQ2SEQ, lambda p, path, t: Seq2SeqGrounder(translator_from_payload(p, path), t)),
    parser_model_file.KIND: (PARSER, lambda p, path, t: ParserGrounder(parser_model_file.parser_from_payload(p, path), t)),
}
"""A model file's ``kind`` field -> (the grounder kind it is, its reader), for this package's grounders."""


def grounder_from_payload(payload: dict, path: str | Path = "<model>", threshold: float = DEFAULT_THRESHOLD,
                          readers: Mapping[str, tuple[str, Reader]] = READERS) -> Grounder:
    """The grounder for a checked model-file payload (:func:`.model_file.read_model_file`)."""
    entry = readers.get(payload["kind"])
    if entry is None:
        raise ModelFileError(f"{path} holds a {payload['kind']!r} model; groundplan grounds with model files of kind "
                             f"{', '.join(map(repr, readers))}")
    return entry[1](payload, path, threshold)


def load_grounder(path: str | Path, threshold: float = DEFAULT_THRESHOLD,
                  expected_labels: Sequence[tuple[int, str]] | None = None,
                  readers: Mapping[str, tuple[str, Reader]] = READERS) -> Grounder:
    """The grounder a model file holds, of the kind the file records; a missing, foreign, unreadable or
    inconsistent file raises :class:`ModelFileError` naming it. ``expected_labels`` (a corpus's label
    space) refuses a classifier trained for other labels, as :func:`.model_file.load_classifier` does."""
    payload = read_model_file(path)
    grounder = grounder_from_payload(payload, path, threshold, readers)
    if expected_labels is not None and isinstance(grounder, ClassifierGrounder):
        check_labels(grounder.model, expected_labels, payload, path)
    return grounder
