"""Continuity of a tile set along whole edges, corner zones included.

The outside checker (``shared/tools/check_tileset.py``) compares the two tiles on every edge
pair that may meet at parameters ``t`` in [0.1, 0.9]. A textured mesh looks its atlas up all
along each patch boundary, corners included, so this measure samples the same pairs over the
whole edge, ``t`` in [0, 1], on the edge and a pixel either side, and reports the corner zones
(within ``TILE_CORNER_ZONE`` of either end) apart from the rest.
"""

from __future__ import annotations

import numpy as np

from ..tiles.frames import CORNERS, EDGE_DIR, EDGE_NORMAL

# Parameters within this distance of either end of an edge form its corner zones.
TILE_CORNER_ZONE = 0.1


def _bilinear(image, px) -> np.ndarray:
    """(n, c) float64 bilinear lookup at pixel positions (n, 2), centres at +0.5, clamped."""
    h, w = image.shape[:2]
    u = np.clip(px[:, 0] - 0.5, 0, w - 1.000001)
    v = np.clip(px[:, 1] - 0.5, 0, h - 1.000001)
    x0, y0 = np.floor(u).astype(np.int64), np.floor(v).astype(np.int64)
    fx, fy = (u - x0)[:, None], (v - y0)[:, None]
    top = image[y0, x0] * (1 - fx) + image[y0, x0 + 1] * fx
    bottom = image[y0 + 1, x0] * (1 - fx) + image[y0 + 1, x0 + 1] * fx
    return top * (1 - fy) + bottom * fy


def edge_errors(ts, t, offsets_px=(0.0, 1.0, -1.0)) -> np.ndarray:
    """Colour differences (0-255) between the two tiles of every edge pair that may meet.

    For tiles ``A, B`` and edges ``i, j`` with complementary labels (``A == B`` included), the
    point at parameter ``t`` along ``A``'s edge ``i``, ``d`` pixels inside ``A``, is the point
    at ``1 - t`` along ``B``'s edge ``j``, ``d`` pixels outside ``B``; both are looked up
    bilinearly in the atlas.

    Parameters
    ----------
    ts : TileSet
    t : (m,) float
        Parameters along the edge.
    offsets_px : sequence of float
        Offsets ``d`` (pixels, positive inside ``A``).

    Returns
    -------
    (p, o, m) float64
        Per edge pair, offset and parameter, the largest channel difference.
    """
    t = np.asarray(t, dtype=np.float64)
    img = ts.atlas[..., :3].astype(np.float64)
    comp = ts.conditions.complement
    size = float(ts.tile_size_px)
    cache = {}

    def colours(tile, edge, d, reverse):
        key = (tile, edge, d, reverse)
        if key not in cache:
            tt = 1.0 - t if reverse else t
            p = CORNERS[edge] + tt[:, None] * EDGE_DIR[edge] + (d / size) * EDGE_NORMAL[edge]
            cache[key] = _bilinear(img, ts.tile_px(tile, p))
        return cache[key]

    out = []
    for a, sa in enumerate(ts.signatures):
        for b, sb in enumerate(ts.signatures):
            for i in range(3):
                for j in range(3):
                    if comp[sa[i]] != sb[j]:
                        continue
                    out.append([np.abs(colours(a, i, d, False)
                                       - colours(b, j, -d, True)).max(axis=1)
                                for d in offsets_px])
    return np.asarray(out)


def edge_figures(ts, samples: int = 201) -> dict:
    """Whole-edge continuity figures of a tile set (0-255).

    Returns
    -------
    dict
        ``corner_max``, ``corner_mean``: over parameters within ``TILE_CORNER_ZONE`` of an end;
        ``middle_max``, ``middle_mean``: over the rest; ``max``, ``mean``: over the whole edge
        (on the edge and one pixel either side).
    """
    t = np.linspace(0.0, 1.0, samples)
    err = edge_errors(ts, t)
    corner = np.minimum(t, 1.0 - t) < TILE_CORNER_ZONE
    return {
        "corner_max": float(err[..., corner].max()),
        "corner_mean": float(err[..., corner].mean()),
        "middle_max": float(err[..., ~corner].max()),
        "middle_mean": float(err[..., ~corner].mean()),
        "max": float(err.max()),
        "mean": float(err.mean()),
    }
