"""Issue 5 figures on every shared mesh: tritex texture at one scale with the default tiles,
each output checked by the outside checker ``shared/tools/check_glb.py`` and the report.

    .venv/bin/python benchmarks/figures_texture.py [--scale 0.03] [--meshes spot ...]

Targets: no face without a patch, no patch without a tile; seam colour error mean <= 1.0 and
max <= 8 (of 255); UV mismatch <= 0.5 atlas px; zero flipped faces; conformal p95 <= 1.5.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SHARED = Path(__file__).resolve().parents[1].parent / "shared"
MESHES = ["spot", "woody", "alligator", "fandisk", "rocker-arm", "stanford-bunny", "armadillo"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scale", type=float, default=0.03)
    ap.add_argument("--meshes", nargs="+", default=MESHES)
    args = ap.parse_args()
    print(f"{'mesh':15s} {'s':>6s} {'nopatch':>7s} {'notile':>6s} {'seam':>5s} {'max':>5s} "
          f"{'chk':>5s} {'chkmax':>6s} {'uv px':>7s} {'flip':>4s} {'conf95':>6s} {'ratio':>5s}")
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.meshes:
            glb, report = Path(tmp) / f"{name}.glb", Path(tmp) / f"{name}.json"
            t0 = time.perf_counter()
            proc = subprocess.run(
                [sys.executable, "-m", "tritex.cli", "-q", "texture",
                 str(SHARED / "data" / "meshes" / f"{name}.obj"), "--scale", str(args.scale),
                 "-o", str(glb), "--report", str(report)], capture_output=True, text=True)
            seconds = time.perf_counter() - t0
            if proc.returncode != 0:
                print(f"{name:15s} failed: {proc.stderr.strip()[:150]}")
                continue
            r = json.loads(report.read_text())
            chk = json.loads(subprocess.run(
                [sys.executable, str(SHARED / "tools" / "check_glb.py"), str(glb)],
                capture_output=True, text=True).stdout)
            print(f"{name:15s} {seconds:6.1f} {r['coverage']['faces_without_patch']:7d} "
                  f"{r['coverage']['patches_without_tile']:6d} "
                  f"{r['seams']['color_error_mean']:5.2f} {r['seams']['color_error_max']:5.2f} "
                  f"{chk['seam_error_mean']:5.2f} {chk['seam_error_max']:6.2f} "
                  f"{r['seams']['uv_mismatch_px_max']:7.1e} {chk['flipped_faces']:4d} "
                  f"{chk['conformal_p95']:6.3f} {r['output']['face_ratio']:5.2f}")


if __name__ == "__main__":
    main()
