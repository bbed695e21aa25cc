"""The sweep runner (groundplan.sweep): every job once, placed by index, the same records on every backend;
the Ray backend's private head (every listener on loopback, refused from the network) and its absence."""

from __future__ import annotations

import ipaddress
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.sweep import BackendUnavailable, run_sweep

runner = CliRunner()
ENV = {"COLUMNS": "200", "NO_COLOR": "1"}


def test_every_job_once_by_index_in_this_process_and_in_a_pool():
    jobs = [5, 0, 7, 3, 12, 1]
    expected = {i: math.factorial(j) for i, j in enumerate(jobs)}
    serial = list(run_sweep(math.factorial, jobs))
    pooled = list(run_sweep(math.factorial, jobs, workers=2))
    assert dict(serial) == dict(pooled) == expected
    assert sorted(i for i, _ in pooled) == list(range(len(jobs)))  # each index exactly once


def test_bad_arguments_are_refused_before_any_work():
    for kwargs, match in (({"backend": "slurm"}, "unknown backend"), ({"workers": 0}, "at least 1"),
                          ({"address": "10.0.0.5:6379"}, "needs backend='ray'")):
        with pytest.raises(ValueError, match=match):
            run_sweep(math.factorial, [1], **kwargs)


def test_without_ray_the_ray_backend_names_the_install_line(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray fails as where it is not installed
    with pytest.raises(BackendUnavailable, match=r"pip install -e '\.\[ray\]'"):
        run_sweep(math.factorial, [1], backend="ray")
    result = runner.invoke(app, ["bench", "planning", "-d", "taxi", "--backend", "ray"], env=ENV)
    assert result.exit_code == 2 and "pip install -e '.[ray]'" in result.output, result.output


def test_an_address_needs_the_ray_backend():
    result = runner.invoke(app, ["bench", "planning", "-d", "taxi", "--address", "10.0.0.5:6379"], env=ENV)
    assert result.exit_code == 2 and "--backend ray" in result.output, result.output
    result = runner.invoke(app, ["eval", "grounding", "--backend", "ray", "--address", "not an address"], env=ENV)
    assert result.exit_code == 2 and "HOST:PORT" in result.output, result.output


def _bench(tmp_path, backend: str) -> list[dict]:
    out = tmp_path / f"{backend}.json"
    result = runner.invoke(app, ["bench", "planning", "-d", "taxi", "--method", "amdp", "--method", "brtdp", "-b", "300",
                                 "-b", "3000", "-n", "4", "--workers", "2", "--backend", backend, "--json", str(out),
                                 "--out", str(tmp_path), "--no-progress"], env=ENV)
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    assert data["meta"]["backend"] == backend and data["meta"]["interrupted"] is False
    return [{k: v for k, v in r.items() if not k.startswith("wall")} for r in data["records"]]


def _eval_grounding(tmp_path, backend: str) -> dict:
    """eval grounding's tables (timings aside) on a small cut of the shipped corpus, its folds on ``backend``."""
    import groundplan

    corpus = tmp_path / "corpus"
    if not corpus.exists():
        corpus.mkdir()
        shipped = Path(groundplan.__file__).resolve().parent / "datasets" / "cleanup-rss2017"
        for name in ("L0.en", "L0.ml", "L1.en", "L1.ml", "L2.en", "L2.ml"):
            (corpus / name).write_text("\n".join((shipped / name).read_text().splitlines()[:40]) + "\n")
    out = tmp_path / f"grounding-{backend}.json"
    result = runner.invoke(app, ["eval", "grounding", "--corpus", str(corpus), "--arch", "ibm2", "--folds", "3", "--runs",
                                 "2", "--workers", "2", "--backend", backend, "--json", str(out),
                                 "--confusion", str(tmp_path / f"confusion-{backend}.json")], env=ENV)
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    return {"models": {n: {k: v for k, v in m.items() if not k.startswith("train_")} for n, m in data["models"].items()},
            "levels": data["train_on_one_level"]}


def _ray_processes():
    import psutil

    return [p for p in psutil.Process().children(recursive=True) if p.name() in ("gcs_server", "raylet")]


def test_a_private_ray_head_listens_on_loopback_only_and_gives_the_local_records(
        tmp_path, external_address_or_none, can_connect, monkeypatch):
    """The target of issue 17: a 2-worker Ray head on 127.0.0.1 runs a bench planning sweep whose records
    equal the local backend's (wall times aside); no port it opens answers on the network address."""
    import psutil

    for name in ("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "RAY_AUTH_MODE"):  # what Ray's start sets, undone after
        monkeypatch.delenv(name, raising=False)

    from groundplan.sweep import import_ray, ray_listeners, start_private_head

    try:
        ray = import_ray(private=True)
    except BackendUnavailable:
        pytest.skip("Ray is not installed (pip install -e '.[ray]')")
    if ray.is_initialized():
        pytest.skip("a Ray session of this process is already running")
    before = [(c.laddr.ip, c.laddr.port) for c in psutil.Process().net_connections(kind="inet")
              if c.status == psutil.CONN_LISTEN]
    start_private_head(2)
    try:
        listeners = ray_listeners(before)
        names = {name for name, _, _ in listeners}
        assert {"gcs_server", "raylet"} <= names, listeners  # the probe sees Ray's servers
        for name, ip, port in listeners:
            address = ipaddress.ip_address(ip)
            assert (getattr(address, "ipv4_mapped", None) or address).is_loopback, (name, ip, port)
            if external_address_or_none is not None:
                assert not can_connect(external_address_or_none, port), f"{name} answered on port {port}"
        on_ray = _bench(tmp_path, "ray")  # runs on this head (already initialised: used as it is)
        assert ray.is_initialized()
    finally:
        ray.shutdown()
    assert on_ray == _bench(tmp_path, "local")
    for _ in range(50):
        if not _ray_processes():
            break
        time.sleep(0.2)
    assert not _ray_processes(), "the head's processes outlived ray.shutdown()"


def _groundplan(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "groundplan.cli", *args], capture_output=True, text=True,
                          timeout=600, env={**os.environ, **ENV, **(env or {})})


@pytest.mark.slow
def test_a_cluster_started_by_the_user_is_joined_by_address(tmp_path):
    """README's recipe on one machine: ``ray start --head --node-ip-address 127.0.0.1`` (token authentication
    on), then ``--backend ray --address 127.0.0.1:PORT``: the local backend's records."""
    pytest.importorskip("ray")
    import socket

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    ray_cli = Path(sys.executable).with_name("ray")
    head = subprocess.Popen([str(ray_cli), "start", "--head", "--block", "--node-ip-address", "127.0.0.1",
                             "--port", str(port), "--num-cpus", "2", "--include-dashboard", "false",
                             "--disable-usage-stats"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True,
                            env={**os.environ, "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0", "RAY_AUTH_MODE": "token"})
    try:
        args = ["bench", "planning", "-d", "taxi", "--method", "amdp", "-b", "300", "-b", "3000", "-n", "4", "--workers", "2",
                "--out", str(tmp_path), "--no-progress"]
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            with socket.socket() as client:
                if client.connect_ex(("127.0.0.1", port)) == 0:
                    break
            time.sleep(0.5)
        joined = _groundplan(*args, "--backend", "ray", "--address", f"127.0.0.1:{port}", "--json",
                             str(tmp_path / "ray.json"), env={"RAY_AUTH_MODE": "token"})
        assert joined.returncode == 0, joined.stderr
    finally:
        os.killpg(head.pid, signal.SIGTERM)
        head.wait(timeout=120)
    local = _groundplan(*args, "--json", str(tmp_path / "local.json"))
    assert local.returncode == 0, local.stderr

    def records(name: str) -> list[dict]:
        data = json.loads((tmp_path / name).read_text())
        return [{k: v for k, v in r.items() if not k.startswith("wall")} for r in data["records"]]

    assert records("ray.json") == records("local.json")
    gone = _groundplan(*args, "--backend", "ray", "--address", f"127.0.0.1:{port}")
    assert gone.returncode == 2 and "no Ray head answers" in gone.stderr, gone.stderr


@pytest.mark.slow
def test_a_head_that_would_listen_on_the_network_is_refused(tmp_path, external_address):
    """Where Ray is told the node's address is the network's (as it would take by itself), the private head's
    servers listen beyond loopback: the sweep stops it and exits 2, naming them."""
    pytest.importorskip("ray")
    done = _groundplan("bench", "planning", "-d", "taxi", "--method", "amdp", "-b", "300", "-n", "2", "--backend", "ray",
                       "--out", str(tmp_path), "--no-progress", env={"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "1"})
    assert done.returncode == 2, done.stderr
    assert "would listen beyond this machine" in done.stderr and "gcs_server" in done.stderr


@pytest.mark.slow
def test_eval_grounding_gives_the_same_tables_on_its_own_ray_head_and_local(tmp_path):
    """The command starts a private head for its folds and stops it: the tables equal the local backend's."""
    pytest.importorskip("ray")
    assert _eval_grounding(tmp_path, "ray") == _eval_grounding(tmp_path, "local")
    assert not _ray_processes()
