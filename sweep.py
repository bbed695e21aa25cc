"""One sweep runner for every benchmark and evaluation: independent jobs on local processes or on Ray.

A sweep (the ICAPS 2017 planning benchmark's episodes, the cross-validation
folds of the grounding models, a robot benchmark's seeded episodes) is a list
of independent jobs, each carrying its own seed, and one module-level
function run on each. :func:`run_sweep` yields ``(index, result)`` as jobs
finish, in whatever order they finish; :func:`collect_sweep` gathers them by
index (and what finished before a Ctrl-C), so the same seeds give the same
records on every backend and worker count.

Backends:

- ``"local"``: ``workers == 1`` runs the jobs one after another in this
  process; more run in a pool of spawned processes (each imports the
  function by reference; nothing unpicklable crosses).
- ``"ray"``: Ray tasks, at most ``workers`` in flight, one CPU each. With
  ``address=None`` a private single-machine Ray head is started for the
  sweep and stopped after it: every server of it (GCS, raylet, its object
  manager, the runtime-env agent, each worker's gRPC port) listens on
  127.0.0.1, checked after it starts (:func:`ray_listeners`); a head that
  would listen on another address is stopped and refused
  (:class:`BackendUnavailable`). ``address="HOST:PORT"`` joins a cluster the
  user runs (``ray start --head ...``), which is theirs to expose or not. A
  Ray session this process has already initialised is used as it is.

Ctrl-C (``KeyboardInterrupt``): pool workers ignore SIGINT and leave it to
the parent, which terminates the pool (Ray: cancels the tasks in flight and
stops a private head) and re-raises; the caller keeps the results yielded so
far and writes them as a partial ``--json`` marked ``"interrupted": true``
(exit code 1, as every verb's failed task).
"""

from __future__ import annotations

import ipaddress
import os
import signal
from contextlib import closing
from typing import Any, Callable, Iterator, Sequence

BACKENDS = ("local", "ray")
RAY_INSTALL = "pip install -e '.[ray]'"

# Read by Ray when it is imported: the node's address is then loopback, so a private head binds there.
_RAY_LOOPBACK_ENV = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"


class BackendUnavailable(RuntimeError):
    """The chosen backend cannot run here: Ray is not installed, or its head would not be private."""


def run_sweep(function: Callable[[Any], Any], jobs: Sequence[Any], workers: int = 1, backend: str = "local",
              address: str | None = None) -> Iterator[tuple[int, Any]]:
    """``(index, function(jobs[index]))`` for every job, as each finishes (see the module docstring).

    ``function`` must be a module-level function and the jobs picklable
    when they leave this process (``workers > 1`` or ``backend="ray"``).
    Use it under :func:`contextlib.closing` when the loop body can be
    interrupted too, so that the pool stops at once.
    """
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    if address is not None and backend != "ray":
        raise ValueError("an address names a Ray cluster: it needs backend='ray'")
    if not jobs:
        return iter(())
    if backend == "ray":
        import_ray(private=_on_this_machine(address))  # not installed: refused before any work
        return _on_ray(function, jobs, workers, address)
    if workers == 1:
        return ((i, function(job)) for i, job in enumerate(jobs))
    return _in_pool(function, jobs, workers)


def collect_sweep(function: Callable[[Any], Any], jobs: Sequence[Any], workers: int = 1, backend: str = "local",
                  address: str | None = None,
                  on_result: Callable[[int, Any], None] | None = None) -> tuple[dict[int, Any], bool]:
    """Every finished job's result by index (``on_result(index, result)`` sees each as it finishes), and whether
    Ctrl-C stopped the sweep first: the pool is stopped and the results so far are kept for a partial report."""
    results: dict[int, Any] = {}
    try:
        with closing(run_sweep(function, jobs, workers, backend, address)) as finished:
            for index, result in finished:
                results[index] = result
                if on_result is not None:
                    on_result(index, result)
    except KeyboardInterrupt:
        return results, True
    return results, False


def _call(task: tuple[Callable[[Any], Any], int, Any]) -> tuple[int, Any]:
    function, index, job = task
    return index, function(job)


