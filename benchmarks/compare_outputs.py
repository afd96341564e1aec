"""Are two checkouts' outputs bit-identical? Textures every shared mesh at each scale with the
``src/`` of each checkout (same interpreter, same packages) and compares the .glb bytes.

    git worktree add /tmp/tritex-base HEAD~1
    .venv/bin/python benchmarks/compare_outputs.py /tmp/tritex-base . [--scales 0.02 0.03 0.05]
        [--meshes spot fandisk ...] [--tiles cells]

Prints one row per (mesh, scale): the two files' sizes, SHA-256 prefixes and ``same`` or
``DIFFERENT``; exits 1 when any pair differs or either run fails.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import subprocess
import sys
import tempfile
from pathlib import Path

SHARED = Path(__file__).resolve().parents[1].parent / "shared"
MESHES = ["spot", "woody", "alligator", "fandisk", "rocker-arm", "stanford-bunny", "armadillo"]


def textured(checkout: Path, mesh: Path, scale: float, tiles: str, out: Path) -> str | None:
    """Run ``tritex texture`` from ``checkout``'s sources; the SHA-256 of the .glb, or None."""
    env = dict(os.environ, PYTHONPATH=str(checkout.resolve() / "src"))
    cmd = [sys.executable, "-m", "tritex.cli", "texture", str(mesh), "--scale", str(scale),
           "--tiles", tiles, "-o", str(out)]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        print(f"  {checkout}: {proc.stderr.strip().splitlines()[-1:]}", file=sys.stderr)
        return None
    return hashlib.sha256(out.read_bytes()).hexdigest()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base", type=Path)
    ap.add_argument("head", type=Path)
    ap.add_argument("--scales", nargs="+", type=float, default=[0.02, 0.03, 0.05])
    ap.add_argument("--meshes", nargs="+", default=MESHES)
    ap.add_argument("--tiles", default="cells")
    args = ap.parse_args()
    differ = 0
    print(f"{'mesh':15s} {'scale':>6s} {'base':>14s} {'head':>14s}  result")
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.meshes:
            mesh = SHARED / "data" / "meshes" / f"{name}.obj"
            for scale in args.scales:
                out = [Path(tmp) / f"{name}-{scale}-{k}.glb" for k in ("base", "head")]
                sums = [textured(c, mesh, scale, args.tiles, o)
                        for c, o in zip((args.base, args.head), out, strict=True)]
                same = sums[0] is not None and sums[0] == sums[1]
                differ += not same
                shown = [(s or "failed")[:14] for s in sums]
                print(f"{name:15s} {scale:6.3f} {shown[0]:>14s} {shown[1]:>14s}  "
                      f"{'same' if same else 'DIFFERENT'}", flush=True)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
