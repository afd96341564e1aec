"""End to end: load -> .glb time and peak memory, beside xatlas (UV unwrapping) on the same mesh.

    .venv/bin/python benchmarks/bench_texture.py            # the issue-5 cases
    .venv/bin/python benchmarks/bench_texture.py --quick    # bunny only, no xatlas
    .venv/bin/python benchmarks/bench_texture.py --large    # armadillo 100k, 400k, 1.6M faces
    .venv/bin/python benchmarks/bench_texture.py --scales   # every shared mesh at 4 scales

xatlas is the baseline users run today (``pip install xatlas``; not a tritex dependency). Each
case runs in its own process so that peak memory is its own. Targets (issue 5): bunny at scale
0.02 with 256-px tiles <= 6 s and <= 0.25 x xatlas; armadillo at scale 0.01 <= 1.5 GB.
The time runs from the call of ``tritex.texture`` on the file to the .glb written (the mesh
load included); the libraries' import is timed apart (``import``), as xatlas's is.
Issue 9 (``--large``, armadillo Loop-subdivided into a temporary folder, never committed):
400k faces at scale 0.01 <= 15 s, 1.6M <= 60 s and <= 4 GB, near-linear growth.
Issue 25 (``--scales [S ...]``, default 0.02 0.03 0.05 0.08): ``tritex texture`` as a user runs
it (its defaults, a fresh process per case, ``--report``) on every shared mesh up to 100k faces
at each scale, with its stage times, repair and relaxation rounds, draws and peak memory,
beside xatlas on the same mesh in the same run; goal: load to .glb written <= 0.1 x xatlas's
bunny time, spot <= 1 s.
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
SCALES = [0.02, 0.03, 0.05, 0.08]
MAX_FACES = 100_000
# Report timings shown by --scales, with their column names.
STAGES = [("load", "load"), ("texture_mesh", "tmesh"), ("tiles", "tiles"),
          ("geodesics", "geod"), ("repair", "repair"), ("relax", "relax"), ("tips", "tips"),
          ("parameterize", "uv"), ("export", "export")]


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


def run_cli(path: Path, scale: float, folder: Path) -> dict:
    """``tritex texture`` on ``path`` at ``scale`` in a fresh process, with its defaults: the
    wall clock of the whole command (interpreter start, imports, load to .glb written) and
    its report, or an error."""
    out, report = folder / f"{path.stem}-{scale}.glb", folder / f"{path.stem}-{scale}.json"
    cmd = [sys.executable, "-m", "tritex.cli", "texture", str(path), "--scale", str(scale),
           "-o", str(out), "--report", str(report), "-q"]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        return {"error": (proc.stderr.strip().splitlines() or ["failed"])[-1]}
    return {"wall": wall, "report": json.loads(report.read_text())}


def face_count(path: Path) -> int:
    """Faces of an OBJ file (its ``f`` lines), to pick the meshes up to MAX_FACES."""
    with open(path, "rb") as fh:
        return sum(line.startswith(b"f ") for line in fh)


def scales_table(scales: list[float]) -> None:
    """Print issue 25's table: every shared mesh up to MAX_FACES faces at each scale."""
    import os
    import tempfile

    meshes = sorted((face_count(p), p) for p in SHARED.glob("*.obj"))
    meshes = [(n, p) for n, p in meshes if n <= MAX_FACES]
    print(f"load average at start {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores", flush=True)
    xatlas = {p.stem: in_subprocess("xatlas", str(p), 0.0) for _, p in meshes}
    bunny = xatlas.get("stanford-bunny", {}).get("seconds", float("nan"))
    stage_head = " ".join(f"{label:>6s}" for _, label in STAGES)
    print(f"{'mesh':14s} {'faces':>6s} {'scale':>5s} | {'wall s':>6s} {'total':>6s} {stage_head} "
          f"{'rep#':>4s} {'rel#':>4s} {'draws':>5s} {'MB':>5s} | {'xatlas':>6s} {'goal':>5s} ok")
    with tempfile.TemporaryDirectory() as tmp:
        for n, path in meshes:
            goal = 1.0 if path.stem == "spot" else 0.1 * bunny
            xa = xatlas[path.stem].get("seconds", float("nan"))
            for scale in scales:
                run = run_cli(path, scale, Path(tmp))
                if "error" in run:
                    print(f"{path.stem:14s} {n:6d} {scale:5.2f} | failed: {run['error']}",
                          flush=True)
                    continue
                r = run["report"]
                t, cov = r["timings_s"], r["coverage"]
                stage_cols = " ".join(f"{t.get(key, 0.0):6.2f}" for key, _ in STAGES)
                print(f"{path.stem:14s} {n:6d} {scale:5.2f} | {run['wall']:6.2f} "
                      f"{t['total']:6.2f} {stage_cols} {cov['repair_rounds']:4d} "
                      f"{cov['relax_rounds']:4d} {cov.get('draws', 0):5d} "
                      f"{r['peak_rss_mb']:5.0f} | {xa:6.2f} {goal:5.2f} "
                      f"{'yes' if run['wall'] <= goal else 'no'}", flush=True)
    print(f"load average at end {os.getloadavg()[0]:.2f}")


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
    ap.add_argument("--scales", nargs="*", type=float, metavar="S",
                    help="tritex texture on every shared mesh up to 100k faces at these scales "
                         f"(given alone: {' '.join(map(str, SCALES))}), beside xatlas")
    ap.add_argument("--run", nargs=3, metavar=("KIND", "MESH", "SCALE"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.scales is not None:
        scales_table(args.scales or SCALES)
        return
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