def _ignore_interrupts() -> None:
    """Pool workers leave Ctrl-C to the parent, which stops the pool and keeps what finished."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _in_pool(function, jobs, workers: int) -> Iterator[tuple[int, Any]]:
    import multiprocessing

    pool = multiprocessing.get_context("spawn").Pool(min(workers, len(jobs)), initializer=_ignore_interrupts)
    try:
        yield from pool.imap_unordered(_call, [(function, i, job) for i, job in enumerate(jobs)])
    except BaseException:  # Ctrl-C, an error in a job, or the caller closing the generator early
        pool.terminate()
        pool.join()
        raise
    pool.close()  # workers end on their own, so the resource tracker sees their semaphores released
    pool.join()


# --------------------------------------------------------------------------- Ray

def import_ray(private: bool):
    """The ``ray`` module, or :class:`BackendUnavailable` naming the install line. ``private``: this process
    starts its own head or joins one on loopback, so Ray is told (before its first import) that this node's
    address is loopback (else it takes the machine's network address, where a private head does not listen)."""
    if private:
        os.environ.setdefault(_RAY_LOOPBACK_ENV, "0")
    try:
        import psutil  # noqa: F401 - checks that a private head listens on loopback only
        import ray
    except ImportError as missing:
        raise BackendUnavailable(f"--backend ray needs {missing.name or 'Ray'}, of an optional extra: "
                                 f"{RAY_INSTALL}") from None
    return ray


def _on_this_machine(address: str | None) -> bool:
    """A private head (``None``) or a cluster whose head is on loopback (``127.0.0.1:6379``, ``localhost:6379``)."""
    if address is None:
        return True
    host = address.rsplit(":", 1)[0].strip("[]")
    try:
        return host == "localhost" or _is_loopback(host)
    except ValueError:
        return False


def check_reachable(address: str) -> None:
    """A clear error at once when nothing listens at ``HOST:PORT`` (Ray itself retries for minutes)."""
    import socket

    host, _, port = address.rpartition(":")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=5.0).close()
    except (OSError, ValueError) as error:
        raise BackendUnavailable(f"no Ray head answers at {address} ({error}); start one with "
                                 "ray start --head (README)") from None


def _is_loopback(host: str) -> bool:
    address = ipaddress.ip_address(host.split("%")[0])
    mapped = getattr(address, "ipv4_mapped", None)
    return (mapped or address).is_loopback


def _listening(process) -> list[tuple[str, int]]:
    import psutil

    try:
        return [(c.laddr.ip, c.laddr.port) for c in process.net_connections(kind="inet")
                if c.status == psutil.CONN_LISTEN]
    except (psutil.NoSuchProcess, psutil.AccessDenied):
        return []


def ray_listeners(before: Sequence[tuple[str, int]] = ()) -> list[tuple[str, str, int]]:
    """``(process name, address, port)`` of every listening socket of this process (less ``before``: what it had
    before Ray started) and of its descendants (the GCS, the raylet, the agents and workers of a head it started)."""
    import psutil

    me = psutil.Process()
    found = [(me.name(), ip, port) for ip, port in _listening(me) if (ip, port) not in set(before)]
    for child in me.children(recursive=True):
        try:
            name = child.name()
        except psutil.NoSuchProcess:
            continue
        found += [(name, ip, port) for ip, port in _listening(child)]
    return found


def start_private_head(workers: int) -> None:
    """A Ray head for this process alone: ``workers`` CPUs, no dashboard, every listener on 127.0.0.1
    (checked; refused and stopped otherwise). Stop it with ``ray.shutdown()``."""
    import logging

    import psutil

    ray = import_ray(private=True)
    before = _listening(psutil.Process())
    try:
        ray.init(address="local", num_cpus=workers, include_dashboard=False, _node_ip_address="127.0.0.1",
                 log_to_driver=False, logging_level=logging.ERROR)
    except (ConnectionError, OSError, ValueError, RuntimeError) as error:
        raise BackendUnavailable(f"the private Ray head did not start: {error}") from None
    exposed = [entry for entry in ray_listeners(before) if not _is_loopback(entry[1])]
    if exposed:
        ray.shutdown()
        shown = ", ".join(f"{name} on {ip}:{port}" for name, ip, port in exposed)
        raise BackendUnavailable(f"the private Ray head would listen beyond this machine ({shown}); it was "
                                 f"stopped. Start a head yourself and pass --address HOST:PORT (README)")


def _on_ray(function, jobs, workers: int, address: str | None) -> Iterator[tuple[int, Any]]:
    import logging

    ray = import_ray(private=_on_this_machine(address))
    owned = not ray.is_initialized()
    if owned:
        if address is None:
            start_private_head(workers)
        else:
            check_reachable(address)
            try:
                ray.init(address=address, log_to_driver=False, logging_level=logging.ERROR)
            except (ConnectionError, ValueError, RuntimeError) as error:
                hint = ("" if os.environ.get("RAY_AUTH_MODE") else "; a head with token authentication (Ray's "
                        "default where ~/.ray/auth_token exists) needs RAY_AUTH_MODE=token here too")
                raise BackendUnavailable(f"could not join the Ray cluster at {address}: {error}{hint}") from None
    pending: dict = {}
    try:
        task = ray.remote(num_cpus=1, max_retries=0)(_call)
        waiting = iter(enumerate(jobs))

        def submit() -> None:
            item = next(waiting, None)
            if item is not None:
                pending[task.remote((function, *item))] = item[0]

        for _ in range(min(workers, len(jobs))):
            submit()
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                del pending[ref]
                submit()
                yield ray.get(ref)
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
        if owned:
            ray.shutdown()
