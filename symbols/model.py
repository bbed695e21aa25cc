"""A trained symbol model: skills, symbol classifiers, the scan model and the translator, in one model file.

The file is a grounding model file (:mod:`groundplan.grounding.model_file`:
versioned, plain data and tensors, read with ``torch.load(weights_only=True)``)
of kind ``symbols``: each symbol's one-class SVM as arrays (support vectors,
dual coefficients, intercept, gamma, coef0, centring mean), each skill's mean
twist, the scanner the symbols were learned with, and the translator's
vocabularies and weights. Nothing in it is a pickled object, so an untrusted
file cannot run code. :meth:`SymbolModel.ground` turns an instruction into a
:class:`~groundplan.planning.task_spec.SymbolSequenceSpec` that carries the model.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch

from ..grounding.model_file import FORMAT, FORMAT_VERSION, ModelFileError, read_model_file
from ..grounding.result import DEFAULT_THRESHOLD, Grounding
from ..planning.motion.raycast import ScanModel
from ..planning.task_spec import SymbolSequenceSpec
from .classifiers import Symbol, SymbolConfig
from .segmentation import LearnedSkill
from .translator import SymbolTranslator

KIND = "symbols"


@dataclass(frozen=True)
class SymbolGrounding(Grounding):
    """An instruction's symbol sequence; ``skills`` names the skill that reaches each symbol."""

    skills: tuple[str, ...] = ()

    def rows(self) -> list[tuple[str, str]]:
        return [("command", repr(self.text)), ("symbols", " -> ".join(self.spec.symbols) or "(none)"),
                ("skills", " -> ".join(self.skills)), ("probability", f"{self.probability:.3f}")]


@dataclass
class SymbolModel:
    skills: list[LearnedSkill]
    symbols: list[Symbol]
    config: SymbolConfig
    scanner: ScanModel
    translator: SymbolTranslator
    references: dict[str, tuple[str, ...]] = field(default_factory=dict)
    """Scoring only: per labelled behaviour, the symbol sequence most of its training demonstrations reached."""
    kind = KIND

    def __deepcopy__(self, memo) -> "SymbolModel":
        """A trained model is not changed once made: share it (a symbol-sequence spec carries it, and Drake copies
        the planner's state, spec included, at every update; copying the translator's weights cost a third of a
        Drake run's wall time)."""
        return self

    def symbol(self, symbol_id: str) -> Symbol:
        for s in self.symbols:
            if s.id == symbol_id:
                return s
        raise KeyError(f"no symbol {symbol_id!r} in this model (it has {', '.join(s.id for s in self.symbols)})")

    def describe_skill(self, skill: int) -> str:
        v, omega = self.skills[skill].mean_action[:2]
        return f"skill {skill} (v {v:.2f} m/s, omega {omega:+.2f} rad/s)"

    def ground(self, text: str, world=None, threshold: float = DEFAULT_THRESHOLD) -> SymbolGrounding:
        """The symbol sequence ``text`` names (``world`` is not used: symbols are grounded on the map later)."""
        (sequence, probability), = self.translator.translate_scored([text])
        known = {s.id for s in self.symbols}
        sequence = tuple(s for s in sequence if s in known)
        skills = tuple(self.describe_skill(self.symbol(s).skill) for s in sequence)
        return SymbolGrounding(text, SymbolSequenceSpec(sequence, self), probability if sequence else 0.0,
                               self.translator.known_fraction(text), threshold, skills)

    def to_payload(self, demos: str = "") -> dict:
        arrays = lambda a: torch.from_numpy(np.ascontiguousarray(a, dtype=np.float64))  # noqa: E731
        translator = self.translator.to_payload()
        reader = f"{self.translator.encoder}-{self.translator.model.config.attention}"
        return {
            "format": FORMAT, "format_version": FORMAT_VERSION, "kind": KIND,
            "architecture": f"sticky-hdp-ar-hmm+dbscan+ocsvm-{self.config.kernel}+{reader}",
            "corpus": demos, "vocabulary": translator["vocabulary"], "labels": translator["labels"],
            "hyperparameters": {"symbols": asdict(self.config), "scanner": asdict(self.scanner),
                                "model": translator["model"], "training": translator["training"],
                                "max_target_length": translator["max_target_length"],
                                "encoder": translator["encoder"]},
            "weights": translator["weights"],
            "references": {b: list(seq) for b, seq in self.references.items()},
            "skills": [{"id": s.id, "count": s.count, "mean_action": list(s.mean_action),
                        "mean_duration_s": s.mean_duration_s, "max_duration_s": s.max_duration_s} for s in self.skills],
            "symbols": [{"id": s.id, "skill": s.skill, "kernel": s.kernel, "gamma": s.gamma, "coef0": s.coef0,
                         "intercept": s.intercept, "mean": arrays(s.mean), "support_vectors": arrays(s.support_vectors),
                         "dual_coef": arrays(s.dual_coef), "members": arrays(s.members)} for s in self.symbols],
        }

    @classmethod
    def from_payload(cls, payload: dict, path: str | Path = "<model>") -> "SymbolModel":
        if payload.get("kind") != KIND:
            raise ModelFileError(f"{path} holds a {payload.get('kind')!r} model, not a {KIND} model")
        try:
            hp = payload["hyperparameters"]
            skills = [LearnedSkill(int(s["id"]), int(s["count"]), tuple(float(v) for v in s["mean_action"]),
                            float(s["mean_duration_s"]), float(s["max_duration_s"])) for s in payload["skills"]]
            symbols = [Symbol(str(s["id"]), int(s["skill"]), str(s["kernel"]), float(s["gamma"]), float(s["coef0"]),
                              s["mean"].numpy(), s["support_vectors"].numpy(), s["dual_coef"].numpy(),
                              float(s["intercept"]), s["members"].numpy()) for s in payload["symbols"]]
            translator = SymbolTranslator.from_payload({
                "vocabulary": payload["vocabulary"], "labels": payload["labels"], "model": hp["model"],
                "training": hp["training"], "max_target_length": hp["max_target_length"],
                "encoder": hp.get("encoder", "gru"), "weights": payload["weights"]})
            references = {str(b): tuple(str(x) for x in seq) for b, seq in payload.get("references", {}).items()}
            return cls(skills, symbols, SymbolConfig(**hp["symbols"]), ScanModel(**hp["scanner"]), translator, references)
        except (KeyError, TypeError, ValueError, RuntimeError, AttributeError) as err:
            raise ModelFileError(f"{path}: inconsistent {KIND} model file ({type(err).__name__}: {err})") from None


def save_symbol_model(model: SymbolModel, path: str | Path, demos: str = "") -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save(model.to_payload(demos), path)
    return path


def load_symbol_model(path: str | Path) -> SymbolModel:
    return SymbolModel.from_payload(read_model_file(path), path)
