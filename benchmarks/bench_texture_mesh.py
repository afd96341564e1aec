"""Texture mesh: time and quality on every shared mesh, beside a plain isotropic remesh.

    .venv/bin/python benchmarks/bench_texture_mesh.py [--scales 0.02 0.05] [--meshes spot ...]
        [--seeds N]

With ``--seeds N`` each of tritex's columns is its worst over seeds 0 to N-1 (count: the
farthest from 1; time: the median), and ``ref`` says on how many the texture mesh was refined.

The baseline is what a quick implementation does: one ``gpytoolbox.remesh_botsch`` call at
``h = L`` (boundary loops left as the input has them). Issue 2 targets: the bunny at scale
0.02 in <= 2 s; >= 99% (closed) / 97% (with boundary) of triangles with all angles >= 30;
no angle < 15; edge CV <= 0.15; count within 10%; boundary edges >= L/2.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import tritex
from tritex.mesh.topology import boundary_loops
from tritex.metrics.texture_mesh_quality import triangle_angles_deg

SHARED = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "meshes"
MESHES = ["spot", "woody", "alligator", "fandisk", "rocker-arm", "stanford-bunny", "armadillo"]


def figures(x, g, area, L):
    ang = triangle_angles_deg(x[g]).min(axis=1)
    e = np.unique(np.sort(g[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1), axis=0)
    lengths = np.linalg.norm(x[e[:, 1]] - x[e[:, 0]], axis=1)
    loops = boundary_loops(g)
    b = [np.linalg.norm(x[np.roll(lp, -1)] - x[lp], axis=1) for lp in loops]
    return {
        "tris": len(g),
        "count": len(g) / (area / (np.sqrt(3) / 4 * L * L)),
        "ge30": 1.0 - float((ang < 30).mean()),
        "min": float(ang.min()),
        "cv": float(lengths.std() / lengths.mean()),
        "bmin": float(np.concatenate(b).min() / L) if b else float("nan"),
    }


def worst(runs):
    """The worst of each figure over ``runs`` (dicts of :func:`figures`); ``tris`` the first's."""
    pick = {"count": lambda v: max(v, key=lambda c: abs(c - 1.0)), "cv": max}
    return {k: (runs[0][k] if k == "tris" else pick.get(k, min)([r[k] for r in runs]))
            for k in runs[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scales", type=float, nargs="+", default=[0.02, 0.05])
    ap.add_argument("--meshes", nargs="+", default=MESHES)
    ap.add_argument("--seeds", type=int, default=1, help="seeds 0 to N-1, worst figures shown")
    args = ap.parse_args()
    if args.seeds < 1:
        ap.error(f"--seeds must be at least 1, got {args.seeds}")
    import gpytoolbox

    tritex.texture_mesh(tritex.load_mesh(SHARED / "woody.obj"), scale=0.05)  # compile kernels
    cols = "tris count ge30 min cv bmin"
    print(f"{'mesh':15s} {'scale':>5s} | {'tritex s':>8s} {cols:>42s} {'ref':>3s} |",
          f"{'remesh s':>8s} {cols:>42s}")
    for name in args.meshes:
        mesh = tritex.load_mesh(SHARED / f"{name}.obj")
        for scale in args.scales:
            L = scale * mesh.diagonal
            runs, times, refined = [], [], 0
            for seed in range(args.seeds):
                t0 = time.perf_counter()
                tm = tritex.texture_mesh(mesh, scale=scale, seed=seed)
                times.append(time.perf_counter() - t0)
                runs.append(figures(tm.positions, tm.triangles, mesh.area, L))
                refined += bool(tm.refinements)
            t_ours, ours = float(np.median(times)), worst(runs)
            t0 = time.perf_counter()
            u, g = gpytoolbox.remesh_botsch(mesh.vertices, mesh.faces.astype(np.int32), i=10, h=L)
            t_base = time.perf_counter() - t0
            base = figures(np.asarray(u), np.asarray(g, np.int64), mesh.area, L)

            def row(f):
                return (f"{f['tris']:6d} {f['count']:5.3f} {f['ge30']:6.4f} {f['min']:6.2f} "
                        f"{f['cv']:5.3f} {f['bmin']:5.2f}")

            print(f"{name:15s} {scale:5.2f} | {t_ours:8.2f} {row(ours):>42s} {refined:3d} | "
                  f"{t_base:8.2f} {row(base):>42s}")


if __name__ == "__main__":
    main()
