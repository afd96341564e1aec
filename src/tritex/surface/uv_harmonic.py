"""Per-patch UV by a mean-value (harmonic-like) map with the boundary fixed on the tile
(shared/DESIGN.md section 1, step 5; Floater 2003).

Mean-value weights are positive, so with each patch boundary mapped monotonically onto the
convex tile the map of every patch is one-to-one (no flipped face), unlike cotangent weights on
the obtuse slivers that cutting leaves. All patches are solved together: their interior
vertices never touch, so the one sparse system is block-diagonal.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve


def mean_value_weights(vertices: np.ndarray, faces: np.ndarray):
    """Mean-value weights of every directed edge of a triangle mesh.

    Parameters
    ----------
    vertices : (v, 3) float64
    faces : (f, 3) int64

    Returns
    -------
    scipy.sparse.csr_matrix
        (v, v) float64, entry ``(i, j)`` = ``(tan(a/2) + tan(b/2)) / |x_i - x_j|`` with ``a``,
        ``b`` the angles at ``i`` of the faces on each side of edge ``ij``.
    """
    rows, cols, vals = [], [], []
    for k in range(3):
        i, j, l = faces[:, k], faces[:, (k + 1) % 3], faces[:, (k + 2) % 3]
        a = vertices[j] - vertices[i]
        b = vertices[l] - vertices[i]
        la = np.linalg.norm(a, axis=1)
        lb = np.linalg.norm(b, axis=1)
        sin = np.linalg.norm(np.cross(a, b), axis=1)
        # tan(alpha / 2) = sin / (1 + cos), written to stay accurate for any angle.
        half_tan = sin / (la * lb + np.einsum("ij,ij->i", a, b))
        rows += [i, i]
        cols += [j, l]
        vals += [half_tan / la, half_tan / lb]
    n = len(vertices)
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(n, n))


def harmonic_uv(vertices, faces, face_patch, is_boundary, bkey, buv) -> np.ndarray:
    """Per-corner tile-space UV of every face, interior by the mean-value map.

    Parameters
    ----------
    vertices : (v, 3) float64
        Output vertices.
    faces : (f, 3) int64
        Output faces.
    face_patch : (f,) int64
        Patch of each face.
    is_boundary : (v,) bool
        Vertices on a patch boundary (their UV is fixed, per patch).
    bkey, buv :
        From :func:`tritex.surface.uv_boundary.boundary_uv`.

    Returns
    -------
    (f, 3, 2) float64
    """
    nv = len(vertices)
    vertex_patch = np.zeros(nv, np.int64)
    vertex_patch[faces.ravel()] = np.repeat(face_patch, 3)
    W = mean_value_weights(vertices, faces).tocoo()
    inner = ~is_boundary
    index = np.cumsum(inner) - 1
    keep = inner[W.row]
    r, c, w = W.row[keep], W.col[keep], W.data[keep]
    to_inner = inner[c]
    n_in = int(inner.sum())
    diag = np.bincount(index[r], weights=w, minlength=n_in)
    A = sp.csc_matrix(
        (np.r_[diag, -w[to_inner]], (np.r_[np.arange(n_in), index[r[to_inner]]],
                                     np.r_[np.arange(n_in), index[c[to_inner]]])),
        shape=(n_in, n_in),
    )
    fixed = ~to_inner
    value = lookup_boundary(bkey, buv, vertex_patch[r[fixed]] * nv + c[fixed])
    rhs = np.zeros((n_in, 2))
    for d in range(2):
        rhs[:, d] = np.bincount(index[r[fixed]], weights=w[fixed] * value[:, d], minlength=n_in)
    solved = spsolve(A, rhs).reshape(n_in, 2) if n_in else np.zeros((0, 2))
    return corner_uv(faces, face_patch, is_boundary, bkey, buv, solved[index[np.arange(nv)]])


def lookup_boundary(bkey, buv, key):
    """(q, 2) float64 boundary UV of each ``patch * n_vertices + vertex`` key."""
    pos = np.searchsorted(bkey, key)
    if len(key) and (pos.max(initial=0) >= len(bkey) or not np.array_equal(bkey[pos], key)):
        raise RuntimeError("a patch boundary vertex has no tile-space position")
    return buv[pos]


def corner_uv(faces, face_patch, is_boundary, bkey, buv, vertex_uv):
    """(f, 3, 2) float64 per-corner UV: the patch's boundary position, else ``vertex_uv``."""
    nv = len(is_boundary)
    uv = vertex_uv[faces].copy()
    on = is_boundary[faces]
    key = (face_patch[:, None] * nv + faces)[on]
    uv[on] = lookup_boundary(bkey, buv, key)
    return uv
