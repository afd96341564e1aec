"""Tile-set figures (issue 4): generation time, and the outside checker on every preset.

Run: ``.venv/bin/python benchmarks/bench_tiles.py [--out DIR]``. Prints two tables. Timings are
wall-clock on this machine, after one warm-up run that compiles the numba kernels.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tritex.tiles import PRESETS, generate_tileset

CHECKER = Path(__file__).resolve().parents[1].parent / "shared" / "tools" / "check_tileset.py"


def timed(**kwargs):
    """The tile set, and its wall and CPU seconds (CPU time is steadier on a shared machine)."""
    t0, c0 = time.perf_counter(), time.process_time()
    ts = generate_tileset(**kwargs)
    return ts, time.perf_counter() - t0, time.process_time() - c0


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", help="keep the tile sets here (default: a temporary folder)")
    args = parser.parse_args()
    out = Path(args.out or tempfile.mkdtemp(prefix="tritex-bench-"))
    generate_tileset("worley", conditions=2, tile_size=64, gutter=4)  # compile kernels
    generate_tileset("perlin", conditions=2, tile_size=64, gutter=4)

    print("| case | preset | tiles | atlas px | wall s | cpu s | target s |")
    print("|---|---|---|---|---|---|---|")
    for kind, preset in (("worley", "cells"), ("perlin", "fbm")):
        for n, size, target in ((4, 256, 2.0), (2, 512, 1.0)):
            ts, dt, cpu = timed(kind=kind, preset=preset, conditions=n, tile_size=size, seed=0)
            h, w = ts.atlas.shape[:2]
            print(f"| n={n}, {size} px | {preset} | {len(ts)} | {w}x{h} | {dt:.2f} | "
                  f"{cpu:.2f} | {target:.1f} |")

    print()
    print("| preset | kind | tiles | edge mean | edge max | band mean | band p99 | tile std |"
          " time s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in PRESETS:
        ts, dt, _ = timed(preset=name, conditions=4, tile_size=256, seed=0)
        folder = out / name
        ts.save(folder)
        fig = json.loads(subprocess.run([sys.executable, str(CHECKER), str(folder)],
                                        capture_output=True, text=True, check=True).stdout)
        kind = ts.generator["kind"]
        print(f"| {name} | {kind} | {fig['tiles']} | {fig['edge_error_mean']:.3f} | "
              f"{fig['edge_error_max']:.3f} | {fig['band_error_mean']:.3f} | "
              f"{fig['band_error_p99']:.3f} | {fig['tile_std']:.1f} | {dt:.2f} |")
    print(f"\ntile sets in {out}")


if __name__ == "__main__":
    main()
