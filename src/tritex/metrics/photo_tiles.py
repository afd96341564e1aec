"""Figures of tile sets made from photos: colour statistics against the photos, seam
gradients, and each material's share of the tiles."""

from __future__ import annotations

import numpy as np

from ..tiles.frames import CORNERS, EDGE_NORMAL, SQRT3_2
from ..tiles.graphcut import seam_mask


def photo_figures(result) -> dict:
    """A photo tile set's figures (``result`` from :func:`tritex.tiles.exemplar.exemplar_tiles`):
    colour statistics and seam gradients.

    Returns
    -------
    dict
        ``mean_ratio`` and ``std_ratio`` (c,): tiles' per-channel mean and standard deviation
        over the photo's; ``seam_gradient``: mean gradient magnitude (0-255 per pixel) at
        seam pixels inside tiles; ``photo_gradient`` and ``tile_gradient``: the same over the
        whole photo and over every tile pixel; ``seam_pixels``.
    """
    ts = result.tileset
    atlas = ts.atlas.astype(np.float64)
    photo = result.photo.image * 255.0
    inner = inside_tiles(ts)
    c = photo.shape[2]
    tiles = atlas[..., :c][inner]
    inner_labels = np.where(inner, result.labels, -1) + (result.tile_index + 1) * 16
    seams = seam_mask(inner_labels, inner) & inner
    grad_atlas = _gradient(atlas[..., :c])
    return {
        "mean_ratio": (tiles.mean(axis=0) / photo.reshape(-1, c).mean(axis=0)).tolist(),
        "std_ratio": (tiles.std(axis=0) / photo.reshape(-1, c).std(axis=0)).tolist(),
        "seam_gradient": float(grad_atlas[seams].mean()) if seams.any() else 0.0,
        "photo_gradient": float(_gradient(photo).mean()),
        "tile_gradient": float(grad_atlas[inner].mean()),
        "seam_pixels": int(seams.sum()),
    }


def inside_tiles(ts) -> np.ndarray:
    """(h, w) bool: atlas pixels whose centres lie inside a tile, one pixel in from its edges."""
    h, w = ts.atlas.shape[:2]
    out = np.zeros((h, w), dtype=bool)
    for corners in ts.corners_px:
        lo = np.floor(corners.min(axis=0)).astype(int)
        hi = np.ceil(corners.max(axis=0)).astype(int)
        ys, xs = np.mgrid[lo[1]:hi[1], lo[0]:hi[0]]
        px = np.column_stack([xs.ravel() + 0.5, ys.ravel() + 0.5])
        c = np.asarray(corners)
        ex = c[1] - c[0]
        ey = (c[2] - c[0] - 0.5 * ex) / SQRT3_2
        pts = np.linalg.solve(np.stack([ex, ey]).T, (px - c[0]).T).T
        margin = 1.5 / ts.tile_size_px
        keep = np.all([(pts - CORNERS[i]) @ EDGE_NORMAL[i] >= margin for i in range(3)], axis=0)
        out[ys.ravel()[keep], xs.ravel()[keep]] = True
    return out


def _gradient(img) -> np.ndarray:
    """(h, w) float64 gradient magnitude (central differences, Euclidean over channels)."""
    gy, gx = np.gradient(np.asarray(img, dtype=np.float64), axis=(0, 1))
    return np.sqrt((gx**2 + gy**2).sum(axis=-1))


def material_figures(result) -> list:
    """Per tile of a photo material set (``result`` from
    :func:`tritex.tiles.exemplar_materials.material_tiles`): its corner materials, the share of
    its pixels from each material's photo, and for a tile of one material its per-channel mean
    and standard deviation over that photo's.

    Returns
    -------
    list of dict
        ``materials`` (3,) names; ``share`` {name: fraction}; for one-material tiles also
        ``mean_ratio`` and ``std_ratio`` (c,).
    """
    ts = result.tileset
    inner = inside_tiles(ts)
    atlas = ts.atlas.astype(np.float64)
    names = ts.conditions.materials
    out = []
    for k in range(len(ts)):
        sel = inner & (result.tile_index == k)
        shown = result.material[sel]
        fig = {"materials": [names[m] for m in ts.corner_materials[k]],
               "share": {n: float((shown == m).mean()) for m, n in enumerate(names)}}
        mats = np.unique(ts.corner_materials[k])
        if len(mats) == 1:
            photo = result.photos[mats[0]].photo.image * 255.0
            c = photo.shape[2]
            ref = photo.reshape(-1, c)
            pix = atlas[..., :c][sel]
            fig["mean_ratio"] = (pix.mean(axis=0) / ref.mean(axis=0)).tolist()
            fig["std_ratio"] = (pix.std(axis=0) / ref.std(axis=0)).tolist()
        out.append(fig)
    return out
