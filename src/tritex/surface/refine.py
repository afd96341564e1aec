"""Local refinement of a texture mesh where it is too coarse for the surface: triangles laid
across a thin limb or a sharp fold are split (red-green: 1-to-4 where marked, 1-to-2 or 1-to-3
around them so that no edge is left hanging), new vertices placed on the surface."""

from __future__ import annotations

import numpy as np

from ..mesh.closest import closest_surface_points
from ..mesh.surface_point import surface_positions


def refine_triangles(part, faces, bary, g, on_b, marked):
    """Split the marked texture triangles 1-to-4, and their neighbours as needed.

    Parameters
    ----------
    part : Mesh
        The input surface (one component).
    faces : (k,) int64
    bary : (k, 3) float64
        Texture vertices as surface points of ``part``.
    g : (t, 3) int64
        Texture triangles.
    on_b : (k,) bool
        Boundary vertices; boundary edges are never split (their midpoints would leave the
        input's boundary), so a marked triangle on the boundary is split 1-to-3 or 1-to-2.
    marked : (t,) bool
        Triangles to split.

    Returns
    -------
    faces, bary, g, on_b
        The refined texture mesh; new vertices are the closest surface points to edge midpoints.
    """
    directed = g[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 3, 2)
    edges, inverse = np.unique(np.sort(directed.reshape(-1, 2), axis=1), axis=0, return_inverse=True)
    side_edge = inverse.reshape(-1, 3)
    count = np.bincount(inverse, minlength=len(edges))
    interior = count == 2
    split = np.zeros(len(edges), bool)
    split[side_edge[marked].ravel()] = True
    split &= interior
    # Closure: a triangle with two split sides gets its third too (when it may be split).
    while True:
        n_split = split[side_edge].sum(axis=1)
        grow = side_edge[n_split == 2]
        new = np.zeros(len(edges), bool)
        new[grow.ravel()] = True
        new &= interior & ~split
        if not new.any():
            break
        split |= new
    x = surface_positions(part, faces, bary)
    ids = np.full(len(edges), -1, np.int64)
    ids[split] = len(faces) + np.arange(split.sum())
    mid = 0.5 * (x[edges[split, 0]] + x[edges[split, 1]])
    f_new, b_new, _ = closest_surface_points(part, mid)
    tris = [_split_triangle(tri, ids[side_edge[t]]) for t, tri in enumerate(g)]
    return (
        np.r_[faces, f_new],
        np.vstack([bary, b_new]),
        np.vstack(tris),
        np.r_[on_b, np.zeros(len(f_new), bool)],
    )


def _split_triangle(tri, mids):
    """Triangles replacing ``tri`` (3,) given the new vertex on each side (-1: unsplit)."""
    k = int((mids >= 0).sum())
    if k == 0:
        return tri[None]
    a, b, c = tri
    m0, m1, m2 = mids  # on sides a-b, b-c, c-a
    if k == 3:
        return np.array([[a, m0, m2], [m0, b, m1], [m2, m1, c], [m0, m1, m2]])
    r = int(np.flatnonzero(mids >= 0)[0]) if k == 1 else int(np.flatnonzero(mids < 0)[0])
    # Rotate so that side 0 is the split side (k = 1) or the unsplit one (k = 2).
    a, b, c = np.roll(tri, -r)
    m0, m1, m2 = np.roll(mids, -r)
    if k == 1:
        return np.array([[a, m0, c], [m0, b, c]])
    return np.array([[a, b, m1], [a, m1, m2], [m2, m1, c]])
