"""Benchmark tile_surface: per mesh and scale, face ratio, distortion of both UV methods side by
side, defects found and left, and seconds per stage (issue 3 figures).

    .venv/bin/python benchmarks/bench_tile_surface.py [--meshes bunny,fandisk] [--scales 0.02,0.05]

Each row runs the texture mesh once and tiles it with each UV method; a mesh/scale that cannot
be tiled prints its error instead of figures. ``relax`` is the whole relaxation (its retracing
and cuts, also counted in ``geod`` and ``cut``, and the UV maps that score its rounds: ``uv_h``
and ``uv_g`` are then 0, the last one scored being the one returned); ``total`` is the texture
mesh plus the harmonic ``tile_surface``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import tritex

SHARED_MESHES = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "meshes"
ALIASES = {"bunny": "stanford-bunny"}


def run(name: str, scale: float) -> str:
    mesh = tritex.load_mesh(SHARED_MESHES / f"{ALIASES.get(name, name)}.obj")
    t0 = time.perf_counter()
    tm = tritex.texture_mesh(mesh, scale=scale)
    t_tm = time.perf_counter() - t0
    cells = []
    try:
        results = {m: _timed(mesh, tm, m) for m in ("harmonic", "geodesic")}
    except tritex.TritexError as err:
        return f"{name:<12} {scale:<6} {len(mesh.faces):>7} {len(tm.triangles):>6}  FAILED: {err}"
    h, hs = results["harmonic"]
    g, gs = results["geodesic"]
    f = h.figures
    for t in (h, g):
        d = t.figures.distortion
        cells.append(f"{d['conformal_p50']:5.3f} {d['conformal_p95']:5.3f} {d['flipped_faces']:>5}")
    ts = f.timings_s
    total = t_tm + hs  # texture mesh + tile_surface (harmonic), relaxation included
    return (
        f"{name:<12} {scale:<6} {len(mesh.faces):>7} {len(h.texture_mesh.triangles):>6} "
        f"{f.face_ratio:6.2f} {f.crossing_chords_found:>5}/{f.crossing_chords:<3} "
        f"{f.defective_edges_found:>5} {f.repair_rounds:>3}  {cells[0]}  |  {cells[1]}  "
        f"{t_tm:6.2f} {ts['geodesics']:6.2f} {ts['cut']:6.2f} {ts['repair']:6.2f} "
        f"{ts['relax']:6.2f} {ts['parameterize']:6.2f} {g.figures.timings_s['parameterize']:6.2f} "
        f"{total:6.2f} ({hs:.2f})"
    )


def _timed(mesh, tm, method):
    t0 = time.perf_counter()
    t = tritex.tile_surface(mesh, tm, options=tritex.SurfaceOptions(
        uv=tritex.UVOptions(method=method)))
    return t, time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    every = ",".join(sorted(p.stem for p in SHARED_MESHES.glob("*.obj")))
    ap.add_argument("--meshes", default=every)
    ap.add_argument("--scales", default="0.02,0.03,0.05")
    args = ap.parse_args()
    # Compile (and cache) the kernels before timing anything.
    tritex.tile_surface(*_warm())
    print(
        f"{'mesh':<12} {'scale':<6} {'faces':>7} {'tris':>6} {'ratio':>6} {'cross':>9} "
        f"{'defct':>5} {'rnd':>3}  {'harmonic p50 p95 flips':<23}|  {'geodesic p50 p95 flips':<23}"
        f"{'t_tm':>6} {'geod':>6} {'cut':>6} {'repair':>6} {'relax':>6} {'uv_h':>6} {'uv_g':>6} "
        f"{'total':>6} (tile_surface)"
    )
    for name in args.meshes.split(","):
        for scale in (float(s) for s in args.scales.split(",")):
            print(run(name, scale), flush=True)


def _warm():
    mesh = tritex.load_mesh(SHARED_MESHES / "spot.obj")
    tm = tritex.texture_mesh(mesh, scale=0.05)
    tritex.tile_surface(mesh, tm, options=tritex.SurfaceOptions(
        uv=tritex.UVOptions(method="geodesic")))
    return mesh, tm


if __name__ == "__main__":
    main()
