"""Forest in the valleys, bare ground on steep slopes and peaks (the paper's Figure 5).

    .venv/bin/python examples/01_terrain_materials.py [OUT_DIR]

Makes a fractal height field (y up), textures it with two node materials placed by a rule over
height and slope, and writes terrain.obj, terrain.glb, terrain.png and terrain.report.json.
The same from the command line, on the .obj it writes:

    tritex texture OUT/terrain.obj --materials forest=scales,ground=stone \\
        --material-map "ground: slope > 35 or height > 0.7; forest: else" -o OUT/terrain.glb
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

import tritex

RULE = "ground: slope > 35 or height > 0.7; forest: else"


def fractal_terrain(n: int = 96, seed: int = 0):
    """(v, 3) vertices and (f, 3) faces of an n x n height field over [0, 1]^2 in x-z."""
    from scipy.ndimage import zoom

    rng = np.random.default_rng(seed)
    h = np.zeros((n, n))
    for octave in range(5):
        cells = 3 * 2**octave
        coarse = rng.standard_normal((cells + 1, cells + 1))
        h += zoom(coarse, n / (cells + 1), order=3)[:n, :n] * 0.5**octave
    h = 0.28 * (h - h.min()) / np.ptp(h)
    x, z = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    v = np.stack([x.ravel(), h.ravel(), z.ravel()], axis=1)
    i = np.arange(n * (n - 1)).reshape(n - 1, n)[:, : n - 1].ravel()
    f = np.r_[np.stack([i, i + n, i + 1], 1), np.stack([i + 1, i + n, i + n + 1], 1)]
    return v, f


def main(out: Path) -> dict:
    import trimesh

    out.mkdir(parents=True, exist_ok=True)
    v, f = fractal_terrain()
    trimesh.Trimesh(v, f, process=False).export(out / "terrain.obj")
    result = tritex.texture(out / "terrain.obj", scale=0.02, conditions=1,
                            materials={"forest": "scales", "ground": "stone"},
                            material_map=RULE)
    result.save(out / "terrain.glb")
    result.render(out / "terrain.png", size=480, views=("oblique", "top"))
    (out / "terrain.report.json").write_text(json.dumps(result.report, indent=2))
    return result.report


if __name__ == "__main__":
    report = main(Path(sys.argv[1] if len(sys.argv) > 1 else "out/terrain"))
    print(json.dumps({"materials": report["materials"], "seams": report["seams"]}, indent=2))
