"""Meshes per hour on a Dask cluster of two workers on this machine (docs/cluster.md).

    .venv/bin/python benchmarks/bench_cluster.py [MESH ...]

Starts a scheduler and two workers (one thread each) on 127.0.0.1, textures the meshes (the
shared spot, fandisk, rocker-arm, woody and alligator by default, at the defaults) once to warm
the workers (tile set cached, kernels loaded), then times ``tritex texture ... --scheduler``
and the same batch with ``--jobs 2`` locally, checks that both wrote the same bytes, and stops
the cluster.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
MESHES = ["spot", "fandisk", "rocker-arm", "woody", "alligator"]
BIN = Path(sys.executable).parent


def tritex(*args) -> float:
    """Run ``tritex texture ARGS`` and return its wall time."""
    t0 = time.perf_counter()
    subprocess.run([BIN / "tritex", "texture", *map(str, args), "-q"], check=True)
    return time.perf_counter() - t0


def main(argv) -> None:
    meshes = [Path(m) for m in argv] or [REPO.parent / "shared" / "data" / "meshes" / f"{m}.obj"
                                         for m in MESHES]
    with tempfile.TemporaryDirectory(prefix="tritex-bench-cluster-") as tmp:
        tmp = Path(tmp)
        info = tmp / "scheduler.json"
        log = open(tmp / "cluster.log", "w")  # open while the processes run
        procs = [subprocess.Popen([BIN / "dask", "scheduler", "--host", "127.0.0.1", "--port",
                                   "0", "--no-dashboard", "--scheduler-file", info],
                                  stdout=log, stderr=log)]
        try:
            while not (info.exists() and info.stat().st_size):
                time.sleep(0.1)
            address = json.loads(info.read_text())["address"]
            procs += [subprocess.Popen([BIN / "dask", "worker", address, "--host", "127.0.0.1",
                                        "--nthreads", "1", "--no-dashboard"],
                                       stdout=log, stderr=log) for _ in range(2)]
            from distributed import Client

            with Client(address, timeout=30) as client:
                client.wait_for_workers(2, timeout=120)
            tritex(*meshes, "-o", tmp / "warm", "--scheduler", address)
            cluster = tritex(*meshes, "-o", tmp / "cluster", "--scheduler", address)
            local = tritex(*meshes, "-o", tmp / "local", "--jobs", "2")
            with Client(address, timeout=30) as client:
                client.retire_workers(close_workers=True, remove=True)
                client.shutdown()
        finally:
            for proc in procs:
                if proc.poll() is None:
                    proc.terminate()
                proc.wait()
            log.close()
        same = all((tmp / "cluster" / f"{m.stem}.glb").read_bytes()
                   == (tmp / "local" / f"{m.stem}.glb").read_bytes() for m in meshes)
    n = len(meshes)
    print(f"{n} meshes, 2 workers on {os.cpu_count()} cores: cluster {cluster:.1f} s "
          f"({n / cluster * 3600:.0f} meshes/hour, client start included), local --jobs 2 "
          f"{local:.1f} s ({n / local * 3600:.0f} meshes/hour); same bytes: {same}")


if __name__ == "__main__":
    main(sys.argv[1:])
