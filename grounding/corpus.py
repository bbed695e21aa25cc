"""Parallel corpora: one command a line in one file, its label on the same line of another.

The two layouts of DESIGN.md are accepted: ``X.en`` beside ``X.ml``, and
``X_src.txt`` beside ``X_tar.txt``. Labels are opaque strings here (a reward
function, an LTL formula in prefix notation, ...): checking that they mean
something is a separate step (:mod:`groundplan.grounding.reward_functions`
for reward functions), so the same loader serves every grounding model.

Real corpora come with blemishes, and those are warned about
(:class:`CorpusWarning`, file and line named) and counted, not fatal: bytes
that are not UTF-8 (decoded with replacement characters), blank labels (the
pair is skipped), CRLF line ends, a byte-order mark, blank lines at the end
of a file. Structural errors stay errors (:class:`CorpusError`): no corpus
files, a file without its partner, line counts that differ.
"""

from __future__ import annotations

import warnings
from collections import Counter
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

# (text suffix, label suffix): "X.en" pairs with "X.ml", "X_src.txt" with "X_tar.txt".
LAYOUTS = ((".en", ".ml"), ("_src.txt", "_tar.txt"))


class CorpusError(ValueError):
    """A corpus that cannot be read; the message names the file (and line, where there is one)."""


# Kinds of blemish, as counted in a summary.
UNDECODABLE, BLANK_LABEL, CRLF, BOM, TRAILING_BLANK = (
    "undecodable bytes replaced", "blank labels skipped", "CRLF files", "byte-order marks", "trailing blank lines")


class CorpusWarning(UserWarning):
    """A blemish in a corpus file that loading works around; ``kind`` is one of the kinds above."""

    def __init__(self, message: str, kind: str):
        super().__init__(message)
        self.kind = kind


def _blemish(message: str, kind: str) -> None:
    warnings.warn(CorpusWarning(message, kind), stacklevel=3)


@contextmanager
def corpus_warnings() -> Iterator[list[CorpusWarning]]:
    """Collect every :class:`CorpusWarning` raised inside the block (instead of printing them)."""
    found: list[CorpusWarning] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CorpusWarning)
        yield found
        found.extend(w.message for w in caught if isinstance(w.message, CorpusWarning))
    for w in caught:
        if not isinstance(w.message, CorpusWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)


def blemish_counts(found: list[CorpusWarning]) -> Counter:
    """How many blemishes of each kind."""
    return Counter(w.kind for w in found)


@dataclass(frozen=True)
class Example:
    """One command and its label, with where they came from.

    ``group`` is the name both files share (``L0`` for ``L0.en``/``L0.ml``);
    ``line`` is 1-based and the same in both files.
    """

    text: str
    label: str
    group: str
    source: Path
    line: int

    @property
    def where(self) -> str:
        return f"{self.source}:{self.line}"


@dataclass(frozen=True)
class ParallelFiles:
    """The two files of one group: commands and labels."""

    group: str
    text_path: Path
    label_path: Path


def find_parallel_files(path: str | Path) -> list[ParallelFiles]:
    """The file pairs at ``path``: a directory (every pair in it, sorted by group),
    a prefix (``data/L0`` for ``data/L0.en``), or either file of one pair."""
    path = Path(path)
    if path.is_dir():
        pairs = []
        for text_suffix, label_suffix in LAYOUTS:
            for text_path in sorted(path.glob(f"*{text_suffix}")):
                group = text_path.name[: -len(text_suffix)]
                label_path = text_path.with_name(group + label_suffix)
                if not label_path.is_file():
                    raise CorpusError(f"{text_path} has no label file beside it: expected {label_path.name}")
                pairs.append(ParallelFiles(group, text_path, label_path))
        for text_suffix, label_suffix in LAYOUTS:
            for label_path in sorted(path.glob(f"*{label_suffix}")):
                group = label_path.name[: -len(label_suffix)]
                if not label_path.with_name(group + text_suffix).is_file():
                    raise CorpusError(f"{label_path} has no command file beside it: expected {group + text_suffix}")
        if not pairs:
            patterns = ", ".join(f"X{t} + X{l}" for t, l in LAYOUTS)
            raise CorpusError(f"{path} holds no parallel corpus files ({patterns})")
        return sorted(pairs, key=lambda p: p.group)
    for text_suffix, label_suffix in LAYOUTS:
        for suffix in (text_suffix, label_suffix):
            if path.name.endswith(suffix):
                stem = path.name[: -len(suffix)]
                return [_pair(path.parent, stem, text_suffix, label_suffix)]
    for text_suffix, label_suffix in LAYOUTS:
        if path.with_name(path.name + text_suffix).is_file():
            return [_pair(path.parent, path.name, text_suffix, label_suffix)]
    raise CorpusError(f"{path} is neither a corpus directory nor a prefix of X.en/X.ml or X_src.txt/X_tar.txt files")


