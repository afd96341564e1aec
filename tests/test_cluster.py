"""``tritex texture ... --scheduler`` (tritex.commands.cluster): batches on a Dask cluster of a
scheduler and two workers that the module starts on 127.0.0.1 (subprocesses, loopback only)
and stops."""

import json
import os
import signal
import socket
import subprocess
import sys
import time

import pytest

from tests.conftest import REPO
from tritex.cli import main

SPOT = REPO / "data" / "spot.obj"
FAST = ["--scale", "0.08", "--tile-size", "64"]  # a few seconds a mesh


def _wait(predicate, timeout: float, what: str):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    pytest.fail(f"{what} within {timeout} s")


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory):
    """The address of a scheduler with two workers (a nanny each, which restarts a killed
    worker); a worker that dies twice under one task fails it, as docs/cluster.md sets up."""
    from distributed import Client

    dask = os.path.join(os.path.dirname(sys.executable), "dask")
    folder = tmp_path_factory.mktemp("dask")
    env = dict(os.environ, DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES="2")
    log = open(folder / "cluster.log", "w")  # open while the processes run
    info = folder / "scheduler.json"
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0",
                               "--no-dashboard", "--scheduler-file", str(info)],
                              cwd=folder, env=env, stdout=log, stderr=log)]
    try:
        _wait(lambda: info.exists() and info.stat().st_size, 60, "the scheduler started")
        address = json.loads(info.read_text())["address"]
        for i in range(2):
            procs.append(subprocess.Popen(
                [dask, "worker", address, "--host", "127.0.0.1", "--nthreads", "1",
                 "--no-dashboard", "--name", f"w{i}"],
                cwd=folder, env=env, stdout=log, stderr=log))
        with Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
        yield address
        with Client(address, timeout=30) as client:
            client.retire_workers(close_workers=True, remove=True)  # workers and nannies exit
            client.shutdown()
    finally:
        for proc in reversed(procs):  # any left: workers first, then the scheduler
            if proc.poll() is None:
                proc.terminate()
        for proc in procs:
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        log.close()


@pytest.fixture(scope="module")
def local_glb(tmp_path_factory):
    """Spot textured here, without the cluster: the bytes every cluster run must match."""
    folder = tmp_path_factory.mktemp("local")
    mesh, out = folder / "a.obj", folder / "a.glb"  # the .glb names its mesh after the file
    mesh.write_bytes(SPOT.read_bytes())
    assert main(["texture", str(mesh), *FAST, "-o", str(out), "-q"]) == 0
    return out.read_bytes()


def tritex(*args, **kwargs):
    return subprocess.Popen([sys.executable, "-m", "tritex.cli", "texture", *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            **kwargs)


def test_a_batch_writes_the_local_bytes_and_goes_on_after_a_failure(scheduler, local_glb,
                                                                      tmp_path, capsys):
    import trimesh

    src = tmp_path / "in"
    src.mkdir()
    (src / "a.obj").write_bytes(SPOT.read_bytes())
    trimesh.load(SPOT, process=False).export(src / "b.ply")
    more = tmp_path / "more"  # a folder, as `tritex texture A.obj B.ply DIR/` takes
    more.mkdir()
    (more / "bad.obj").write_text("v 0 0 0\n")
    out = tmp_path / "out"
    rc = main(["texture", str(src / "a.obj"), str(src / "b.ply"), str(more), "-o", str(out),
               "--scheduler", scheduler, *FAST])
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert rc == 1, err
    assert "Traceback" not in err
    failed = [line for line in lines if line.startswith("[") and "failed" in line]
    assert len(failed) == 1 and "bad.obj: failed:" in failed[0] and "no triangles" in failed[0]
    assert any(line.startswith("textured 2 of 3 meshes in") for line in lines)
    assert any(line.startswith("  a.obj: ") and " s on tcp://127.0.0.1:" in line
               for line in lines)
    assert lines[-1] == "tritex: 1 of 3 meshes failed (see above)"
    assert sorted(p.name for p in out.iterdir()) == ["a.glb", "b.glb"]  # no temporary file
    assert (out / "a.glb").read_bytes() == local_glb


def test_gather_outlives_a_worker_killed_mid_task(scheduler, local_glb, tmp_path):
    from distributed import Client

    src = tmp_path / "in"
    src.mkdir()
    for name in ("a", "b"):
        (src / f"{name}.obj").write_bytes(SPOT.read_bytes())
    out = tmp_path / "out"
    with Client(scheduler, timeout=30) as client:
        pids = client.run(os.getpid)
        proc = tritex(src, "-o", out, "--scheduler", scheduler, "--gather", "--report", "r",
                      *FAST)
        busy = _wait(lambda: [w for w, keys in client.processing().items() if keys], 120,
                     "a task started")
        os.kill(pids[busy[0]], signal.SIGKILL)  # the worker dies under its task
        _, err = proc.communicate(timeout=300)
        assert proc.returncode == 0, err
        client.wait_for_workers(2, timeout=60)  # its nanny started a new one
        assert busy[0] not in client.run(os.getpid)
    assert sorted(p.name for p in out.iterdir()) == [
        "a.glb", "a.report.json", "b.glb", "b.report.json"]
    assert (out / "a.glb").read_bytes() == local_glb


def test_bad_cluster_arguments_are_one_sentence_exit_2(tmp_path, monkeypatch, capsys):
    from tritex.commands import cluster

    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT_S", 0.5)
    with socket.socket() as s:  # a loopback port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    out = tmp_path / "out"
    cases = [
        (["--scheduler", f"tcp://127.0.0.1:{port}"],
         f"tritex: parameter '--scheduler' - no Dask scheduler answered at "
         f"'tcp://127.0.0.1:{port}' within 0.5 s; start one with `dask scheduler` or fix the "
         "address"),
        (["--scheduler", "nonsense"],
         "tritex: parameter '--scheduler' - value 'nonsense' is not a Dask scheduler address "
         "like tcp://HOST:PORT"),
        (["--gather"],
         "tritex: parameter '--gather' - it needs --scheduler (the workers' files come back "
         "to this machine)"),
    ]
    for extra, message in cases:
        assert main(["texture", str(SPOT), "-o", str(out), *extra]) == 2
        assert capsys.readouterr().err.splitlines() == [message]
    assert not out.exists()
