"""`tritex bake` beside `tritex texture` on the same meshes, in the same run (issue 26).

    .venv/bin/python benchmarks/bench_bake.py [--size 2048] [--runs 3]

Per mesh: wall time of `texture` and of `bake` (tiling included, each with its save; the best
of ``--runs`` after a warm-up of both) and their ratio, faces in and out, the outside seam
check (shared/tools/check_glb.py) of the bake, texels unwritten inside a chart, the mean
render difference bake vs cut result over four views where both cover, and the peak memory
of a 4096 x 4096 bake (a process of its own). The bunny has no UVs: it is unwrapped once
with xatlas first (timed apart) and baked into that layout.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
MESHES = REPO.parent / "shared" / "data" / "meshes"
CHECK_GLB = REPO.parent / "shared" / "tools" / "check_glb.py"


def render_difference(baked, cut) -> float:
    """Mean |bake - cut| (0-255) over four views, where both renders cover the pixel."""
    from tritex.render.contact_sheet import render_views

    diffs = []
    for a, b in zip(render_views(baked, size=512), render_views(cut, size=512), strict=True):
        both = (a < 250).any(axis=2) & (b < 250).any(axis=2)
        diffs.append(np.abs(a.astype(float) - b.astype(float))[both].mean())
    return float(np.mean(diffs))


def with_uvs(mesh: Path, folder: Path) -> tuple[Path, float]:
    """``mesh`` written with an xatlas layout (OBJ with vt), and the unwrap's seconds."""
    from tritex.bake.obj_io import unwrapped_obj
    from tritex.bake.unwrap import unwrap
    from tritex.bake.user_mesh import read_user_mesh

    user = read_user_mesh(mesh)
    t0 = time.perf_counter()
    layout = unwrap(user.positions, user.triangles, 2048, 1e9, 8)
    seconds = time.perf_counter() - t0
    out = folder / f"{mesh.stem}-uv.obj"
    out.write_text(unwrapped_obj(user.source, layout.uv, layout.triangles,
                                 user.source.corner_position[layout.vertex], "none.mtl"))
    return out, seconds


def peak_mb(mesh: Path, scale: float, size: int) -> float:
    code = ("import resource, sys, tritex; tritex.bake(sys.argv[1], scale=float(sys.argv[2]), "
            "size=int(sys.argv[3])); "
            "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)")
    out = subprocess.run([sys.executable, "-c", code, str(mesh), str(scale), str(size)],
                         capture_output=True, text=True, check=True).stdout
    return float(out.strip().splitlines()[-1])


def main() -> None:
    import tritex

    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=2048)
    ap.add_argument("--runs", type=int, default=3, help="timed runs of each (the best counts)")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        bunny, unwrap_s = with_uvs(MESHES / "stanford-bunny.obj", tmp)
        for name, path, scale in (("spot", MESHES / "spot.obj", 0.03), ("bunny", bunny, 0.02)):
            tritex.texture(path, scale=scale, seed=0)  # warm: tile-set cache, numba
            tritex.bake(path, scale=scale, seed=0, size=256)
            texture_s, bake_s = np.inf, np.inf
            for _ in range(args.runs):
                t0 = time.perf_counter()
                tritex.texture(path, scale=scale, seed=0).save(tmp / f"{name}-cut.glb")
                texture_s = min(texture_s, time.perf_counter() - t0)
                t0 = time.perf_counter()
                baked = tritex.bake(path, scale=scale, seed=0, size=args.size)
                baked.save(tmp / f"{name}.glb")
                bake_s = min(bake_s, time.perf_counter() - t0)
            seams = json.loads(subprocess.run([sys.executable, str(CHECK_GLB),
                                               str(tmp / f"{name}.glb")], capture_output=True,
                                              text=True, check=True).stdout)
            b = baked.report["bake"]
            rows.append({
                "mesh": name, "texture_s": texture_s, "bake_s": bake_s,
                "ratio": bake_s / texture_s, "faces": f"{b['faces_in']}->{b['faces_out']}",
                "seam_mean": seams["seam_error_mean"], "seam_p99": seams["seam_error_p99"],
                "unwritten": b["unwritten_texels"],
                "render_diff": render_difference(baked.textured(), baked.tiled.textured),
                "peak_mb_4096": peak_mb(path, scale, 4096),
            })
    print(f"bake at {args.size} px (bunny unwrapped by xatlas first: {unwrap_s:.1f} s; best of "
          f"{args.runs})")
    print("| mesh | texture s | bake s | ratio | faces | seam mean | seam p99 | unwritten "
          "| render diff /255 | peak MB at 4096 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['mesh']} | {r['texture_s']:.1f} | {r['bake_s']:.1f} | {r['ratio']:.2f} | "
              f"{r['faces']} | {r['seam_mean']:.2f} | {r['seam_p99']:.1f} | {r['unwritten']} | "
              f"{r['render_diff']:.2f} | {r['peak_mb_4096']:.0f} |")


if __name__ == "__main__":
    main()
