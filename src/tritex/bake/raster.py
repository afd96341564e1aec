"""Which UV triangle owns each texel: the texels whose centre lies in a triangle, and a rim of
texels just outside the charts, each with its barycentric coordinates."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._numba import njit
from ..errors import MeshError

# A UV triangle with less area than this (texels squared) covers no texel centre reliably.
_MIN_AREA_PX = 1e-12
# Bounding-box texels visited over all triangles, in images: more means UVs tiled far
# beyond [0, 1] (each repeat rasterised again).
_MAX_REPEATS = 64


@dataclass(frozen=True, eq=False)
class Raster:
    """Texel ownership of a UV layout.

    Attributes
    ----------
    owner : (h * w,) int32
        Triangle owning each texel (row-major, row 0 at the top), -1 for none.
    bary : (h * w, 2) float32
        Barycentric coordinates 1 and 2 of the texel centre in its owner (coordinate 0 is
        ``1 - b1 - b2``); outside [0, 1] on the rim.
    inside : (h * w,) bool
        The texel centre lies in its owner (False on the rim and where there is no owner).
    overlap_texels : int
        Texels whose centre lies in triangles of two different shells.
    shell_overlaps : (s,) bool
        Shells that share a texel centre with another shell.
    """

    owner: np.ndarray
    bary: np.ndarray
    inside: np.ndarray
    overlap_texels: int
    shell_overlaps: np.ndarray


def rasterize(uv_px: np.ndarray, shell: np.ndarray, n_shells: int, width: int, height: int,
              rim_px: float, name: str = "<mesh>") -> Raster:
    """Rasterise UV triangles at texel centres, wrapping coordinates outside the image.

    Parameters
    ----------
    uv_px : (m, 3, 2) float64
        Corners in texel units (x right, y down; texel ``(i, j)`` has its centre at
        ``(i + 0.5, j + 0.5)``).
    shell : (m,) int64
        UV shell of each triangle, ``0..n_shells-1``.
    n_shells : int
    width, height : int
    rim_px : float
        Texels outside every triangle within this distance of one go to the nearest.
    name : str
        Named in the error for runaway UVs.

    Returns
    -------
    Raster

    Example
    -------
    >>> uv = np.array([[[0, 0], [4, 0], [0, 4]]], float)
    >>> int((rasterize(uv, np.zeros(1, np.int64), 1, 4, 4, 0.0).owner == 0).sum())
    10
    """
    uv_px = np.ascontiguousarray(uv_px, np.float64).reshape(-1, 3, 2)
    lo, hi = uv_px.min(axis=1) - rim_px, uv_px.max(axis=1) + rim_px
    visited = float(np.prod(hi - lo + 1.0, axis=1).sum())
    if visited > _MAX_REPEATS * width * height:
        raise MeshError(
            f"{name}: the UVs repeat the image about {visited / (width * height):.0f} times "
            "(coordinates far outside [0, 1]); lay them out in [0, 1] or bake with --uv auto."
        )
    owner = np.full(width * height, -1, np.int32)
    bary = np.zeros((width * height, 2), np.float32)
    dist = np.full(width * height, np.inf, np.float32)
    flags = np.zeros(max(n_shells, 1), np.bool_)
    shared = np.zeros(width * height, np.bool_)
    njit(_raster_kernel)(uv_px, np.asarray(shell, np.int64), width, height, float(rim_px),
                         owner, bary, dist, flags, shared)
    return Raster(owner, bary, (dist == 0) & (owner >= 0), int(shared.sum()), flags[:n_shells])


def _raster_kernel(uv, shell, w, h, rim, owner, bary, dist, flags, shared):
    """Fill ``owner``, ``bary``, ``dist`` (0 inside), the shell-overlap ``flags`` and the
    texels ``shared`` by two shells."""
    for f in range(uv.shape[0]):
        x0, y0 = uv[f, 0, 0], uv[f, 0, 1]
        ax, ay = uv[f, 1, 0] - x0, uv[f, 1, 1] - y0
        bx, by = uv[f, 2, 0] - x0, uv[f, 2, 1] - y0
        det = ax * by - ay * bx
        if abs(det) < _MIN_AREA_PX:
            continue
        lox = min(x0, x0 + ax, x0 + bx) - rim
        hix = max(x0, x0 + ax, x0 + bx) + rim
        loy = min(y0, y0 + ay, y0 + by) - rim
        hiy = max(y0, y0 + ay, y0 + by) + rim
        inv = 1.0 / det
        for j in range(int(np.ceil(loy - 0.5)), int(np.floor(hiy - 0.5)) + 1):
            row = (j if 0 <= j < h else j % h) * w
            py = j + 0.5 - y0
            for i in range(int(np.ceil(lox - 0.5)), int(np.floor(hix - 0.5)) + 1):
                px = i + 0.5 - x0
                b1 = (px * by - py * bx) * inv
                b2 = (ax * py - ay * px) * inv
                k = row + (i if 0 <= i < w else i % w)
                if b1 >= 0.0 and b2 >= 0.0 and b1 + b2 <= 1.0:
                    if dist[k] > 0.0:
                        owner[k], bary[k, 0], bary[k, 1], dist[k] = f, b1, b2, 0.0
                    elif shell[owner[k]] != shell[f]:
                        flags[shell[owner[k]]] = True
                        flags[shell[f]] = True
                        shared[k] = True
                    continue
                if rim <= 0.0 or dist[k] == 0.0:
                    continue
                d = np.inf  # to the nearest edge (the point is outside)
                for e in range(3):
                    sx, sy = uv[f, e, 0], uv[f, e, 1]
                    dx, dy = uv[f, (e + 1) % 3, 0] - sx, uv[f, (e + 1) % 3, 1] - sy
                    t = ((i + 0.5 - sx) * dx + (j + 0.5 - sy) * dy) / (dx * dx + dy * dy)
                    t = min(1.0, max(0.0, t))
                    ex, ey = i + 0.5 - sx - t * dx, j + 0.5 - sy - t * dy
                    d = min(d, np.sqrt(ex * ex + ey * ey))
                if d <= rim and d < dist[k]:
                    owner[k], bary[k, 0], bary[k, 1], dist[k] = f, b1, b2, d

