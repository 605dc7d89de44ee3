"""A batch run against a Ray cluster that ``ray start --head`` started, through RAY_ADDRESS, gives
the local backend's trials (the path users take when they outgrow one machine)."""

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from helpers import without_timing

ray = pytest.importorskip("ray")
import psutil  # noqa: E402  (Ray depends on it)

BATCH = ["--world", "corridor", "--controllers", "oracle", "--sources", "A,B", "--trials", "2", "--seed", "5",
         "--physics-hz", "60", "--workers", "2", "--no-progress", "--json"]


def _free_ports(count: int) -> list[int]:
    socks = [socket.socket() for _ in range(count)]
    try:
        for s in socks:
            s.bind(("127.0.0.1", 0))
        return [s.getsockname()[1] for s in socks]
    finally:
        for s in socks:
            s.close()


@pytest.fixture
def cluster():
    """A one-node cluster on loopback, in its own temporary folder and ports and its own process
    group, so that stopping it ends only its processes (``ray stop`` would end every Ray of the
    machine). Yields the address for RAY_ADDRESS (127.0.0.2 rather than 127.0.0.1, which Ray
    replaces by the machine's outward address before it connects) and the cluster's folder."""
    temp = tempfile.mkdtemp(prefix="ffsray-", dir="/tmp")  # short: Ray's socket paths must stay short
    gcs, manager, objects, workers, agent, agent_grpc, metrics, runtime_env = _free_ports(8)
    command = [sys.executable, "-m", "ray.scripts.scripts", "start", "--head", "--block", "--node-ip-address=127.0.0.1",
               f"--port={gcs}", f"--node-manager-port={manager}", f"--object-manager-port={objects}",
               f"--min-worker-port={workers}", f"--max-worker-port={workers + 20}",
               f"--dashboard-agent-listen-port={agent}", f"--dashboard-agent-grpc-port={agent_grpc}",
               f"--metrics-export-port={metrics}", f"--runtime-env-agent-port={runtime_env}",
               "--include-dashboard=false", "--disable-usage-stats", "--num-cpus=2", f"--temp-dir={temp}"]
    log = open(Path(temp) / "head.log", "w")
    head = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while True:
            assert head.poll() is None, "ray start --head exited: " + (Path(temp) / "head.log").read_text()[-2000:]
            try:
                socket.create_connection(("127.0.0.1", gcs), timeout=1).close()
                break
            except OSError:
                assert time.monotonic() < deadline, "the head's GCS never opened its port"
                time.sleep(0.5)
        yield f"127.0.0.2:{gcs}", Path(temp)
    finally:
        started = psutil.Process(head.pid).children(recursive=True) if head.poll() is None else []
        os.killpg(head.pid, signal.SIGTERM)
        try:
            head.wait(timeout=3)
        except subprocess.TimeoutExpired:
            pass
        for proc in started:  # whatever the head started and has not ended yet, even outside its group
            try:
                proc.kill()
            except psutil.NoSuchProcess:
                pass
        try:
            os.killpg(head.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        head.wait()
        log.close()
        shutil.rmtree(temp, ignore_errors=True)


def _batch(out: Path, *extra: str, env=None) -> dict:
    main = "import sys; from ffs_bullet.cli import main; sys.exit(main())"
    done = subprocess.run([sys.executable, "-c", main, "batch", *BATCH, "--out", str(out), *extra],
                          capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_a_batch_through_ray_address_gives_the_local_trials(cluster, tmp_path):
    address, folder = cluster
    env = {**os.environ, "RAY_ADDRESS": address}
    remote = _batch(tmp_path / "cluster", "--backend", "ray", env=env)
    local = _batch(tmp_path / "local")
    assert remote["computed"] == local["computed"] == 4
    rows = [[json.loads(line) for line in (tmp_path / name / "trials.jsonl").read_text().splitlines()]
            for name in ("cluster", "local")]
    cluster, local_rows = (sorted(map(json.dumps, map(without_timing, r))) for r in rows)
    assert cluster == local_rows
    assert remote["controllers"] == local["controllers"]
    # the trials ran on the cluster: its workers' logs are in the cluster's folder
    assert list(folder.glob("session_*/logs/worker-*.out"))
