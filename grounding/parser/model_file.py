"""Semantic-parser model files: the lexicon, the weights and the settings, read without unpickling code.

The same container as every grounding model (:mod:`groundplan.grounding.model_file`: ``format``,
``format_version``, ``kind``, read with ``torch.load(weights_only=True)``), of kind ``ccg-parser``:
``vocabulary`` (the lexicon's words), ``lexicon`` (``[words, constants]`` per lexeme), ``hyperparameters``
(:class:`.model.ParserSettings`), ``weights`` (``names`` and a float64 tensor of ``values``) and the
corpus it was trained on. Loading checks every lexeme's constants against the ontology and the weights'
shape, naming the file and the entry that is wrong.
"""

from __future__ import annotations

from pathlib import Path

import torch

from ..model_file import FORMAT, FORMAT_VERSION, ModelFileError
from .lexicon import SLOT_KINDS, Lexeme, Lexicon
from .model import ParserModel, ParserSettings

KIND = "ccg-parser"
ARCHITECTURE = "weighted-linear-ccg"
_KNOWN = {c for names in SLOT_KINDS.values() for c in names}


def parser_payload(model: ParserModel, corpus: str) -> dict:
    lexemes = model.lexicon.lexemes()
    names = sorted(model.weights)
    return {
        "format": FORMAT, "format_version": FORMAT_VERSION, "kind": KIND, "architecture": ARCHITECTURE,
        "corpus": corpus, "vocabulary": sorted({w for lx in lexemes for w in lx.words}), "labels": [],
        "lexicon": [[list(lx.words), list(lx.constants)] for lx in lexemes],
        "hyperparameters": model.settings.to_dict(),
        "weights": {"names": names, "values": torch.tensor([model.weights[n] for n in names], dtype=torch.float64)},
    }


def save_parser(model: ParserModel, path: str | Path, corpus: str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save(parser_payload(model, corpus), path)
    return path


def parser_from_payload(payload: dict, path: str | Path = "<model>") -> ParserModel:
    """The parser a checked payload (:func:`groundplan.grounding.model_file.read_model_file`) holds."""
    if payload.get("kind") != KIND:
        raise ModelFileError(f"{path} holds a {payload.get('kind')!r} model, not a {KIND}")
    try:
        settings = ParserSettings.from_dict(dict(payload["hyperparameters"]))
        lexemes = []
        for i, (words, consts) in enumerate(payload["lexicon"]):
            unknown = [c for c in consts if c not in _KNOWN]
            if unknown or not words or not all(isinstance(w, str) for w in words):
                raise ValueError(f"lexicon entry {i} ({words!r} := {consts!r}) names no known constant "
                                 f"{unknown}" if unknown else f"lexicon entry {i} has no words")
            lexemes.append(Lexeme(tuple(words), tuple(consts)))
        names, values = payload["weights"]["names"], payload["weights"]["values"]
        if not isinstance(values, torch.Tensor) or values.shape != (len(names),):
            raise ValueError(f"{len(names)} weight names but values of shape "
                             f"{tuple(getattr(values, 'shape', ()))}")
        weights = {str(n): float(v) for n, v in zip(names, values.tolist())}
    except (KeyError, TypeError, ValueError) as err:
        raise ModelFileError(f"{path}: inconsistent parser model file ({type(err).__name__}: {err})") from None
    return ParserModel(Lexicon(lexemes), weights, settings)
