"""Seam quality of a textured tiling (shared/DESIGN.md section 5, "Seams"): along every patch
boundary, the colour each side looks up from the real atlas (bilinear, 0-255) and how far apart
the two sides put the same surface point along their tile edges, in atlas pixels."""

from __future__ import annotations

import numpy as np

from .._numba import njit
from ..mesh.topology import index_of

# Parameters along each boundary edge at which both sides are sampled.
_SAMPLES = np.array([0.1, 0.3, 0.5, 0.7, 0.9])


def bilinear(image: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """(k, c) float64 bilinear lookup of ``image`` (h, w, c) at pixel coordinates ``x, y`` (k,)
    (pixel centres at +0.5, clamped at the border like a CLAMP_TO_EDGE sampler)."""
    h, w = image.shape[:2]
    u = np.clip(np.asarray(x, np.float64) - 0.5, 0, w - 1.000001)
    v = np.clip(np.asarray(y, np.float64) - 0.5, 0, h - 1.000001)
    return njit(_bilinear_kernel)(np.ascontiguousarray(image), u, v)


def _bilinear_kernel(image, u, v):
    """Texel by texel: the vectorised lookup made eight (k, c) temporaries."""
    out = np.zeros((len(u), image.shape[2]))
    for i in range(len(u)):
        x0, y0 = int(np.floor(u[i])), int(np.floor(v[i]))
        fx, fy = u[i] - x0, v[i] - y0
        for c in range(image.shape[2]):
            top = image[y0, x0, c] * (1 - fx) + image[y0, x0 + 1, c] * fx
            bottom = image[y0 + 1, x0, c] * (1 - fx) + image[y0 + 1, x0 + 1, c] * fx
            out[i, c] = top * (1 - fy) + bottom * fy
    return out


def boundary_half_edges(faces: np.ndarray, face_patch: np.ndarray):
    """Pairs of face sides that meet across a patch boundary.

    Returns
    -------
    (2, k) int64
        Half-edge ids ``3 * face + side`` of the two faces on each boundary edge, the first
        running the edge from vertex a to b, the second from b to a.
    """
    n = int(faces.max()) + 1
    # Only sides with both ends on vertices of two or more patches can lie on a boundary:
    # matching those alone is 20x less sorting on a large mesh.
    lo = np.full(n, np.iinfo(np.int64).max)
    hi = np.full(n, -1)
    np.minimum.at(lo, faces.ravel(), np.repeat(face_patch, 3))
    np.maximum.at(hi, faces.ravel(), np.repeat(face_patch, 3))
    shared = lo < hi
    directed = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    candidate = np.flatnonzero(shared[directed].all(axis=1))
    directed = directed[candidate]
    twin = index_of(directed[:, 0] * n + directed[:, 1], directed[:, 1] * n + directed[:, 0])
    h = np.flatnonzero((twin > np.arange(len(twin))) & (twin >= 0))
    h, t = candidate[h], candidate[twin[h]]
    across = face_patch[h // 3] != face_patch[t // 3]
    return np.stack([h[across], t[across]])


def seam_figures(faces, face_patch, atlas_uv, tile_uv, atlas, tile_size_px) -> dict:
    """The report's ``seams`` block.

    Parameters
    ----------
    faces : (f, 3) int64
        Output faces over shared vertices.
    face_patch : (f,) int64
    atlas_uv : (f, 3, 2) float64
        Per-corner atlas UV in [0, 1] (v down from the top of the image).
    tile_uv : (f, 3, 2) float64
        Per-corner UV in each patch's tile space (DESIGN.md section 2).
    atlas : (h, w, 3) uint8
    tile_size_px : int

    Returns
    -------
    dict
        ``uv_mismatch_px_max``, ``color_error_mean``, ``color_error_max`` (mean over RGB of the
        absolute difference, 0-255), and ``boundary_edges`` sampled.
    """
    pairs = boundary_half_edges(faces, face_patch)
    if pairs.shape[1] == 0:
        return {"uv_mismatch_px_max": 0.0, "color_error_mean": 0.0, "color_error_max": 0.0,
                "boundary_edges": 0}
    h, w = atlas.shape[:2]
    t = _SAMPLES[None, :, None]

    def along(corner_values, half, reverse):
        f, k = half // 3, half % 3
        a, b = corner_values[f, k], corner_values[f, (k + 1) % 3]
        if reverse:
            a, b = b, a
        return a[:, None] * (1 - t) + b[:, None] * t  # (k, samples, 2)

    ua, ub = along(atlas_uv, pairs[0], False), along(atlas_uv, pairs[1], True)
    ca = bilinear(atlas, ua[..., 0].ravel() * w, ua[..., 1].ravel() * h)
    cb = bilinear(atlas, ub[..., 0].ravel() * w, ub[..., 1].ravel() * h)
    err = np.abs(ca - cb)[:, :3].mean(axis=1)
    ta = _edge_parameter(along(tile_uv, pairs[0], False).reshape(-1, 2))
    tb = _edge_parameter(along(tile_uv, pairs[1], True).reshape(-1, 2))
    mismatch = np.abs(ta - (1.0 - tb)) * tile_size_px
    return {
        "uv_mismatch_px_max": float(mismatch.max()),
        "color_error_mean": float(err.mean()),
        "color_error_max": float(err.max()),
        "boundary_edges": int(pairs.shape[1]),
    }


def _edge_parameter(p: np.ndarray) -> np.ndarray:
    """(k,) float64 parameter along the tile edge nearest to each tile-space point (k, 2):
    0 at the edge's start corner, 1 at its end (edge i runs from corner i to corner i + 1).

    The nearest edge is the one opposite the smallest barycentric coordinate; along it the
    parameter is the end corner's share of the two others.
    """
    w1 = p[:, 0] - p[:, 1] / np.sqrt(3.0)
    w2 = 2.0 * p[:, 1] / np.sqrt(3.0)
    w = np.stack([1.0 - w1 - w2, w1, w2], axis=1)
    edge = (np.argmin(w, axis=1) + 1) % 3
    rows = np.arange(len(p))
    start, end = w[rows, edge], w[rows, (edge + 1) % 3]
    return np.clip(end / np.maximum(start + end, 1e-300), 0.0, 1.0)