def _pair(folder: Path, group: str, text_suffix: str, label_suffix: str) -> ParallelFiles:
    text_path, label_path = folder / (group + text_suffix), folder / (group + label_suffix)
    for p in (text_path, label_path):
        if not p.is_file():
            raise CorpusError(f"corpus file {p} does not exist")
    return ParallelFiles(group, text_path, label_path)


def read_lines(path: Path) -> list[str]:
    """The lines of a UTF-8 text file without their line ends (``\n`` or ``\r\n``).

    A line with bytes that are not UTF-8 is decoded with replacement
    characters and warned about with its line; so are CRLF line ends (once
    per file) and a byte-order mark.
    """
    try:
        data = path.read_bytes()
    except OSError as err:
        raise CorpusError(f"cannot read {path}: {err.strerror}") from None
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
        _blemish(f"{path}: starts with a UTF-8 byte-order mark (ignored)", BOM)
    lines = data.split(b"\n")
    if lines and lines[-1] == b"":
        lines.pop()
    if any(raw.endswith(b"\r") for raw in lines):
        _blemish(f"{path}: CRLF line ends (read as LF)", CRLF)
    out = []
    for number, raw in enumerate(lines, start=1):
        raw = raw[:-1] if raw.endswith(b"\r") else raw
        try:
            out.append(raw.decode("utf-8"))
        except UnicodeDecodeError as err:
            out.append(raw.decode("utf-8", errors="replace"))
            _blemish(f"{path}:{number}: not UTF-8 ({err.reason} at byte {err.start}); decoded with replacement "
                     f"characters: {out[-1]!r}", UNDECODABLE)
    return out


def _content_length(lines: list[str]) -> int:
    """The number of lines up to the last one that is not blank."""
    end = len(lines)
    while end and not lines[end - 1].strip():
        end -= 1
    return end


def load_pair(files: ParallelFiles) -> list[Example]:
    """The examples of one file pair; unequal line counts are an error naming both files and where the
    shorter ends (unless only blank lines at the end differ), a blank label skips its pair with a
    warning naming file and line."""
    texts, labels = read_lines(files.text_path), read_lines(files.label_path)
    if len(texts) != len(labels) and _content_length(texts) == _content_length(labels):
        end = _content_length(texts)
        for path, lines in ((files.text_path, texts), (files.label_path, labels)):
            if len(lines) > end:
                _blemish(f"{path}: {len(lines) - end} blank line(s) at the end (ignored)", TRAILING_BLANK)
        texts, labels = texts[:end], labels[:end]
    if len(texts) != len(labels):
        shorter = files.text_path if len(texts) < len(labels) else files.label_path
        raise CorpusError(f"{files.text_path} has {len(texts)} lines but {files.label_path} has {len(labels)}: "
                          f"{shorter} ends first, after line {min(len(texts), len(labels))}")
    examples = []
    for number, (text, label) in enumerate(zip(texts, labels), start=1):
        label = " ".join(label.split())
        if not label:
            _blemish(f"{files.label_path}:{number}: blank label, command {' '.join(text.split())!r} skipped",
                     BLANK_LABEL)
            continue
        examples.append(Example(" ".join(text.split()), label, files.group, files.label_path, number))
    return examples


def load_parallel(path: str | Path) -> list[Example]:
    """Every example at ``path`` (see :func:`find_parallel_files`), groups in name order, lines in file order.

    Whitespace inside a line is normalised to single spaces; an empty command
    is kept (it is a command a user could give), a blank label skips its pair.
    """
    examples: list[Example] = []
    for files in find_parallel_files(path):
        examples.extend(load_pair(files))
    return examples
