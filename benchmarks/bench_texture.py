"""End to end: load -> .glb time and peak memory, beside xatlas (UV unwrapping) on the same mesh.

    .venv/bin/python benchmarks/bench_texture.py            # the issue-5 cases
    .venv/bin/python benchmarks/bench_texture.py --quick    # bunny only, no xatlas
    .venv/bin/python benchmarks/bench_texture.py --large    # armadillo 100k, 400k, 1.6M faces

xatlas is the baseline users run today (``pip install xatlas``; not a tritex dependency). Each
case runs in its own process so that peak memory is its own. Targets (issue 5): bunny at scale
0.02 with 256-px tiles <= 6 s and <= 0.25 x xatlas; armadillo at scale 0.01 <= 1.5 GB.
The time runs from the call of ``tritex.texture`` on the file to the .glb written (the mesh
load included); the libraries' import is timed apart (``import``), as xatlas's is.
Issue 9 (``--large``, armadillo Loop-subdivided into a temporary folder, never committed):
400k faces at scale 0.01 <= 15 s, 1.6M <= 60 s and <= 4 GB, near-linear growth.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

SHARED = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "meshes"
CASES = [("stanford-bunny", 0.02), ("stanford-bunny", 0.03), ("armadillo", 0.01)]


def mesh_path(name: str) -> Path:
    """A shared mesh by name, or a path as given (the subdivided large meshes)."""
    return Path(name) if Path(name).suffix else SHARED / f"{name}.obj"


def subdivided_armadillo(folder: Path) -> list[Path]:
    """Armadillo Loop-subdivided once and twice (400k, 1.6M faces), written to ``folder``."""
    import gpytoolbox
    import trimesh

    m = trimesh.load(SHARED / "armadillo.obj", force="mesh")
    v, f = m.vertices, m.faces
    out = []
    for _ in range(2):
        v, f = gpytoolbox.subdivide(v, f, method="loop", iters=1)
        out.append(folder / f"armadillo-{len(f) // 1000}k.ply")
        trimesh.Trimesh(v, f, process=False).export(out[-1])
    return out


def warm_imports() -> float:
    """Import the libraries tritex loads lazily; seconds taken. Timed apart, like xatlas's
    import and mesh load: a process that textures many meshes pays it once."""
    t0 = time.perf_counter()
    import gpytoolbox  # noqa: F401
    import igl  # noqa: F401
    import PIL.Image  # noqa: F401
    import potpourri3d  # noqa: F401
    import scipy.sparse.linalg  # noqa: F401
    import scipy.spatial  # noqa: F401
    import trimesh  # noqa: F401

    return time.perf_counter() - t0


def run_tritex(name: str, scale: float, out: str) -> dict:
    import tritex
    from tritex.progress import peak_rss_mb

    imports = warm_imports()
    t0 = time.perf_counter()
    result = tritex.texture(mesh_path(name), "cells", scale=scale, tile_size=256)
    result.save(out)
    seconds = time.perf_counter() - t0
    r = result.report
    return {"seconds": seconds, "imports": imports, "peak_mb": peak_rss_mb(),
            "faces_in": r["input"]["faces"],
            "faces_out": r["output"]["faces"], "seam_mean": r["seams"]["color_error_mean"],
            "conformal_p95": r["distortion"]["conformal_p95"]}


def run_xatlas(name: str) -> dict:
    import trimesh
    import xatlas

    from tritex.progress import peak_rss_mb

    mesh = trimesh.load(mesh_path(name), force="mesh")
    t0 = time.perf_counter()
    xatlas.parametrize(mesh.vertices, mesh.faces)
    return {"seconds": time.perf_counter() - t0, "peak_mb": peak_rss_mb()}


def in_subprocess(kind: str, name: str, scale: float) -> dict:
    """Run one case in a fresh process (its own peak memory); its JSON line, or an error."""
    cmd = [sys.executable, __file__, "--run", kind, name, str(scale)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        return {"error": (proc.stderr.strip().splitlines() or ["failed"])[-1]}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="bunny at 0.02 only, no xatlas")
    ap.add_argument("--large", action="store_true",
                    help="armadillo at 100k, 400k, 1.6M faces, scale 0.01 (xatlas to 400k)")
    ap.add_argument("--run", nargs=3, metavar=("KIND", "MESH", "SCALE"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.run:
        kind, name, scale = args.run
        out = run_tritex(name, float(scale), "/tmp/tritex-bench.glb") if kind == "tritex" \
            else run_xatlas(name)
        print(json.dumps(out))
        return
    import tempfile

    tmp = tempfile.TemporaryDirectory()
    cases = CASES[:1] if args.quick else CASES
    if args.large:
        cases = [("armadillo", 0.01)] + [(str(p), 0.01) for p in subdivided_armadillo(
            Path(tmp.name))]
    print(f"{'mesh':15s} {'scale':>5s} {'faces':>7s} | {'tritex s':>8s} {'import':>6s} "
          f"{'peak MB':>8s} "
          f"{'out/in':>6s} {'seam':>5s} {'conf95':>6s} | {'xatlas s':>8s} {'peak MB':>8s} "
          f"{'ratio':>6s}")
    baseline = {}
    for name, scale in cases:
        ours = in_subprocess("tritex", name, scale)
        if not args.quick and name not in baseline and "1599k" not in name:
            baseline[name] = in_subprocess("xatlas", name, 0.0)
        base = baseline.get(name, {})
        if "error" in ours:
            print(f"{name:15s} {scale:5.2f} tritex failed: {ours['error']}")
            continue
        ratio = ours["seconds"] / base["seconds"] if "seconds" in base else float("nan")
        print(f"{Path(name).stem:15s} {scale:5.2f} {ours['faces_in']:7d} | {ours['seconds']:8.2f} "
              f"{ours['imports']:6.2f} {ours['peak_mb']:8.0f} "
              f"{ours['faces_out'] / ours['faces_in']:6.2f} "
              f"{ours['seam_mean']:5.2f} {ours['conformal_p95']:6.3f} | "
              f"{base.get('seconds', float('nan')):8.2f} {base.get('peak_mb', float('nan')):8.0f} "
              f"{ratio:6.3f}")


if __name__ == "__main__":
    main()
