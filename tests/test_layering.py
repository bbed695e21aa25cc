"""The layering of DESIGN.md ("Layout") held by a test, so it cannot drift back: which subpackage may import which.

Each top-level folder of the package is a layer; a module may import its own
layer, the layers listed for it in :data:`MAY_IMPORT`, and the root's small
utilities (:data:`UTILITIES`). The graph is read from the source, late
imports inside functions and ``TYPE_CHECKING`` blocks included, so a lazy
import cannot dodge a rule.
"""

from package_imports import _imported, _modules

UTILITIES = {"cache", "provenance", "sweep", "datasets", "models"}
"""Root modules any layer may use: the cache folder, provenance, the sweep runner, shipped data and models."""
LAYERS = ("planning", "grounding", "symbols", "worlds", "robots", "systems", "bench", "commands")
MAY_IMPORT = {
    "planning": set(),
    "grounding": {"planning"},
    "symbols": {"planning", "grounding"},
    "worlds": {"planning"},
    "robots": {"planning", "worlds"},
    "systems": {"planning", "grounding", "symbols", "worlds", "robots"},
    "bench": {"planning", "grounding", "symbols", "worlds", "robots", "systems", "console"},
    "commands": {"planning", "grounding", "symbols", "worlds", "robots", "systems", "bench", "console", "cli"},
}
"""Layer -> the other layers it may import (besides itself and :data:`UTILITIES`)."""


def _layer(module: str) -> str:
    """``groundplan.robots.base`` -> ``robots``; a root module -> its own name."""
    return module.split(".")[1] if module.count(".") else ""


def layering_violations(modules=None) -> list[str]:
    modules = modules if modules is not None else _modules()
    found = []
    for module, path in sorted(modules.items()):
        layer = _layer(module)
        if layer not in MAY_IMPORT:
            continue
        allowed = MAY_IMPORT[layer] | UTILITIES | {layer}
        names = _imported(module, path)
        for name in sorted(names):
            if not name.startswith("groundplan.") or name.rpartition(".")[0] in names:
                continue  # ``from groundplan.x.y import z`` is reported once, as groundplan.x.y
            target = name.split(".")[1]
            if target in LAYERS or target in ("console", "cli"):
                if target not in allowed:
                    found.append(f"{module} imports {name} ({layer}/ may not import {target})")
    return found


def test_every_layer_imports_only_the_layers_below_it():
    violations = layering_violations()
    assert not violations, "layering broken:\n" + "\n".join(violations)


def test_the_check_sees_a_violation_in_a_late_import(tmp_path):
    robots = tmp_path / "robots"
    robots.mkdir()
    (robots / "bad.py").write_text("def late():\n    from ..systems.station import build_station\n")
    (robots / "good.py").write_text("from ..worlds.kinds import load_world\n")
    found = layering_violations({"groundplan.robots.bad": robots / "bad.py", "groundplan.robots.good": robots / "good.py"})
    assert found == ["groundplan.robots.bad imports groundplan.systems.station (robots/ may not import systems)"]


def test_no_module_outside_robots_branches_on_a_robot_name():
    """Robots differ by what their modules declare, never by a name test elsewhere (``robot == "baxter"``)."""
    import re

    from groundplan.robots import ROBOTS

    pattern = re.compile(r"""(==|!=|\bin\b)\s*\(?["'](%s)["']""" % "|".join(ROBOTS))
    offenders = []
    for module, path in _modules().items():
        if _layer(module) == "robots":
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            if pattern.search(line):
                offenders.append(f"{path.name}:{number}: {line.strip()}")
    assert not offenders, "robot-name branches outside robots/:\n" + "\n".join(offenders)
