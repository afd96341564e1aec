"""Does the tile grid show through? Every preset and shared photo, at each condition count and
seed, measured by the outside checkers (``shared/tools/check_homogeneity.py``: `worst` =
the largest |ratio - 1| of local statistics next to edges and corners over the interior;
``check_tileset.py``: continuity), beside a baseline checkout in the same run.

    .venv/bin/python benchmarks/bench_homogeneity.py [--base /tmp/tritex-base] \\
        [--sets cells fbm gravel ...] [--conditions 2 3 4] [--seeds 4] \\
        [--closeups OUT]

A set named after a shared texture (gravel, grass, brick) is made from that photo; the others
are presets. The photos' rows are followed by their null (random triangles of the photo with no
tiling, the floor of the measure). ``--closeups OUT`` also textures a flat square (edge 0.1),
spot and the bunny with each set at n = 3 and writes the renders' close-ups (base | head) to
OUT/closeup-SET-MESH.png.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"
TOOLS = SHARED / "tools"
PRESETS = ["cells", "scales", "stone", "cracks", "fbm", "turbulence", "marble", "lava"]
PHOTOS = ["gravel", "grass"]
CLOSEUP_MESHES = {"plane": 0.1, "spot": 0.03, "stanford-bunny": 0.03}


def run(checkout: Path, *args) -> subprocess.CompletedProcess:
    """``python -m tritex.cli ARGS`` from ``checkout``'s sources."""
    env = dict(os.environ, PYTHONPATH=str(checkout.resolve() / "src"))
    return subprocess.run([sys.executable, "-m", "tritex.cli", *map(str, args)], env=env,
                          capture_output=True, text=True)


def outside(tool: str, *args) -> dict:
    proc = subprocess.run([sys.executable, str(TOOLS / tool), *map(str, args)],
                          capture_output=True, text=True, check=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def tile_args(name: str, n: int, seed: int, out: Path) -> list:
    photo = SHARED / "data" / "textures" / f"{name}.png"
    source = ["--from-image", photo] if photo.exists() else ["--preset", name]
    return ["tiles", *source, "--conditions", n, "--seed", seed, "-o", out]


def largest(fig: dict) -> str:
    """The largest departure, as ``region_stat ratio``."""
    keys = [k for k in fig if k.split("_")[0] in ("edge", "corner") and not k.endswith("noise")]
    k = max(keys, key=lambda k: abs(fig[k] - 1.0))
    return f"{k} {fig[k]:.3f}"


def measure(checkout: Path, name: str, n: int, seed: int, tmp: Path) -> tuple:
    out = tmp / f"{checkout.name}-{name}-{n}-{seed}"
    t0 = time.perf_counter()
    proc = run(checkout, *tile_args(name, n, seed, out))
    wall = time.perf_counter() - t0
    if proc.returncode:
        return None, proc.stderr.strip().splitlines()[-1:], wall
    return outside("check_homogeneity.py", out), outside("check_tileset.py", out), wall


def row(label: str, name: str, n: int, seed: int, result) -> str:
    fig, cont, wall = result
    if fig is None:
        return f"{label:5s} {name:10s} {n:2d} {seed:4d}  failed: {cont}"
    cont_txt = f"{cont.get('edge_error_mean', 0):6.2f} {cont.get('edge_error_max', 0):6.2f}"
    return (f"{label:5s} {name:10s} {n:2d} {seed:4d} {fig['worst']:7.3f}  "
            f"{largest(fig):24s} {cont_txt} {wall:7.1f}")


def closeups(checkouts: dict, sets: list, out: Path, tmp: Path) -> None:
    """Close-ups of each set at n = 3 on the flat square, spot and the bunny, base | head."""
    import numpy as np
    from PIL import Image

    plane = tmp / "plane.obj"
    subprocess.run([sys.executable, str(TOOLS / "check_periodicity.py"), "--make-plane",
                    str(plane), "64"], check=True, capture_output=True)
    out.mkdir(parents=True, exist_ok=True)
    head = checkouts["head"]
    for name in sets:
        for mesh, scale in CLOSEUP_MESHES.items():
            path = plane if mesh == "plane" else SHARED / "data" / "meshes" / f"{mesh}.obj"
            panels = []
            for label, checkout in checkouts.items():
                ts = tmp / f"close-{label}-{name}"
                if not ts.exists():
                    run(checkout, *tile_args(name, 3, 0, ts))
                png = tmp / f"close-{label}-{name}-{mesh}.png"
                size = ["--edge-length", scale] if mesh == "plane" else ["--scale", scale]
                run(head, "texture", path, *size, "--tiles", ts, "-o",
                    tmp / f"{label}-{name}-{mesh}.glb", "--render", png, "-q")
                sheet = np.asarray(Image.open(png).convert("RGB"))
                panels.append(sheet[:, sheet.shape[0]:])  # the close-up beside the four views
            Image.fromarray(np.hstack(panels)).save(out / f"closeup-{name}-{mesh}.png")
            print(f"wrote {out / f'closeup-{name}-{mesh}.png'}", flush=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", type=Path, help="a baseline checkout (git worktree)")
    ap.add_argument("--sets", nargs="+", default=PRESETS + PHOTOS)
    ap.add_argument("--conditions", nargs="+", type=int, default=[2, 3, 4])
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--closeups", type=Path)
    args = ap.parse_args()
    checkouts = {"head": ROOT} if args.base is None else {"base": args.base, "head": ROOT}
    print(f"{'code':5s} {'set':10s} {'n':>2s} {'seed':>4s} {'worst':>7s}  "
          f"{'largest departure':24s} {'cont':>6s} {'max':>6s} {'wall s':>7s}")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for name in args.sets:
            for n in args.conditions:
                for seed in range(args.seeds):
                    for label, checkout in checkouts.items():
                        print(row(label, name, n, seed, measure(checkout, name, n, seed, tmp)),
                              flush=True)
            photo = SHARED / "data" / "textures" / f"{name}.png"
            if photo.exists():
                null = outside("check_homogeneity.py", "--null", photo, 24)
                print(f"null  {name:10s} {'':2s} {'':4s} {null['worst']:7.3f}  {largest(null)}")
        if args.closeups:
            closeups(checkouts, args.sets, args.closeups, tmp)
    return 0


if __name__ == "__main__":
    sys.exit(main())
