"""Grounding model files: weights with everything needed to use them, read without unpickling code.

A file is a ``torch.save`` of plain data: ``format``, ``format_version``,
``kind`` (what reads it: ``classifier`` here, ``seq2seq-ltl`` in
:mod:`.seq2seq.translator`; :func:`.grounders.load_grounder` dispatches on
it), ``architecture``, the vocabulary, the
label space and its fingerprint, the hyperparameters, the corpus it was
trained on, and the weights as tensors (an ensemble, ``architecture``
``ensemble``, holds its members' payloads in ``members`` instead). It is read with
``torch.load(weights_only=True)``, so an untrusted file cannot run code.
"""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Sequence, Union

import torch

from .classifier_ensemble import ENSEMBLE, MAX_MEMBERS, ClassifierEnsemble
from .classifiers import Hyperparameters, NeuralGrounder
from .finetuned import ARCHITECTURE as FINE_TUNED, FineTunedGrounder, FineTuneSettings
from .ibm2 import IBM2Grounder, IBM2Settings
from .vocabulary import LabelSpace, Vocabulary

FORMAT = "groundplan.grounding-model"
FORMAT_VERSION = 1
CLASSIFIER = "classifier"

Classifier = Union[NeuralGrounder, IBM2Grounder, FineTunedGrounder, ClassifierEnsemble]


class ModelFileError(ValueError):
    """A model file that cannot be used here; the message names the file and why."""


def classifier_payload(model: Classifier, corpus: str) -> dict:
    """The plain-data form of a trained classifier."""
    payload = {
        "format": FORMAT, "format_version": FORMAT_VERSION, "kind": CLASSIFIER,
        "architecture": ENSEMBLE if isinstance(model, ClassifierEnsemble) else model.architecture, "corpus": corpus,
        "vocabulary": list(model.vocabulary.words),
        "labels": [[level, goal] for level, goal in model.labels.labels],
        "label_fingerprint": model.labels.fingerprint(),
    }
    if isinstance(model, ClassifierEnsemble):
        payload["hyperparameters"] = {"members": len(model.members), "member_architecture": model.architecture}
        payload["members"] = [classifier_payload(m, corpus) for m in model.members]
    elif isinstance(model, IBM2Grounder):
        payload["hyperparameters"] = model.settings.to_dict()
        payload["sources"] = list(model.sources)
        payload["weights"] = {"t": torch.from_numpy(model.t), "a": torch.from_numpy(model.a),
                              "prior": torch.from_numpy(model.prior)}
    elif isinstance(model, FineTunedGrounder):
        payload["hyperparameters"] = model.settings.to_dict()
        payload["weights"] = model.weights()
    else:
        payload["hyperparameters"] = model.hp.to_dict()
        payload["weights"] = model.weights()
    return payload


def save_classifier(model: Classifier, path: str | Path, corpus: str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save(classifier_payload(model, corpus), path)
    return path


def read_model_file(path: str | Path) -> dict:
    """The checked plain data of any grounding model file (every kind); dispatch on ``payload["kind"]``."""
    path = Path(path)
    if path.is_dir():
        raise ModelFileError(f"model file {path} is a folder, not a file")
    if not path.is_file():
        raise ModelFileError(f"model file {path} does not exist")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except pickle.UnpicklingError:  # torch's own text here suggests loading the file unsafely
        raise ModelFileError(f"{path} is not a groundplan model file (not a torch file of plain tensors "
                             f"and data)") from None
    except Exception as err:  # torch raises RuntimeError, EOFError, ... for foreign files
        raise ModelFileError(f"{path} is not a groundplan model file ({type(err).__name__}: "
                             f"{str(err).splitlines()[0][:120] if str(err) else 'unreadable'})") from None
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise ModelFileError(f"{path} is not a groundplan grounding model file (no format {FORMAT!r} field)")
    version = payload.get("format_version")
    if version != FORMAT_VERSION:
        raise ModelFileError(f"{path} has model format version {version!r}; this groundplan reads version "
                             f"{FORMAT_VERSION}: retrain it with `groundplan train grounding`")
    _check_fields(payload, path)
    return payload


def _check_fields(payload: dict, path: str | Path) -> None:
    """Refuse a payload (or an ensemble's member) without the fields its architecture reads."""
    parts = "members" if payload.get("architecture") == ENSEMBLE else "weights"
    for key in ("kind", "architecture", "vocabulary", "labels", "hyperparameters", parts):
        if key not in payload:
            raise ModelFileError(f"{path} lacks the field {key!r}")
    if parts == "members":
        members = payload["members"]
        if not isinstance(members, list) or not 1 <= len(members) <= MAX_MEMBERS:
            raise ModelFileError(f"{path}: an ensemble's 'members' must be a list of 1 to {MAX_MEMBERS} models")
        for member in members:
            if not isinstance(member, dict) or member.get("architecture") == ENSEMBLE:
                raise ModelFileError(f"{path}: an ensemble's members must be single models")
            _check_fields(member, path)


def classifier_from_payload(payload: dict, path: str | Path = "<model>") -> Classifier:
    if payload["kind"] != CLASSIFIER:
        raise ModelFileError(f"{path} holds a {payload['kind']!r} model, not a reward-function classifier")
    if payload["architecture"] == ENSEMBLE:
        try:
            return ClassifierEnsemble([classifier_from_payload(m, path) for m in payload["members"]])
        except ValueError as err:
            raise ModelFileError(f"{path}: inconsistent ensemble ({err})") from None
    try:
        vocabulary = Vocabulary(tuple(payload["vocabulary"]))
        labels = LabelSpace(tuple((int(level), str(goal)) for level, goal in payload["labels"]))
        if payload["architecture"] == "ibm2":
            weights = payload["weights"]
            return IBM2Grounder(vocabulary, labels, tuple(payload["sources"]), weights["t"].numpy(),
                                weights["a"].numpy(), weights["prior"].numpy(),
                                IBM2Settings(**payload["hyperparameters"]))
        if payload["architecture"] == FINE_TUNED:
            settings = FineTuneSettings.from_dict(dict(payload["hyperparameters"]))
            return FineTunedGrounder.from_weights(settings, vocabulary, labels, payload["weights"])
        hp = Hyperparameters.from_dict(dict(payload["hyperparameters"]))
        return NeuralGrounder.from_weights(hp, vocabulary, labels, payload["weights"])
    except (KeyError, TypeError, ValueError, RuntimeError) as err:
        raise ModelFileError(f"{path}: inconsistent model file ({type(err).__name__}: {err})") from None


def check_labels(model: Classifier, expected_labels: Sequence[tuple[int, str]], payload: dict,
                 path: str | Path = "<model>") -> None:
    """Refuse a classifier whose label space is not ``expected_labels`` (a corpus's), naming the difference."""
    if set(model.labels.labels) != set(expected_labels):
        raise ModelFileError(f"{path} was trained on corpus {payload.get('corpus', '?')!r} whose labels differ from "
                             f"this corpus's: {model.labels.describe_difference(list(expected_labels))}")


def load_classifier(path: str | Path, expected_labels: Sequence[tuple[int, str]] | None = None) -> Classifier:
    """A classifier from its file; with ``expected_labels`` (a corpus's label space), refuse one trained for another."""
    payload = read_model_file(path)
    model = classifier_from_payload(payload, path)
    if expected_labels is not None:
        check_labels(model, expected_labels, payload, path)
    return model
