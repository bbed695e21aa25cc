"""Servers the project starts are private by default: another machine cannot reach them.

The probe connects to this machine's non-loopback address (the one another
host on the network would use). A server opened to every interface on
purpose is reachable that way, which shows the probe can see an exposed one.
"""

from __future__ import annotations

import inspect
import socket

import pytest

from groundplan.systems.meshcat_server import DEFAULT_HOST, start_meshcat


def _external_address() -> str | None:
    """An IPv4 address of this machine that is not loopback, or None where there is none."""
    candidates = set()
    try:
        candidates.update(info[4][0] for info in socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET))
    except OSError:
        pass
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        probe.connect(("192.0.2.1", 9))  # UDP connect sends nothing: it picks the outgoing interface
        candidates.add(probe.getsockname()[0])
    except OSError:
        pass
    finally:
        probe.close()
    external = sorted(a for a in candidates if not a.startswith("127.") and a != "0.0.0.0")
    return external[0] if external else None


def _connects(address: str, port: int) -> bool:
    try:
        with socket.create_connection((address, port), timeout=2.0):
            return True
    except OSError:
        return False


def test_meshcat_listens_on_loopback_only():
    address = _external_address()
    if address is None:
        pytest.skip("this machine has no non-loopback IPv4 address")
    meshcat = start_meshcat()
    assert _connects("127.0.0.1", meshcat.port())
    assert not _connects(address, meshcat.port()), f"Meshcat answered on {address}:{meshcat.port()}"


def test_meshcat_opened_on_purpose_is_reachable():
    address = _external_address()
    if address is None:
        pytest.skip("this machine has no non-loopback IPv4 address")
    meshcat = start_meshcat("*")
    assert _connects(address, meshcat.port())


def test_demo_defaults_to_the_private_host():
    from groundplan.commands.demo import demo

    option = inspect.signature(demo).parameters["meshcat_host"].default
    assert option.default == DEFAULT_HOST
