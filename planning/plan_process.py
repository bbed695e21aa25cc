"""A planner process: runs pure plan functions sent by its parent over a pipe (``python -m`` this module).

The parent (:class:`PlanProcess`) writes length-prefixed pickles of
``(job id, function, args, kwargs)`` to the child's stdin from a writer
thread (a request with an occupancy map is megabytes, and a pipe blocks
until the child reads it: the control loop that submits it must not wait
for that); the child answers
``(job id, ok, result or exception)`` on stdout, one job at a time, in order.
Functions travel by reference (module and name), so the child imports only
what the jobs need, never the parent's ``__main__`` (unlike multiprocessing's
``spawn``, which re-runs an unguarded user script). Both ends are this
package; nothing from outside is unpickled.
"""

from __future__ import annotations

import os
import pickle
import queue
import signal
import struct
import subprocess
import sys
import threading
from concurrent.futures import Future
from typing import Any, BinaryIO, Callable

_HEADER = struct.Struct("!Q")


def _send(stream: BinaryIO, message: Any) -> None:
    data = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(_HEADER.pack(len(data)) + data)
    stream.flush()


def _receive(stream: BinaryIO) -> Any:
    header = stream.read(_HEADER.size)
    if len(header) < _HEADER.size:
        raise EOFError("the other end closed the pipe")
    (size,) = _HEADER.unpack(header)
    return pickle.loads(stream.read(size))


class PlanProcess:
    """The child process and the futures of the jobs it has not answered yet."""

    def __init__(self) -> None:
        self._child = subprocess.Popen([sys.executable, "-m", __name__], stdin=subprocess.PIPE,
                                       stdout=subprocess.PIPE)
        self._futures: dict[int, Future] = {}
        self._lock = threading.Lock()
        self._next = 0
        self._outbox: queue.SimpleQueue = queue.SimpleQueue()
        threading.Thread(target=self._read, name="groundplan-plan-results", daemon=True).start()
        threading.Thread(target=self._write, name="groundplan-plan-requests", daemon=True).start()

    def submit(self, fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Future:
        future: Future = Future()
        with self._lock:
            job, self._next = self._next, self._next + 1
            self._futures[job] = future
        self._outbox.put((job, fn, args, kwargs))
        return future

    def _write(self) -> None:
        """Send the requests in submission order (pickled and written here, off the submitting thread); a
        request that cannot be pickled fails its future."""
        while True:
            message = self._outbox.get()
            try:
                _send(self._child.stdin, message)
            except (OSError, ValueError):
                return  # the child is gone: _read fails the futures
            except Exception as err:
                with self._lock:
                    future = self._futures.pop(message[0], None)
                if future is not None:
                    future.set_exception(err)

    def _read(self) -> None:
        try:
            while True:
                job, ok, value = _receive(self._child.stdout)
                with self._lock:
                    future = self._futures.pop(job)
                if ok:
                    future.set_result(value)
                else:
                    future.set_exception(value)
        except (EOFError, OSError):
            with self._lock:
                for future in self._futures.values():
                    future.set_exception(RuntimeError("the planner process ended"))
                self._futures.clear()


def _serve() -> None:
    # Ctrl-C is the parent's to handle (it ends a benchmark cleanly); this process ends when its stdin closes.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # Keep the pipe to the parent private and send anything a library prints (OMPL's log) to stderr.
    stdin, stdout = sys.stdin.buffer, os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    while True:
        try:
            job, fn, args, kwargs = _receive(stdin)
        except EOFError:
            return
        try:
            reply = (job, True, fn(*args, **kwargs))
        except Exception as err:  # the parent re-raises it where the plan is used
            reply = (job, False, err)
        _send(stdout, reply)


if __name__ == "__main__":
    _serve()
