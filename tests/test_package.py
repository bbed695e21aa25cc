"""Packaging checks: the package imports and its console script is registered."""

from importlib.metadata import entry_points

import groundplan


def test_import_and_version():
    assert isinstance(groundplan.__version__, str)
    assert groundplan.__version__


def test_console_script_registered():
    scripts = entry_points(group="console_scripts")
    names = {ep.name: ep.value for ep in scripts}
    assert names.get("groundplan") == "groundplan.cli:main"
