"""Per-patch UV by a mean-value (harmonic-like) map with the boundary fixed on the tile
(shared/DESIGN.md section 1, step 5; Floater 2003).

Mean-value weights are positive, so with each patch boundary mapped monotonically onto the
convex tile the map of every patch is one-to-one (no flipped face), unlike cotangent weights on
the obtuse slivers that cutting leaves. All patches are solved together: their interior
vertices never touch, so the one sparse system is block-diagonal.

Mean-value coordinates reproduce affine maps, and straight sides by arc length are an affine
map's boundary values, so a flat patch maps affinely, which already minimises every polyconvex
conformal energy (MIPS among them) with that boundary. A patch's distortion is therefore its
texture triangle's: the flat triangle with the patch's geodesic side lengths mapped onto the
tile. Other interior maps with the same sides gain little (docs/decisions.md, harmonic); what
lowers the distortion is letting the sides move too: :mod:`~tritex.surface.uv.mips` refines
this map with the shared sides gliding along their tile edges.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve

from ..._numba import njit
from ...mesh.topology import grouped
from ..cut.patch_mesh import PatchMesh
from .boundary import BoundaryUV
from .options import UVOptions


def mean_value_weights(vertices: np.ndarray, faces: np.ndarray, inner: np.ndarray):
    """Mean-value weights of the directed edges out of the ``inner`` vertices, one term per
    face corner (the weight of edge ``ij`` is the sum of its terms).

    Parameters
    ----------
    vertices : (v, 3) float64
    faces : (f, 3) int64
    inner : (v,) bool
        Vertices whose rows are wanted (the others' weights are never computed).

    Returns
    -------
    row, col : (m,) int64
        Directed edge ``row -> col``, ``row`` inner.
    weight : (m,) float64
        ``tan(a/2) / |x_row - x_col|`` with ``a`` the angle at ``row`` of the face the term
        comes from; summed over the two faces of the edge, the mean-value weight
        ``(tan(a/2) + tan(b/2)) / |x_i - x_j|`` (Floater 2003).
    """
    corner = inner[faces]
    return njit(_mean_value_kernel)(vertices, faces, corner, int(corner.sum()))


def _mean_value_kernel(vertices, faces, corner, n_inner_corners):
    """Corner by corner, two terms each, in the order of the three vectorised passes it
    replaced (corner 0 of every face, then 1, then 2: the same sparse matrix)."""
    rows = np.zeros(2 * n_inner_corners, np.int64)
    cols = np.zeros(2 * n_inner_corners, np.int64)
    vals = np.zeros(2 * n_inner_corners)
    out = 0
    for k in range(3):
        # Per pass, all ``i -> j`` terms first, then all ``i -> l``.
        count = 0
        for f in range(len(faces)):
            count += corner[f, k]
        at_j, at_l = out, out + count
        for f in range(len(faces)):
            if not corner[f, k]:
                continue
            i, j, m = faces[f, k], faces[f, (k + 1) % 3], faces[f, (k + 2) % 3]
            ax, ay, az = (vertices[j, 0] - vertices[i, 0], vertices[j, 1] - vertices[i, 1],
                          vertices[j, 2] - vertices[i, 2])
            bx, by, bz = (vertices[m, 0] - vertices[i, 0], vertices[m, 1] - vertices[i, 1],
                          vertices[m, 2] - vertices[i, 2])
            la = np.sqrt(ax * ax + ay * ay + az * az)
            lb = np.sqrt(bx * bx + by * by + bz * bz)
            cx, cy, cz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
            sin = np.sqrt(cx * cx + cy * cy + cz * cz)
            # tan(alpha / 2) = sin / (1 + cos), written to stay accurate for any angle.
            half_tan = sin / (la * lb + ax * bx + ay * by + az * bz)
            rows[at_j], cols[at_j], vals[at_j] = i, j, half_tan / la
            rows[at_l], cols[at_l], vals[at_l] = i, m, half_tan / lb
            at_j += 1
            at_l += 1
        out += 2 * count
    return rows, cols, vals


def harmonic_uv(mesh: PatchMesh, is_boundary, boundary: BoundaryUV,
                options: UVOptions = UVOptions()) -> np.ndarray:
    """Per-corner tile-space UV of every face, interior by the mean-value map.

    Parameters
    ----------
    mesh : PatchMesh
        The cut surface and each face's patch.
    is_boundary : (v,) bool
        Vertices on a patch boundary (their UV is fixed, per patch).
    boundary : BoundaryUV
        From :func:`tritex.surface.uv.boundary.boundary_uv`.
    options : UVOptions
        How the system is split into solves.

    Returns
    -------
    (f, 3, 2) float64
    """
    vertices, faces, face_patch = mesh.vertices, mesh.faces, mesh.face_patch
    nv = len(vertices)
    vertex_patch = np.zeros(nv, np.int64)
    vertex_patch[faces.ravel()] = np.repeat(face_patch, 3)
    inner = ~is_boundary
    r, c, w = mean_value_weights(vertices, faces, inner)
    # Unknowns numbered patch by patch, so that the system's blocks are contiguous.
    inner_vertices = np.flatnonzero(inner)
    n_patches = int(face_patch.max(initial=-1)) + 1
    by_patch = inner_vertices[grouped(vertex_patch[inner_vertices], n_patches)[1]]
    index = np.full(nv, -1, np.int64)
    index[by_patch] = np.arange(len(by_patch))
    to_inner = inner[c]
    n_in = int(inner.sum())
    diag = np.bincount(index[r], weights=w, minlength=n_in)
    A = sp.csc_matrix(
        (np.r_[diag, -w[to_inner]], (np.r_[np.arange(n_in), index[r[to_inner]]],
                                     np.r_[np.arange(n_in), index[c[to_inner]]])),
        shape=(n_in, n_in),
    )
    fixed = ~to_inner
    value = lookup_boundary(boundary, vertex_patch[r[fixed]] * nv + c[fixed], nv)
    rhs = np.zeros((n_in, 2))
    for d in range(2):
        rhs[:, d] = np.bincount(index[r[fixed]], weights=w[fixed] * value[:, d], minlength=n_in)
    solved = solve_by_blocks(A, rhs, vertex_patch[by_patch], options)
    return corner_uv(mesh, is_boundary, boundary, solved[index])


def solve_by_blocks(A, rhs, patch_of_row, options: UVOptions = UVOptions()) -> np.ndarray:
    """(k, m) float64 solution of the block-diagonal ``A x = rhs`` (``rhs`` (k, m) float64), one
    factorisation per run of whole patches of about ``options.block_unknowns`` unknowns (rows
    sorted by ``patch_of_row``), ``solve_threads`` at a time, so that a large mesh never needs
    one factorisation of everything."""
    n = len(patch_of_row)
    if n == 0:
        return np.zeros_like(rhs)
    starts = np.flatnonzero(np.r_[True, patch_of_row[1:] != patch_of_row[:-1]])
    at = np.searchsorted(starts, np.arange(0, n, options.block_unknowns))
    cuts = np.unique(starts[np.minimum(at, len(starts) - 1)])  # each at a patch's first row
    bounds = np.r_[cuts, n]
    out = np.zeros_like(rhs)

    def solve(ab):
        a, b = ab
        out[a:b] = spsolve(A[a:b, a:b], rhs[a:b]).reshape(b - a, -1)

    from concurrent.futures import ThreadPoolExecutor

    runs = list(zip(bounds[:-1].tolist(), bounds[1:].tolist(), strict=True))
    # SuperLU lets go of the GIL: two runs at once take 0.6 of the time on 2 cores.
    with ThreadPoolExecutor(min(options.solve_threads, len(runs))) as pool:
        list(pool.map(solve, runs))
    return out


def lookup_boundary(boundary: BoundaryUV, key, n_vertices: int):
    """(q, 2) float64 boundary UV of each ``patch * n_vertices + vertex`` key.

    Each query scans its vertex's few entries (a vertex lies on a handful of patches): a fifth
    of the time of a binary search through every key, for the millions of corners of a large
    mesh.
    """
    bkey = boundary.key
    ptr, entry = grouped(bkey % n_vertices, n_vertices)
    pos = njit(_lookup_kernel)(ptr, entry, bkey, np.asarray(key, np.int64), n_vertices)
    if (pos < 0).any():
        raise RuntimeError("a patch boundary vertex has no tile-space position")
    return boundary.uv[pos]


def _lookup_kernel(ptr, entry, bkey, key, n_vertices):
    out = np.full(len(key), -1, np.int64)
    for i in range(len(key)):
        v = key[i] % n_vertices
        for j in range(ptr[v], ptr[v + 1]):
            if bkey[entry[j]] == key[i]:
                out[i] = entry[j]
                break
    return out


def corner_uv(mesh: PatchMesh, is_boundary, boundary: BoundaryUV, vertex_uv):
    """(f, 3, 2) float64 per-corner UV: the patch's boundary position, else ``vertex_uv``."""
    faces, face_patch = mesh.faces, mesh.face_patch
    nv = len(is_boundary)
    uv = vertex_uv[faces].copy()
    on = is_boundary[faces]
    key = (face_patch[:, None] * nv + faces)[on]
    uv[on] = lookup_boundary(boundary, key, nv)
    return uv
