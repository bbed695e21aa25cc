"""The Meshcat server the CLI starts, private to this machine unless asked otherwise.

Drake's Meshcat serves its page and websocket on the interface given by
``MeshcatParams.host``; the CLI passes :data:`DEFAULT_HOST` (loopback), so
another machine on the network cannot open a live view. ``--meshcat-host
'*'`` (every interface) opens it deliberately. Library code never starts
Meshcat itself (DESIGN.md, conventions 3 and 8); only commands call this.
"""

from __future__ import annotations

from pydrake.geometry import Meshcat, MeshcatParams

DEFAULT_HOST = "127.0.0.1"


def start_meshcat(host: str = DEFAULT_HOST) -> Meshcat:
    """A Meshcat server listening on ``host`` (loopback by default; ``'*'``: every interface)."""
    return Meshcat(MeshcatParams(host=host))
