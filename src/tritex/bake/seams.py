"""The seams of a UV layout: mesh edges whose two faces place them differently in the image.

A renderer reads the texture along such an edge twice, once through each face's UVs; the two
reads agree only if the texels under both placements agree (:mod:`.seam_erasure`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Corners closer than this (fraction of the bounding-box diagonal) are one point in 3D: the
# weld a renderer's eye makes, and the one ``shared/tools/check_glb.py`` makes.
_WELD_REL = 1e-7
# UV ends further apart than this (UV units) make the edge a seam.
_SEAM_UV = 1e-9


@dataclass(frozen=True, eq=False)
class SeamEdges:
    """Edge pairs along the UV seams, in texel units (x right, y down, texel ``(i, j)``
    centred at ``(i + 0.5, j + 0.5)``).

    Attributes
    ----------
    a0, a1 : (s, 2) float64
        Side A of each seam edge: its UV ends at the first and the second 3D end.
    b0, b1 : (s, 2) float64
        Side B, the same 3D ends in the same order.
    """

    a0: np.ndarray
    a1: np.ndarray
    b0: np.ndarray
    b1: np.ndarray

    @property
    def count(self) -> int:
        return len(self.a0)


def seam_edges(positions: np.ndarray, triangles: np.ndarray, uv: np.ndarray, width: int,
               height: int) -> SeamEdges:
    """The seam edges of a mesh with per-vertex UVs.

    Corners are welded by position; an edge met by two faces is a seam when the two faces
    give either of its ends different UVs. An edge met by more faces pairs them in turn.
    The UVs are read as a .glb stores them (float32).

    Parameters
    ----------
    positions : (n, 3) float64
    triangles : (m, 3) int64
    uv : (n, 2) float64
        glTF convention (v down).
    width, height : int
        The image, to express the ends in texels.

    Returns
    -------
    SeamEdges

    Example
    -------
    >>> v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    >>> uv = np.array([[0, 0], [.4, 0], [.4, .4], [.6, .6], [1, 1], [.6, 1]])
    >>> seam_edges(v, np.array([[0, 1, 2], [3, 4, 5]]), uv, 10, 10).count
    1
    """
    v = np.asarray(positions, np.float64)
    f = np.asarray(triangles, np.int64)
    diag = float(np.linalg.norm(v.max(axis=0) - v.min(axis=0))) if len(v) else 0.0
    key = np.round(v / max(diag * _WELD_REL, 1e-300)).astype(np.int64)
    _, weld = np.unique(key, axis=0, return_inverse=True)
    wf = weld.ravel()[f]
    face = np.repeat(np.arange(len(f)), 3)
    corner = np.tile(np.arange(3), len(f))
    a, b = wf[face, corner], wf[face, (corner + 1) % 3]
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    order = np.lexsort((hi, lo))
    same = (lo[order][1:] == lo[order][:-1]) & (hi[order][1:] == hi[order][:-1])
    h1, h2 = order[:-1][same], order[1:][same]
    t = np.asarray(uv, np.float32).astype(np.float64) * np.array([width, height], np.float64)

    def ends(h):
        """UV (texels) of half-edge ``h`` at weld ``lo[h]`` and at ``hi[h]``."""
        k = corner[h]
        at_lo = np.where(lo[h] == a[h], k, (k + 1) % 3)
        at_hi = np.where(lo[h] == a[h], (k + 1) % 3, k)
        return t[f[face[h], at_lo]], t[f[face[h], at_hi]]

    a0, a1 = ends(h1)
    b0, b1 = ends(h2)
    scale = np.array([width, height], np.float64) * _SEAM_UV
    seam = (np.abs(a0 - b0) > scale).any(axis=1) | (np.abs(a1 - b1) > scale).any(axis=1)
    return SeamEdges(a0[seam], a1[seam], b0[seam], b1[seam])
