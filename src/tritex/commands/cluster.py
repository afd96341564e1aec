"""``tritex texture MESH... -o OUTDIR --scheduler tcp://HOST:PORT``: one Dask task per mesh.

Each task runs :func:`tritex.commands.texture.texture_one` on a worker, the same code as a
local run, so the same seed gives the same bytes. Without ``--gather`` the worker writes
``OUTDIR/NAME.glb`` (and the ``--render``/``--report``/``--obj`` files) itself, atomically, so
OUTDIR and the meshes must be on a folder every worker sees; with ``--gather`` it returns the
files' bytes and this machine writes them. How to run a cluster: ``docs/cluster.md``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

from ..errors import ParameterError, TritexError
from ..io_atomic import atomic_path

#: Seconds to wait for the scheduler to answer before saying so.
CONNECT_TIMEOUT_S = 10
#: Times a task that raised (not a TritexError: a mesh that cannot be textured fails at once)
#: is run again. A worker that dies is the scheduler's business: it runs the task elsewhere,
#: up to ``distributed.scheduler.allowed-failures`` times (see docs/cluster.md).
RETRIES = 2
_BAR = 30


class ClusterBatchFailed(TritexError):
    """Some meshes of a cluster batch failed (each already reported): exit status 1."""

    exit_status = 1


def run_cluster(args, meshes: list[Path]) -> None:
    """Texture ``meshes`` on the Dask cluster at ``args.scheduler`` into ``args.output``."""
    from .texture import batch_folder

    try:
        from distributed import Client, as_completed
    except ImportError:
        raise ParameterError("parameter '--scheduler' - Dask's 'distributed' is not installed; "
                             "pip install 'tritex[cluster]'") from None
    client = _connect(Client, args.scheduler)
    folder = batch_folder(args, meshes)
    task_args = argparse.Namespace(**{k: v for k, v in vars(args).items()
                                      if k not in ("run", "scheduler", "gather")})
    out = None if args.gather else str(folder.resolve())
    show = _Display(len(meshes), args.quiet)
    start = time.perf_counter()
    with client:
        workers = len(client.scheduler_info().get("workers", {}))
        futures = {client.submit(texture_task, task_args, str(m.resolve()), out,
                                 key=f"tritex-texture-{i}-{m.name}", retries=RETRIES,
                                 pure=False): m for i, m in enumerate(meshes)}
        try:
            for fut in as_completed(futures, loop=client.loop):
                mesh = futures[fut]
                outcome = _outcome(fut)
                if "files" in outcome and outcome["files"] is not None:
                    _write_files(folder, outcome["files"])
                show.finished(mesh, outcome)
        finally:
            client.cancel(list(futures))
    show.summary(time.perf_counter() - start, workers)
    if show.failed:
        raise ClusterBatchFailed(f"{len(show.failed)} of {len(meshes)} meshes failed "
                                 "(see above)")


def _connect(client_type, address: str):
    """A client of the scheduler at ``address``, or one sentence saying why not.

    The address is tried with a bare connection first: a Client that fails to start leaves a
    half-made object whose clean-up prints a traceback long after the message.
    """
    import asyncio

    from distributed.comm import connect

    async def probe():
        comm = await connect(address, timeout=CONNECT_TIMEOUT_S)
        await comm.close()

    try:
        asyncio.run(probe())
        return client_type(address, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
    except (ValueError, TypeError):
        raise ParameterError(f"parameter '--scheduler' - value '{address}' is not a Dask "
                             "scheduler address like tcp://HOST:PORT") from None
    except (OSError, TimeoutError):
        raise ParameterError(
            f"parameter '--scheduler' - no Dask scheduler answered at '{address}' within "
            f"{CONNECT_TIMEOUT_S} s; start one with `dask scheduler` or fix the address"
        ) from None


def texture_task(args, mesh: str, folder: str | None) -> dict:
    """Texture one mesh on a worker.

    Parameters
    ----------
    args : argparse.Namespace
        The ``tritex texture`` options.
    mesh : str
        Absolute path of the mesh, readable by the worker.
    folder : str or None
        Where to write the outputs (a folder every worker sees); None: write them to a
        temporary folder and return their bytes.

    Returns
    -------
    dict
        ``seconds`` and ``worker``, and ``files`` (name to bytes, or None when written), or
        ``error``: the one sentence of a mesh that cannot be textured.
    """
    from distributed import get_worker

    from .texture import _batch_item

    worker = get_worker().address
    try:
        if folder is not None:
            return {"seconds": _batch_item(args, Path(mesh), Path(folder)), "worker": worker,
                    "files": None}
        with tempfile.TemporaryDirectory(prefix="tritex-task-") as tmp:
            seconds = _batch_item(args, Path(mesh), Path(tmp))
            files = {p.name: p.read_bytes() for p in sorted(Path(tmp).iterdir())}
        return {"seconds": seconds, "worker": worker, "files": files}
    except TritexError as exc:
        return {"error": str(exc), "worker": worker}


def _outcome(fut) -> dict:
    """A finished future's result, or its failure as one line (a worker that died too often,
    an exception left after the retries)."""
    try:
        return fut.result()
    except Exception as exc:  # any task failure becomes one line; the batch goes on
        text = str(exc).strip().splitlines()
        name = type(exc).__name__
        return {"error": f"{name}: {text[0]}" if text else name}


def _write_files(folder: Path, files: dict) -> None:
    """Write a gathered task's files into ``folder``, each atomically."""
    for name, data in files.items():
        with atomic_path(folder / Path(name).name) as tmp:
            tmp.write_bytes(data)


class _Display:
    """One line per finished mesh, a progress bar over meshes on a terminal, the summary."""

    def __init__(self, total: int, quiet: bool, stream=None):
        self.stream = stream or sys.stderr
        self.total, self.quiet = total, quiet
        self.bar = not quiet and self.stream.isatty()
        self.done: list[tuple[str, float, str]] = []
        self.failed: list[tuple[str, str]] = []

    def finished(self, mesh: Path, outcome: dict) -> None:
        count = len(self.done) + len(self.failed) + 1
        if "error" in outcome:
            self.failed.append((mesh.name, outcome["error"]))
            line = f"[{count}/{self.total}] {mesh.name}: failed: {outcome['error']}"
        else:
            self.done.append((mesh.name, outcome["seconds"], outcome["worker"]))
            line = f"[{count}/{self.total}] {mesh.name}: {outcome['seconds']:.1f} s"
        if self.bar:
            self.stream.write("\r\033[K")
        if not self.quiet or "error" in outcome:
            self.stream.write(line + "\n")
        if self.bar:
            filled = round(_BAR * count / self.total)
            self.stream.write(f"[{'#' * filled}{'-' * (_BAR - filled)}] {count}/{self.total} "
                              f"meshes, {len(self.failed)} failed")
        self.stream.flush()

    def summary(self, seconds: float, workers: int) -> None:
        if self.bar:
            self.stream.write("\r\033[K")
        if self.quiet:
            return
        rate = len(self.done) / seconds * 3600 if seconds > 0 else 0.0
        lines = [f"textured {len(self.done)} of {self.total} meshes in {seconds:.1f} s on "
                 f"{workers} workers ({rate:.0f} meshes per hour)"]
        lines += [f"  {name}: {s:.1f} s on {worker}" for name, s, worker in self.done]
        if self.failed:
            lines.append("failed:")
            lines += [f"  {name}: {error}" for name, error in self.failed]
        self.stream.write("\n".join(lines) + "\n")
        self.stream.flush()
