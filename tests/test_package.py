"""Packaging checks: the package imports, its console script is registered, and the design's import rules hold.

The rules (DESIGN.md, "Layout"): ``planning/``, ``grounding/`` and
``symbols/`` never import ``pydrake.systems``, checked both in the source
and by importing every module; and no two modules import each other. The
import graph is read from the source here, so the test needs nothing
outside the repository.
"""

import json
import subprocess
import sys
from importlib.metadata import entry_points
from pathlib import Path

import groundplan
from package_imports import ROOT, _imported, _modules


def test_import_and_version():
    assert isinstance(groundplan.__version__, str)
    assert groundplan.__version__


def test_console_script_registered():
    scripts = entry_points(group="console_scripts")
    names = {ep.name: ep.value for ep in scripts}
    assert names.get("groundplan") == "groundplan.cli:main"


# --------------------------------------------------------------------------- the design's import rules

#: The symbolic core: never imports ``pydrake.systems`` (DESIGN.md, "Layout"), so it tests fast and runs without a simulator.
SYMBOLIC = ("planning", "grounding", "symbols")


def test_symbolic_core_never_imports_pydrake_systems_in_its_source():
    offenders = []
    for module, path in _modules().items():
        if module.partition(".")[2].partition(".")[0] not in SYMBOLIC:
            continue
        for name in _imported(module, path):
            if name == "pydrake.systems" or name.startswith("pydrake.systems."):
                offenders.append(f"{path.relative_to(ROOT)} imports {name}")
    assert not offenders, "\n".join(sorted(set(offenders)))


_IMPORT_ALL = """
import importlib, json, pkgutil, sys
first, failed = None, []
for package in sys.argv[1:]:
    root = importlib.import_module(package)
    for info in pkgutil.walk_packages(root.__path__, package + "."):
        try:
            importlib.import_module(info.name)
        except Exception as error:
            failed.append(f"{info.name}: {type(error).__name__}: {error}")
        if first is None and "pydrake.systems" in sys.modules:
            first = info.name
print(json.dumps({"first": first, "failed": failed}))
"""


def test_importing_every_symbolic_module_loads_no_pydrake_systems():
    packages = [f"groundplan.{name}" for name in SYMBOLIC]
    done = subprocess.run([sys.executable, "-c", _IMPORT_ALL, *packages], capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["failed"] == [], "modules that do not import:\n" + "\n".join(report["failed"])
    assert report["first"] is None, f"importing {report['first']} loaded pydrake.systems"


def _cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan, iterative)."""
    index, low, on_stack, stack, found = {}, {}, set(), [], []
    for start in edges:
        if start in index:
            continue
        work = [(start, iter(sorted(edges[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, successors = work[-1]
            for nxt in successors:
                if nxt not in index:
                    index[nxt] = low[nxt] = len(index)
                    stack.append(nxt)
                    on_stack.add(nxt)
                    work.append((nxt, iter(sorted(edges[nxt]))))
                    break
                if nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    component = []
                    while True:
                        member = stack.pop()
                        on_stack.discard(member)
                        component.append(member)
                        if member == node:
                            break
                    if len(component) > 1:
                        found.append(sorted(component))
    return found


def _import_graph(modules: dict[str, Path]) -> dict[str, set[str]]:
    """Module -> the package modules it imports (an import of a package's name counts for the package)."""
    edges = {}
    for module, path in modules.items():
        targets = set()
        for name in _imported(module, path):
            while name and name not in modules:
                name = name.rpartition(".")[0]
            if name and name != module and not module.startswith(name + "."):
                targets.add(name)
        edges[module] = targets
    return edges


def test_cycle_finder_finds_a_cycle():
    edges = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": set()}
    assert _cycles(edges) == [["a", "b", "c"]]


def test_no_import_cycles():
    """No two modules import each other, even through a late import inside a function: a cycle of design."""
    cycles = _cycles(_import_graph(_modules()))
    assert not cycles, "import cycles:\n" + "\n".join(" <-> ".join(c) for c in cycles)


def test_import_scanner_sees_late_relative_and_from_imports(tmp_path):
    source = tmp_path / "module.py"
    source.write_text("import numpy\n"
                      "from .. import mdp\n"
                      "def late():\n"
                      "    from pydrake.systems.framework import LeafSystem\n"
                      "    import pydrake.systems.analysis\n")
    names = _imported("groundplan.planning.domains.module", source)
    assert {"numpy", "groundplan.planning.mdp", "pydrake.systems.framework", "pydrake.systems.analysis"} <= names
