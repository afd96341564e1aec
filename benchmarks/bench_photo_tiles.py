"""Photo tile-set figures (issue 6): time for 4 and 24 tiles at 256 px from each 512 px photo,
the outside checker, the look of the photo and the seams inside tiles.

Run: ``.venv/bin/python benchmarks/bench_photo_tiles.py [--out DIR] [PHOTO ...]`` (default:
the shared brick, grass and gravel). Prints one table. Wall and CPU seconds are both given:
the machine is shared, and CPU time is steadier. Targets: 4 tiles <= 5 s, 24 tiles <= 20 s;
continuity mean <= 0.5, max <= 3 (/255); mean within 5%, std within 20%; seam gradient
<= 1.5 x the photo's.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tritex.metrics.photo_tiles import photo_figures
from tritex.tiles.exemplar import exemplar_tiles
from tritex.tiles.sheets import assembled, contact_sheet
from tritex.tiles.tileset_io import write_png

ROOT = Path(__file__).resolve().parents[1]
CHECKER = ROOT.parent / "shared" / "tools" / "check_tileset.py"
TEXTURES = ROOT.parent / "shared" / "data" / "textures"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("photos", nargs="*", help="photos (default: shared brick, grass, gravel)")
    parser.add_argument("--out", help="keep the tile sets here (default: a temporary folder)")
    args = parser.parse_args()
    out = Path(args.out or tempfile.mkdtemp(prefix="tritex-photo-"))
    photos = [Path(p) for p in args.photos] or [TEXTURES / f"{n}.png"
                                                 for n in ("brick", "grass", "gravel")]
    print("| photo | tiles | wall s | cpu s | target s | edge mean | edge max | band p99 |"
          " mean ratio | std ratio | seam grad | photo grad | tile grad |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for photo in photos:
        for n, target in ((2, 5.0), (4, 20.0)):
            t0, c0 = time.perf_counter(), time.process_time()
            result = exemplar_tiles(photo, conditions=n, tile_size=256, seed=0)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            folder = out / f"{photo.stem}-n{n}"
            result.tileset.save(folder)
            write_png(folder / "contact.png", contact_sheet(result.tileset))
            write_png(folder / "assembled.png", assembled(result.tileset, seed=0))
            fig = json.loads(subprocess.run([sys.executable, str(CHECKER), str(folder)],
                                            capture_output=True, text=True,
                                            check=True).stdout)
            look = photo_figures(result)
            ratios = "/".join(f"{r:.3f}" for r in look["mean_ratio"])
            stds = "/".join(f"{r:.3f}" for r in look["std_ratio"])
            print(f"| {photo.stem} | {fig['tiles']} | {wall:.2f} | {cpu:.2f} | {target:.0f} | "
                  f"{fig['edge_error_mean']:.3f} | {fig['edge_error_max']:.3f} | "
                  f"{fig['band_error_p99']:.3f} | {ratios} | {stds} | "
                  f"{look['seam_gradient']:.2f} | {look['photo_gradient']:.2f} | "
                  f"{look['tile_gradient']:.2f} |")
    print(f"\ntile sets in {out}")


if __name__ == "__main__":
    main()
