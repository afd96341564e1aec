"""Read and write tile sets as folders: ``tileset.json`` and its atlas image
(shared/DESIGN.md section 3)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..errors import TileSetError
from ..io_atomic import atomic_path, write_json_atomic
from .conditions import ConditionSet
from .tileset import TileSet

FORMAT = "tritex-tileset/1"
ATLAS_NAME = "atlas.png"


def save_tileset(tileset: TileSet, folder) -> Path:
    """Write ``tileset.json`` and ``atlas.png`` into ``folder`` (created if needed), each
    atomically.

    Returns
    -------
    Path
        The ``tileset.json`` written.
    """
    folder = Path(folder)
    write_png(folder / ATLAS_NAME, tileset.atlas)
    spec = {
        "format": FORMAT,
        "tile_size_px": int(tileset.tile_size_px),
        "conditions": tileset.conditions.to_json(),
        "materials": list(tileset.conditions.materials),
        "tiles": [
            {
                "id": k,
                "image": ATLAS_NAME,
                "corners_px": np.round(tileset.corners_px[k], 6).tolist(),
                "signature": tileset.signatures[k].tolist(),
                "corner_materials": tileset.corner_materials[k].tolist(),
            }
            for k in range(len(tileset))
        ],
        "gutter_px": int(tileset.gutter_px),
        "generator": tileset.generator,
    }
    write_json_atomic(folder / "tileset.json", spec)
    return folder / "tileset.json"


def load_tileset(folder) -> TileSet:
    """Read a tile set folder written by :func:`save_tileset` or by hand to the same format.

    All tiles must live in one image (the atlas). Signatures are checked against the
    conditions and corner materials recomputed from them.

    Raises
    ------
    TileSetError
        A missing or malformed ``tileset.json`` or image.
    """
    from PIL import Image

    folder = Path(folder)
    path = folder / "tileset.json"
    try:
        spec = json.loads(path.read_text())
    except FileNotFoundError:
        raise TileSetError(f"no tileset.json in '{folder}': give a tile set folder") from None
    except json.JSONDecodeError as exc:
        raise TileSetError(f"'{path}' is not valid JSON ({exc})") from None
    if spec.get("format") != FORMAT:
        raise TileSetError(f"'{path}' has format '{spec.get('format')}', expected '{FORMAT}'")
    try:
        cs = ConditionSet.from_json(spec["conditions"], spec.get("materials", ["default"]))
        tiles = spec["tiles"]
        images = {t["image"] for t in tiles}
        corners = np.array([t["corners_px"] for t in tiles], dtype=np.float64).reshape(-1, 3, 2)
        sigs = np.array([t["signature"] for t in tiles], dtype=np.int64).reshape(-1, 3)
        tile_size, gutter = int(spec["tile_size_px"]), int(spec.get("gutter_px", 0))
    except (KeyError, TypeError, ValueError) as exc:
        raise TileSetError(f"'{path}' is malformed: {exc!r}") from None
    if len(images) != 1:
        raise TileSetError(f"'{path}' uses {len(images)} images; tritex needs one atlas")
    image_path = folder / images.pop()
    try:
        atlas = np.asarray(Image.open(image_path).convert("RGB"))
    except OSError as exc:
        raise TileSetError(f"cannot read the atlas '{image_path}': {exc}") from None
    mats = np.stack([cs.corner_materials(s) for s in sigs]) if len(sigs) else sigs
    return TileSet(cs, atlas, corners, sigs, mats, tile_size, gutter, spec.get("generator", {}))


def write_png(path, image) -> None:
    """Write an (h, w, 3) uint8 image as PNG, atomically."""
    from PIL import Image

    with atomic_path(path) as tmp:
        Image.fromarray(np.asarray(image, dtype=np.uint8)).save(tmp, format="PNG")
