"""A referring-expression tagger for lifted translation: BIO tags over words, then each span's value.

The first step of Lang2LTL (Liu et al., CoRL 2023) finds the referring
expressions of a command. Here two multinomial logistic regressions do it,
trained on the spans the LTL generator records (:mod:`.ltl_spans`):

- the tagger labels every word ``O``, ``B-kind`` or ``I-kind`` (kinds of
  :data:`.ltl_spans.SPAN_KINDS`) from sparse features (the word, its
  prefixes, suffixes and letter trigrams, the words around it) and,
  with ``word_vectors``, the frozen all-MiniLM-L6-v2 vector of the word on
  its own (:class:`.embeddings.SentenceEncoder`) and its cosine to each
  colour's prototype (the mean vector of the words only ever inside spans of
  that colour in training); the most probable tag
  sequence that obeys BIO (no ``I-x`` after anything but ``B-x``/``I-x``) is
  decoded with Viterbi, as a linear-chain tagger would;
- the value classifier gives every word inside a colour span a distribution
  over the colours from the word's letters (and vector), and a span takes the
  colour of largest summed log-probability, so a misspelt or unseen colour
  word ("rde", "crimson") is read by its letters or its vector, never by a
  list of synonyms. A kind with a single value (``object``: the chair) takes it.

Generated commands are regular, so training adds variants of them that crowd
language has and the generator lacks (:func:`augmented`): articles dropped,
colour words misspelt, and colour words swapped for other words, so that a
span needs a colour ("the next room" is none).

Weights are plain arrays (:meth:`SpanTagger.to_payload`: lists and tensors
for a grounding model file, no pickle); scikit-learn only fits them.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Iterable, Mapping, Sequence

import numpy as np
import torch

from .embeddings import SentenceEncoder
from .lifting import COLOUR_KINDS
from .ltl_spans import Span
from .vocabulary import TOKEN

OUTSIDE = "O"
SpanRow = tuple[str, tuple[Span, ...]]
"""A command and its referring expressions."""


@dataclass(frozen=True)
class TaggerConfig:
    """``word_vectors``: add each word's frozen MiniLM vector; ``c``: inverse L2 strength; ``min_count``: a
    sparse feature is kept if seen this often."""

    word_vectors: bool = True
    c: float = 4.0
    min_count: int = 2
    max_iter: int = 300
    augment: float = 0.5

    def to_dict(self) -> dict:
        return {"word_vectors": self.word_vectors, "c": self.c, "min_count": self.min_count, "max_iter": self.max_iter,
                "augment": self.augment}


def words_of(text: str) -> list[tuple[int, int, str]]:
    """(start, end, word) of each word as :func:`.vocabulary.tokenize` splits ``text``."""
    return [(m.start(), m.end(), m.group()) for m in TOKEN.finditer(text.lower())]


def bio_tags(text: str, spans: Sequence[Span]) -> list[str]:
    """The gold tag of each word: the kind of the span it overlaps (``B-`` on the span's first word), else ``O``."""
    tags, previous = [], None
    for start, end, _ in words_of(text):
        index = next((k for k, s in enumerate(spans) if s.start < end and start < s.end), None)
        tags.append(OUTSIDE if index is None else ("I-" if index == previous else "B-") + spans[index].kind)
        previous = index
    return tags


def _token_features(words: Sequence[str], i: int) -> list[str]:
    w = words[i]
    marked = f"^{w}$"
    out = [f"w={w}", f"p2={w[:2]}", f"p3={w[:3]}", f"s2={w[-2:]}", f"s3={w[-3:]}", "digit" if w.isdigit() else "alpha"]
    out += [f"c3={marked[j:j + 3]}" for j in range(len(marked) - 2)]
    for offset in (-2, -1, 1, 2):
        j = i + offset
        out.append(f"w{offset:+d}={words[j] if 0 <= j < len(words) else '<edge>'}")
    out.append(f"w-1w+1={words[i - 1] if i else '<edge>'}|{words[i + 1] if i + 1 < len(words) else '<edge>'}")
    return out


def _letter_features(word: str) -> list[str]:
    marked = f"^{word}$"
    return [f"w={word}"] + [f"c{n}={marked[j:j + n]}" for n in (2, 3) for j in range(len(marked) - n + 1)]


@dataclass
class _Linear:
    """Multinomial logistic regression over named sparse features and an optional dense block."""

    labels: tuple[str, ...]
    features: dict[str, int]
    sparse: np.ndarray  # labels x features
    dense: np.ndarray  # labels x dense dimension (0 columns without vectors)
    bias: np.ndarray

    @classmethod
    def fit(cls, rows: Sequence[list[str]], vectors: np.ndarray, targets: Sequence[str], config: TaggerConfig,
            seed: int) -> "_Linear":
        from scipy.sparse import csr_matrix, hstack
        from sklearn.linear_model import LogisticRegression

        counts = Counter(f for row in rows for f in set(row))
        features = {f: i for i, f in enumerate(sorted(f for f, n in counts.items() if n >= config.min_count))}
        indptr, indices = [0], []
        for row in rows:
            indices += sorted({features[f] for f in row if f in features})
            indptr.append(len(indices))
        x = csr_matrix((np.ones(len(indices)), indices, indptr), shape=(len(rows), len(features)))
        if vectors.shape[1]:
            x = hstack([x, csr_matrix(vectors)], format="csr")
        labels = tuple(sorted(set(targets)))
        if len(labels) == 1:
            return cls(labels, features, np.zeros((1, len(features))), np.zeros((1, vectors.shape[1])), np.zeros(1))
        model = LogisticRegression(C=config.c, max_iter=config.max_iter, random_state=seed)
        model.fit(x, [labels.index(t) for t in targets])
        coef = model.coef_ if len(labels) > 2 else np.vstack([-model.coef_[0] / 2, model.coef_[0] / 2])
        bias = model.intercept_ if len(labels) > 2 else np.array([-model.intercept_[0] / 2, model.intercept_[0] / 2])
        return cls(labels, features, coef[:, :len(features)], coef[:, len(features):], bias)

    def log_probabilities(self, rows: Sequence[list[str]], vectors: np.ndarray) -> np.ndarray:
        scores = np.tile(self.bias, (len(rows), 1))
        for r, row in enumerate(rows):
            active = [self.features[f] for f in set(row) if f in self.features]
            if active:
                scores[r] += self.sparse[:, active].sum(axis=1)
        if self.dense.shape[1]:
            scores += vectors @ self.dense.T
        scores -= scores.max(axis=1, keepdims=True)
        return scores - np.log(np.exp(scores).sum(axis=1, keepdims=True))

    def to_payload(self) -> dict:
        return {"labels": list(self.labels), "features": sorted(self.features, key=self.features.get),
                "sparse": torch.from_numpy(self.sparse.astype(np.float32)),
                "dense": torch.from_numpy(self.dense.astype(np.float32)),
                "bias": torch.from_numpy(self.bias.astype(np.float32))}

    @classmethod
    def from_payload(cls, data: Mapping) -> "_Linear":
        return cls(tuple(data["labels"]), {f: i for i, f in enumerate(data["features"])},
                   data["sparse"].numpy().astype(np.float64), data["dense"].numpy().astype(np.float64),
                   data["bias"].numpy().astype(np.float64))


@dataclass
class SpanTagger:
    """Finds referring expressions (:class:`.ltl_spans.Span`) in commands; see the module docstring."""

    tagger: _Linear
    values: _Linear
    kind_values: dict[str, tuple[str, ...]]
    config: TaggerConfig
    prototypes: np.ndarray
    encoder: SentenceEncoder | None = field(default=None, repr=False)

    @classmethod
    def fit(cls, rows: Iterable[SpanRow], config: TaggerConfig = TaggerConfig(), seed: int = 0,
            encoder: SentenceEncoder | None = None) -> "SpanTagger":
        """Train on commands with their spans (every referring expression of each command marked)."""
        rows = list(rows)
        if not rows:
            raise ValueError("no commands to train the tagger on")
        rows += augmented(rows, config.augment, np.random.default_rng(seed))
        encoder = encoder if encoder is not None or not config.word_vectors else SentenceEncoder()
        located = [(text, spans, [w for _, _, w in words_of(text)]) for text, spans in rows]
        prototypes = _prototypes(encoder, rows)
        token_rows, token_vectors, tags, letter_rows, letter_vectors, colours = [], [], [], [], [], []
        kind_values: dict[str, dict[str, None]] = {}
        for text, spans, words in located:
            vectors = _dense(encoder, prototypes, words)
            token_rows += [_token_features(words, i) for i in range(len(words))]
            tags += bio_tags(text, spans)
            token_vectors.append(vectors)
            for span in spans:
                kind_values.setdefault(span.kind, {}).setdefault(span.value, None)
                if span.kind not in COLOUR_KINDS:
                    continue
                for i, (start, end, word) in enumerate(words_of(text)):
                    if span.start < end and start < span.end:
                        letter_rows.append(_letter_features(word))
                        letter_vectors.append(vectors[i])
                        colours.append(span.value)
        if not colours:
            raise ValueError("the training spans name no colour (kinds room or colour)")
        return cls(_Linear.fit(token_rows, np.concatenate(token_vectors), tags, config, seed),
                   _Linear.fit(letter_rows, np.stack(letter_vectors), colours, config, seed),
                   {k: tuple(v) for k, v in kind_values.items()}, config, prototypes, encoder)

    def __getstate__(self) -> dict:
        """Pickled for a sweep's worker processes without the loaded encoder (each loads its own)."""
        return {**self.__dict__, "encoder": None}

    def _encoder(self) -> SentenceEncoder | None:
        if self.config.word_vectors and self.encoder is None:
            self.encoder = SentenceEncoder()
        return self.encoder if self.config.word_vectors else None

    def spans(self, text: str) -> tuple[Span, ...]:
        """The referring expressions of ``text``, with kind and value."""
        located = words_of(text)
        if not located:
            return ()
        words = [w for _, _, w in located]
        vectors = _dense(self._encoder(), self.prototypes, words)
        tags = _viterbi(self.tagger.log_probabilities([_token_features(words, i) for i in range(len(words))],
                                                      vectors), self.tagger.labels)
        found, i = [], 0
        while i < len(tags):
            if tags[i] == OUTSIDE:
                i += 1
                continue
            kind, j = tags[i][2:], i + 1
            while j < len(tags) and tags[j] == f"I-{kind}":
                j += 1
            found.append(Span(located[i][0], located[j - 1][1], kind, self._value(kind, words[i:j], vectors[i:j])))
            i = j
        return tuple(found)

    def _value(self, kind: str, words: Sequence[str], vectors: np.ndarray) -> str:
        choices = self.kind_values.get(kind, ())
        if kind not in COLOUR_KINDS or len(choices) == 1:
            return choices[0] if choices else kind
        scores = self.values.log_probabilities([_letter_features(w) for w in words], vectors).sum(axis=0)
        allowed = [i for i, label in enumerate(self.values.labels) if label in choices] or range(len(scores))
        return self.values.labels[max(allowed, key=lambda i: scores[i])]

    def to_payload(self) -> dict:
        return {"config": self.config.to_dict(), "tagger": self.tagger.to_payload(), "values": self.values.to_payload(),
                "kind_values": {k: list(v) for k, v in self.kind_values.items()},
                "prototypes": torch.from_numpy(self.prototypes.astype(np.float32))}

    @classmethod
    def from_payload(cls, data: Mapping) -> "SpanTagger":
        return cls(_Linear.from_payload(data["tagger"]), _Linear.from_payload(data["values"]),
                   {str(k): tuple(v) for k, v in data["kind_values"].items()}, TaggerConfig(**data["config"]),
                   data["prototypes"].numpy().astype(np.float64))


_ARTICLES = frozenset({"the", "a", "an"})


def augmented(rows: Sequence[SpanRow], share: float, rng: np.random.Generator) -> list[SpanRow]:
    """Variants of ``share`` of the rows that generated language lacks: each span's leading article dropped
    ("red room"), half its colour words (words only ever inside spans of one value) misspelt by one letter
    ("rde", "bleu"), and one colour span with its colour words swapped for a word from outside any span, so it
    is no referring expression ("the next room")."""
    values_of = _value_words(rows)
    outside: dict[str, None] = {}
    for text, spans in rows:
        for (_, _, word), tag in zip(words_of(text), bio_tags(text, spans)):
            if tag == OUTSIDE and word not in values_of:
                outside.setdefault(word, None)
    fillers = list(outside)
    out = []
    for text, spans in rows:
        if rng.random() >= share or not spans or not fillers:
            continue
        words = [(w, next((k for k, s in enumerate(spans) if s.start < e and b < s.end), None))
                 for b, e, w in words_of(text)]
        coloured = [k for k, s in enumerate(spans) if s.kind in COLOUR_KINDS]
        hidden = coloured[int(rng.integers(len(coloured)))] if coloured and rng.random() < 0.5 else None
        kept, seen = [], set()
        for word, k in words:
            first = k is not None and k not in seen
            seen.add(k)
            if k == hidden:
                if len(values_of.get(word, ())) == 1:
                    word = fillers[int(rng.integers(len(fillers)))]
                k = None
            elif first and word in _ARTICLES:
                k = None
                if rng.random() < 0.5:
                    continue
            elif k is not None and len(values_of.get(word, ())) == 1 and rng.random() < 0.5:
                word = _misspelt(word, rng)
            kept.append((word, k))
        text = ""
        bounds: dict[int, list[int]] = {}
        for word, k in kept:
            start = len(text) + (1 if text else 0)
            text = f"{text} {word}" if text else word
            if k is not None:
                bounds.setdefault(k, [start, len(text)])[1] = len(text)
        out.append((text, tuple(Span(b, e, spans[k].kind, spans[k].value) for k, (b, e) in sorted(bounds.items()))))
    return out


def _misspelt(word: str, rng: np.random.Generator) -> str:
    """``word`` with one letter edit: two neighbours swapped, one dropped, doubled or replaced."""
    i = int(rng.integers(len(word) - 1))
    edit = int(rng.integers(4))
    if edit == 0:
        return word[:i] + word[i + 1] + word[i] + word[i + 2:]
    if edit == 1:
        return word[:i] + word[i + 1:]
    if edit == 2:
        return word[:i] + word[i] + word[i:]
    return word[:i] + "abcdefghijklmnopqrstuvwxyz"[int(rng.integers(26))] + word[i + 1:]


def _value_words(rows: Sequence[SpanRow]) -> dict[str, Counter]:
    """Every word inside a colour span -> how often it is inside one of each colour."""
    found: dict[str, Counter] = {}
    for text, spans in rows:
        for start, end, word in words_of(text):
            for span in spans:
                if span.kind in COLOUR_KINDS and span.start < end and start < span.end:
                    found.setdefault(word, Counter())[span.value] += 1
    return found


def _prototypes(encoder: SentenceEncoder | None, rows: Sequence[SpanRow]) -> np.ndarray:
    """One unit vector per colour: the count-weighted mean vector of the words only ever inside spans of that
    colour (its names as the training commands say them); no rows without word vectors."""
    if encoder is None:
        return np.zeros((0, 0))
    by_colour: dict[str, Counter] = {}
    for word, counts in _value_words(rows).items():
        if len(counts) == 1:
            (colour, n), = counts.items()
            by_colour.setdefault(colour, Counter())[word] = n
    out = []
    for colour in sorted(by_colour):
        words, weights = zip(*by_colour[colour].items())
        mean = (encoder.encode(list(words)) * np.array(weights, dtype=np.float32)[:, None]).sum(axis=0)
        out.append(mean / np.linalg.norm(mean))
    return np.stack(out).astype(np.float64)


def _dense(encoder: SentenceEncoder | None, prototypes: np.ndarray, words: Sequence[str]) -> np.ndarray:
    """Per word: its MiniLM vector, its cosine to each colour prototype and the largest of those (nothing
    without word vectors)."""
    if encoder is None:
        return np.zeros((len(words), 0))
    vectors = encoder.encode(list(words)).astype(np.float64) if words else np.zeros((0, encoder.dim))
    similar = vectors @ prototypes.T
    return np.hstack([vectors, similar, similar.max(axis=1, keepdims=True) if len(prototypes) else similar])


def _viterbi(log_probabilities: np.ndarray, labels: Sequence[str]) -> list[str]:
    """The most probable tag sequence in which every ``I-x`` follows ``B-x`` or ``I-x``."""
    n, k = log_probabilities.shape
    allowed = np.array([[not b.startswith("I-") or a[2:] == b[2:] and a != OUTSIDE for b in labels] for a in labels])
    start = np.array([not b.startswith("I-") for b in labels])
    score = np.where(start, log_probabilities[0], -np.inf)
    back = np.zeros((n, k), dtype=int)
    for t in range(1, n):
        candidates = np.where(allowed, score[:, None], -np.inf)
        back[t] = candidates.argmax(axis=0)
        score = candidates.max(axis=0) + log_probabilities[t]
    path = [int(score.argmax())]
    for t in range(n - 1, 0, -1):
        path.append(int(back[t, path[-1]]))
    return [labels[i] for i in reversed(path)]
