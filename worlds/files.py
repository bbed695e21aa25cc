"""Scenario and world files: YAML 1.2 read into typed dataclasses, embedded files addressed by name.

Files are YAML 1.2 (the core schema), as Drake's own loader reads them:
``1.0e9`` and ``1e9`` are numbers, ``yes``/``on`` are text, ``0o17`` is
octal. PyYAML implements YAML 1.1, whose float pattern needs a dot and a
signed exponent; :class:`Yaml12Loader` gives it the 1.2 core schema's
resolvers so the type check (:func:`groundplan.worlds.schema.check_types`)
sees what Drake's ``yaml_load_typed`` then loads. Errors name the file and
the key.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed

from .schema import ScenarioError, check_ranges, check_types

MODELS = Path(__file__).resolve().parent.parent / "models"
WORLDS = MODELS / "worlds"
SCENARIOS = MODELS / "scenarios"

_CORE_SCHEMA = {
    "tag:yaml.org,2002:bool": (r"^(?:true|True|TRUE|false|False|FALSE)$", list("tTfF")),
    "tag:yaml.org,2002:int": (r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", list("-+0123456789")),
    "tag:yaml.org,2002:float": (r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                                r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$", list("-+0123456789.")),
    "tag:yaml.org,2002:null": (r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
}


class Yaml12Loader(yaml.SafeLoader):
    """PyYAML's safe loader with the YAML 1.2 core schema's implicit types (no YAML 1.1 ``yes``, ``1e9`` text)."""


Yaml12Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag not in _CORE_SCHEMA]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()}
for _tag, (_pattern, _first) in _CORE_SCHEMA.items():
    Yaml12Loader.add_implicit_resolver(_tag, re.compile(_pattern), _first)


def _int(loader: Yaml12Loader, node) -> int:
    text = loader.construct_scalar(node)
    return int(text, 0) if text.startswith(("0o", "0x")) else int(text)


def _float(loader: Yaml12Loader, node) -> float:
    text = loader.construct_scalar(node).lower()
    if text.lstrip("+-") == ".inf":
        return -math.inf if text.startswith("-") else math.inf
    return math.nan if text == ".nan" else float(text)


Yaml12Loader.add_constructor("tag:yaml.org,2002:int", _int)
Yaml12Loader.add_constructor("tag:yaml.org,2002:float", _float)


def load_yaml(text: str):
    """``text`` parsed as YAML 1.2 (core schema) into plain Python values."""
    return yaml.load(text, Loader=Yaml12Loader)  # noqa: S506 - a SafeLoader subclass


def read_text(path: Path, what: str) -> str:
    try:
        return path.read_text()
    except OSError as err:
        raise ScenarioError(f"cannot read {what} {path}: {err.strerror}") from None
    except UnicodeDecodeError as err:
        raise ScenarioError(f"cannot read {what} {path}: not UTF-8 text (byte {err.start})") from None


def read_yaml_file(path: Path, what: str) -> tuple[str, object]:
    """The text of ``path`` and its plain YAML values; unreadable files and YAML syntax errors name the file."""
    text = read_text(path, what)
    try:
        return text, load_yaml(text)
    except yaml.YAMLError as err:
        raise ScenarioError(f"cannot read {what} {path}: {err}") from None


def read_yaml(path: Path, schema, what: str, read: tuple[str, object] | None = None):
    """``path`` read into dataclass ``schema`` by Drake's typed YAML loader, its types checked before and its
    ranges after (:mod:`.schema`); errors name the file and the key. ``read``: the file's
    :func:`read_yaml_file`, when the caller has read it already."""
    text, data = read if read is not None else read_yaml_file(path, what)
    try:
        check_types(data, schema)
        loaded = yaml_load_typed(schema=schema, data=text)
        check_ranges(loaded)
    except ScenarioError as err:
        raise ScenarioError(f"{path}: {err}") from None
    except (RuntimeError, ValueError, TypeError) as err:
        raise ScenarioError(f"{path}: {err}") from None
    return loaded


def resolve_embedded(name_or_path: str | Path, folder: Path, what: str) -> Path:
    """A YAML file given by path, or the embedded one of that name in ``folder``."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.exists():
        return path
    embedded = folder / f"{name_or_path}.yaml"
    if not embedded.exists():
        known = ", ".join(sorted(p.stem for p in folder.glob("*.yaml")))
        raise ScenarioError(f"no embedded {what} {str(name_or_path)!r} (known: {known}) and no such file")
    return embedded


def immutable(cls):
    """Scenario values are never mutated after loading: share them instead of copying (Context clones)."""
    cls.__deepcopy__ = lambda self, memo: self
    return cls


def positive(where: str, **values: float) -> None:
    """Refuse any value that is not a finite positive number, naming its key."""
    for key, value in values.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ScenarioError(f"{where}: {key} must be a positive number, got {value!r}")
