"""Servers the project starts are private by default: another machine cannot reach them.

The probe connects to this machine's non-loopback address (the one another
host on the network would use). A server opened to every interface on
purpose is reachable that way, which shows the probe can see an exposed one.
The probe's fixtures live in ``tests/conftest.py``; the Ray head's test is
in ``tests/test_sweep.py``.
"""

from __future__ import annotations

import inspect

from groundplan.systems.meshcat_server import DEFAULT_HOST, start_meshcat


def test_meshcat_listens_on_loopback_only(external_address, can_connect):
    meshcat = start_meshcat()
    assert can_connect("127.0.0.1", meshcat.port())
    assert not can_connect(external_address, meshcat.port()), f"Meshcat answered on {external_address}:{meshcat.port()}"


def test_meshcat_opened_on_purpose_is_reachable(external_address, can_connect):
    meshcat = start_meshcat("*")
    assert can_connect(external_address, meshcat.port())


def test_demo_defaults_to_the_private_host():
    from groundplan.commands.demo import demo

    option = inspect.signature(demo).parameters["meshcat_host"].default
    assert option.default == DEFAULT_HOST
