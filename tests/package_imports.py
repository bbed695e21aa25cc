"""The package's import graph read from its source (no import is run): each module's dotted name and what it imports.

Shared by the packaging checks (:mod:`test_package`: no cycles, no
``pydrake.systems`` in the symbolic core) and the layering check
(:mod:`test_layering`).
"""

import ast
from pathlib import Path

import groundplan

ROOT = Path(groundplan.__file__).resolve().parent
#: Folders under the repository root that are no part of the package's import graph.
NOT_PACKAGE = ("tests", ".venv", "venv", "build", "out")


def _modules(root: Path = ROOT) -> dict[str, Path]:
    """Every module of the package, by dotted name, read from the source tree."""
    modules = {}
    for path in root.rglob("*.py"):
        rel = path.relative_to(root)
        if rel.parts[0] in NOT_PACKAGE or any(part.startswith(".") for part in rel.parts):
            continue
        name = ".".join(("groundplan", *rel.with_suffix("").parts))
        modules[name.removesuffix(".__init__")] = path
    return modules


def _imported(module: str, path: Path) -> set[str]:
    """The absolute names ``module`` imports, anywhere in its body (late imports inside functions too)."""
    base = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            prefix = base[: len(base) - node.level + 1] if node.level else []
            source = ".".join(prefix + ([node.module] if node.module else []))
            names.add(source)
            names.update(f"{source}.{alias.name}" for alias in node.names)
    return names
