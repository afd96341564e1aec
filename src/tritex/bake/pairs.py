"""Each user triangle paired with the cut faces it may hold texels of, as affine maps of its
barycentric coordinates: to the cut face's and to the atlas. A texel is then located with a
few multiply-adds per candidate instead of a projection in 3D (:mod:`.paint`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class FacePairs:
    """The candidate cut faces of every user triangle.

    With ``B = (1, b1, b2)`` the texel's barycentric coordinates in its user triangle:

    Attributes
    ----------
    start : (m + 1,) int64
        Pairs of user triangle ``f``: ``start[f]:start[f + 1]`` (none when it has no
        validated face, or every candidate is degenerate).
    bary : (p, 2, 3) float64
        Barycentric coordinates 1 and 2 in the pair's cut face: ``bary[p] @ B``.
    atlas : (p, 2, 3) float64
        Atlas pixel position: ``atlas[p] @ B``.
    jac : (p, 2, 2) float64
        Atlas pixels per texel step (column 0 right, column 1 down).
    """

    start: np.ndarray
    bary: np.ndarray
    atlas: np.ndarray
    jac: np.ndarray


def face_pairs(cut, frames, source) -> FacePairs:
    """The :class:`FacePairs` of user triangles ``frames`` (:class:`UVFrames`) over the cut
    faces ``cut`` (:class:`CutFaces`) of their validated faces ``source`` (m,) int64."""
    m = len(source)
    ok = source >= 0
    src = np.where(ok, source, 0)
    count = np.where(ok, cut.start[src + 1] - cut.start[src], 0)
    face = np.repeat(np.arange(m), count)
    rank = np.arange(len(face)) - np.repeat(np.cumsum(count) - count, count)
    o = cut.members[cut.start[src[face]] + rank]
    keep = (cut.gram_inv[o, 0, 0] != 0.0) | (cut.gram_inv[o, 1, 1] != 0.0)
    face, o = face[keep], o[keep]
    g = cut.gram_inv[o]

    def to_bary(v):  # (p, 3) surface motion -> change of the cut face's (s1, s2), (p, 2)
        ab = np.stack([np.einsum("ij,ij->i", v, cut.e1[o]), np.einsum("ij,ij->i", v, cut.e2[o])],
                      axis=1)
        return np.einsum("pij,pj->pi", g, ab)

    s = np.stack([to_bary(frames.origin[face] - cut.origin[o]), to_bary(frames.e1[face]),
                  to_bary(frames.e2[face])], axis=2)  # (p, 2, 3)
    a0 = cut.atlas[o, 0]
    edges = np.stack([cut.atlas[o, 1] - a0, cut.atlas[o, 2] - a0], axis=2)  # (p, 2, 2)
    atlas = np.einsum("pdk,pkj->pdj", edges, s)
    atlas[:, :, 0] += a0
    steps = np.stack([to_bary(frames.dpdx[face]), to_bary(frames.dpdy[face])], axis=2)
    jac = np.einsum("pdk,pka->pda", edges, steps)
    start = np.searchsorted(face, np.arange(m + 1)).astype(np.int64)
    return FacePairs(start, s, atlas, jac)
