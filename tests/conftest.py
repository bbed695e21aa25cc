"""Fixtures shared across the tree: probing whether a server the project starts is reachable from the network.

The test helpers that are modules (:mod:`browser_check`) live beside this file and are importable by name.
"""

from __future__ import annotations

import socket
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))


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


def connects(address: str, port: int) -> bool:
    """Whether a TCP connection to ``address:port`` is accepted."""
    try:
        with socket.create_connection((address, port), timeout=2.0):
            return True
    except OSError:
        return False


@pytest.fixture
def external_address() -> str:
    """This machine's non-loopback address (the one another host would use); the test is skipped without one."""
    address = _external_address()
    if address is None:
        pytest.skip("this machine has no non-loopback IPv4 address")
    return address


@pytest.fixture
def can_connect():
    """:func:`connects`, for tests that probe servers."""
    return connects


@pytest.fixture
def external_address_or_none() -> str | None:
    """:func:`external_address` for tests that check more than the probe (None where there is none)."""
    return _external_address()
