"""Boundary patches with their sides on the input's boundary left free: a least-squares
conformal map (LSCM, Lévy et al. 2002) kept inside the tile by an active set.

A texture edge on the input's boundary is the side of one patch only, so no neighbour needs it
on its tile edge by arc length (shared/DESIGN.md section 1, step 5, is about agreement across
shared sides). Fixing it there anyway is what makes boundary patches the tail of the
distortion: the boundary between two texture vertices wiggles (toes, a snout, a scan's holes),
and a fixed boundary leaves a patch as distorted as the flat triangle with its side lengths
(:mod:`~tritex.surface.uv.harmonic`), which a free side need not be. Here the shared sides and
every corner stay exactly where :mod:`~tritex.surface.uv.boundary` puts them (so seams are
unchanged), but for a corner between two free sides, which is in no other patch (a boundary
vertex with one texture triangle, a toe's tip), and the other vertices of each boundary patch
minimise the
conformal energy, twice: with the free side's points free, and with them on their tile edge's
line, free to slide along it. In both, a free point that leaves the tile is put on the line of
the edge it crossed and the patches solved again. Each patch keeps, of the arc-length map and
these two, the one with the least area-weighted mean conformal distortion among those that flip
no face and keep every UV in the tile (the atlas holds no texels of this tile beyond its edges).
Both maps are tried because the free one alone folds some patches that the sliding one maps
(docs/decisions.md, free sides).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numba import njit

from ... import tolerances as tol
from ...mesh.topology import csr_rows, grouped, index_of
from ...metrics.distortion import face_distortion
from ..cut.patch_mesh import PatchMesh
from .boundary import TILE_CORNERS, BoundaryUV, SideParameters, tile_edge_distance
from .harmonic import solve_by_blocks
from .options import UVOptions


def conformal_gradients(vertices: np.ndarray, faces: np.ndarray) -> tuple:
    """Per face, in its own plane (corner 0 at the origin, side 0 along x, counter-clockwise),
    the x and y derivatives of the linear function that is 1 at each corner and 0 at the
    others, times the square root of the face's area.

    The least-squares conformal energy of a piecewise-linear map ``(u, v)`` is then the sum
    over faces of ``(u_x - v_y)^2 + (u_y + v_x)^2``, with ``u_x = dx @ u`` over the face's
    corners and so on: zero exactly where the map is a similarity that keeps orientation.

    Parameters
    ----------
    vertices : (v, 3) float64
    faces : (f, 3) int64

    Returns
    -------
    dx, dy : (f, 3) float64
    """
    p = vertices[faces]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    l1 = np.linalg.norm(e1, axis=1)
    x2 = np.einsum("ij,ij->i", e1, e2) / l1
    y2 = np.linalg.norm(np.cross(e1, e2), axis=1) / l1
    root_area = np.sqrt(0.5 * l1 * y2)[:, None]
    zero = np.zeros_like(l1)
    dx = np.stack([-1.0 / l1, 1.0 / l1, zero], axis=1) * root_area
    dy = np.stack([(x2 - l1) / (l1 * y2), -x2 / (l1 * y2), 1.0 / y2], axis=1) * root_area
    return dx, dy


def free_side_uv(mesh: PatchMesh, uv, free, sides: SideParameters, triangle_edges,
                 boundary: BoundaryUV, options: UVOptions = UVOptions()) -> np.ndarray:
    """``uv`` with the patches that have a free side remapped by LSCM where that is better.

    Parameters
    ----------
    mesh : PatchMesh
        The cut surface and each face's patch.
    uv : (f, 3, 2) float64
        Per-corner tile-space UV with every side fixed at its parameters (the mean-value map).
    free : (t, 3) bool
        Patch sides on the input's boundary.
    sides : SideParameters
    triangle_edges : (t, 3) int64
        Texture edge of each patch side.
    boundary : BoundaryUV
        From :func:`tritex.surface.uv.boundary.boundary_uv`.
    options : UVOptions
        The solves of the conformal maps.

    Returns
    -------
    (f, 3, 2) float64
        Equal to ``uv`` on every patch without a free side and on every shared side.
    """
    vertices, faces, face_patch = mesh.vertices, mesh.faces, mesh.face_patch
    nv = len(vertices)
    in_free = np.flatnonzero(free.any(axis=1)[face_patch])
    if len(in_free) == 0:
        return uv
    sub_faces = faces[in_free]
    point_key, corner = np.unique(face_patch[in_free, None] * nv + sub_faces, return_inverse=True)
    corner = corner.reshape(-1, 3)
    at = index_of(boundary.key, point_key, presorted=True)
    free_key, free_edge = free_side_points(sides, free, triangle_edges, nv)
    on = index_of(free_key, point_key, presorted=True)
    side = np.full(len(on), -1, np.int64)  # tile edge of a free point (straight sides have none)
    side[on >= 0] = free_edge[on[on >= 0]]
    fixed_uv = np.where(((at >= 0) & (side < 0))[:, None], boundary.uv[np.maximum(at, 0)], np.nan)
    grad = (*conformal_gradients(vertices, sub_faces), corner)
    patch = point_key // nv
    maps = [uv[in_free]] + [
        _kept_in_tile(grad, fixed_uv, side, start, patch, options)[corner]
        for start in (np.full(len(side), -1), side)
    ]
    best = _best_maps(vertices[sub_faces], maps, face_patch[in_free], len(free))
    out_uv = uv.copy()
    out_uv[in_free] = np.choose(best[face_patch[in_free]][:, None, None], maps)
    return out_uv


def free_side_points(sides: SideParameters, free, triangle_edges, nv):
    """Points of free sides, their ends excluded: sorted ``patch * nv + vertex`` keys (k,)
    int64 and the tile edge (k,) int64 of the side each lies on."""
    patch, j = np.nonzero(free)
    e = triangle_edges[patch, j]
    row = np.repeat(np.arange(len(e)), np.diff(sides.ptr)[e])
    idx = csr_rows(sides.ptr, e)
    inner = (idx > sides.ptr[e][row]) & (idx < sides.ptr[e + 1][row] - 1)
    row, idx = row[inner], idx[inner]
    key = patch[row] * nv + sides.node[idx]
    edge = j[row]
    # A corner between two free sides is in no other patch (a boundary vertex with one
    # triangle: a toe's tip): it is free too.
    p, c = np.nonzero(free & free[:, [2, 0, 1]])
    if len(p):
        a, b = triangle_edges[p, c], triangle_edges[p, (c + 2) % 3]
        ends_a = np.stack([sides.node[sides.ptr[a]], sides.node[sides.ptr[a + 1] - 1]], 1)
        ends_b = np.stack([sides.node[sides.ptr[b]], sides.node[sides.ptr[b + 1] - 1]], 1)
        shared = np.where((ends_a[:, :1] == ends_b).any(axis=1), ends_a[:, 0], ends_a[:, 1])
        key = np.r_[key, p * nv + shared]
        edge = np.r_[edge, c]
    order = np.argsort(key)
    return key[order], edge[order]


def _kept_in_tile(grad, fixed_uv, side, edge, patch, options: UVOptions) -> np.ndarray:
    """(n, 2) float64 points of the conformal map, free points (``side >= 0``) starting on the
    line of tile edge ``edge`` (or free where -1): one that leaves the tile is put on the line
    of the edge it crossed and the map solved again, up to ``options.free_side_solves`` times."""
    edge = edge.copy()
    for _ in range(options.free_side_solves):
        points = conformal_points(grad, fixed_uv, edge, patch, options)
        dist = tile_edge_distance(points)
        out = (side >= 0) & (edge < 0) & (dist.min(axis=1) < -tol.FREE_SIDE_OUTSIDE)
        if not out.any():
            break
        edge[out] = np.argmin(dist[out], axis=1)
    return points


def conformal_points(grad: tuple, fixed_uv: np.ndarray, edge: np.ndarray,
                     patch: np.ndarray, options: UVOptions = UVOptions()) -> np.ndarray:
    """Points of the least-squares conformal map with some points fixed and some sliding.

    Parameters
    ----------
    grad : tuple
        ``(dx, dy, corner)``: :func:`conformal_gradients` of the faces, (f, 3) float64 each, and
        the point of each face corner, (f, 3) int64.
    fixed_uv : (n, 2) float64
        Where a point is fixed; NaN rows are not.
    edge : (n,) int64
        For a point that is not fixed, the tile edge whose line it slides on, or -1 (free).
    patch : (n,) int64
        Patch of each point, non-decreasing (each patch is solved on its own).
    options : UVOptions
        How the system is split into solves.

    Returns
    -------
    (n, 2) float64
        ``uv = B x + offset``, two unknowns per free point and one (the parameter along the
        edge) per sliding point, numbered point by point so that patches stay contiguous.
    """
    dx, dy, corner = grad
    n = len(fixed_uv)
    fixed = ~np.isnan(fixed_uv[:, 0])
    slides = ~fixed & (edge >= 0)
    width = np.where(fixed, 0, np.where(slides, 1, 2))
    first = np.r_[0, np.cumsum(width)][:-1]
    start = TILE_CORNERS[np.maximum(edge, 0)]
    along = np.where(slides[:, None], TILE_CORNERS[(np.maximum(edge, 0) + 1) % 3] - start, 0.0)
    offset = np.where(fixed[:, None], fixed_uv, np.where(slides[:, None], start, 0.0))
    ptr, order = grouped(corner.ravel(), n)
    A, rhs = normal_equations(dx, dy, corner, width, first, along, offset, ptr, order)
    x = solve_by_blocks(A, rhs[:, None], np.repeat(patch, width), options)
    uv = offset.copy()
    free, slide = width == 2, width == 1
    uv[free] += x[first[free][:, None] + np.arange(2), 0]
    uv[slide] += x[first[slide], 0][:, None] * along[slide]
    return uv


def normal_equations(dx, dy, corner, width, first, along, offset, ptr, order):
    """The normal equations ``A x = rhs`` of the conformal energy in the reduced unknowns of
    :func:`conformal_points`, assembled face by face (numba): ``A`` (m, m) float64 CSC,
    symmetric, one entry per pair of unknowns that share a face; ``rhs`` (m,) float64.

    ``ptr``, ``order`` group the face corners by point (:func:`~tritex.mesh.topology.grouped`).
    (Face by face, not as a residual matrix multiplied out, which was the slow part.)
    """
    m = int(width.sum())
    indptr, indices, data, rhs = _normal_kernel(
        dx, dy, corner, width, first, along, offset, ptr, order, m)
    return sp.csc_matrix((data, indices, indptr), shape=(m, m)), rhs


@njit(cache=True)
def _normal_kernel(dx, dy, corner, width, first, along, offset, ptr, order, m):
    nbr_ptr, nbr = _neighbours(corner, len(width), ptr, order)
    indptr, indices = _row_layout(nbr_ptr, nbr, width, first, m)
    data = np.zeros(indptr[m], np.float64)
    rhs = np.zeros(m, np.float64)
    coef = np.zeros((3, 2, 2))  # corner, unknown, residual row
    for i in range(len(order)):  # faces in point order: neighbouring rows, fewer cache misses
        if order[i] % 3:
            continue
        f = order[i] // 3
        r0, r1 = _face_coefficients(f, dx, dy, corner, width, along, offset, coef)
        _add_face(f, corner, (nbr_ptr, nbr, width, first, indptr), coef, (r0, r1), data, rhs)
    return indptr, indices, data, rhs


@njit(cache=True)
def _neighbours(corner, n, ptr, order):
    """Each point's neighbours (points sharing a face with it, itself included), sorted: point
    numbers and unknown numbers increase together, so rows come out sorted."""
    nbr_ptr = np.zeros(n + 1, np.int64)
    nbr = np.zeros(9 * len(corner), np.int64)  # at most 3 per face corner
    mark = np.full(n, -1, np.int64)
    for p in range(n):
        k = nbr_ptr[p]
        for i in range(ptr[p], ptr[p + 1]):
            f = order[i] // 3
            for c in range(3):
                q = corner[f, c]
                if mark[q] != p:
                    mark[q] = p
                    j = k  # insertion into the sorted run
                    while j > nbr_ptr[p] and nbr[j - 1] > q:
                        nbr[j] = nbr[j - 1]
                        j -= 1
                    nbr[j] = q
                    k += 1
        nbr_ptr[p + 1] = k
    return nbr_ptr, nbr


@njit(cache=True)
def _row_layout(nbr_ptr, nbr, width, first, m):
    """CSC pointers and row indices: unknown j of point p holds, for each neighbour q, q's
    unknowns in order."""
    n = len(width)
    row_len = np.zeros(n, np.int64)
    for p in range(n):
        for i in range(nbr_ptr[p], nbr_ptr[p + 1]):
            row_len[p] += width[nbr[i]]
    indptr = np.zeros(m + 1, np.int64)
    for p in range(n):
        for j in range(width[p]):
            indptr[first[p] + j + 1] = row_len[p]
    for a in range(m):
        indptr[a + 1] += indptr[a]
    indices = np.zeros(indptr[m], np.int64)
    for p in range(n):
        for j in range(width[p]):
            at = indptr[first[p] + j]
            for i in range(nbr_ptr[p], nbr_ptr[p + 1]):
                q = nbr[i]
                for jj in range(width[q]):
                    indices[at] = first[q] + jj
                    at += 1
    return indptr, indices


@njit(cache=True)
def _face_coefficients(f, dx, dy, corner, width, along, offset, coef):
    """Face ``f``'s residual at the fixed offsets and, in ``coef`` (3, 2, 2), how each corner's
    unknowns enter its two residual rows."""
    r0 = 0.0
    r1 = 0.0
    for c in range(3):
        p = corner[f, c]
        ou, ov = offset[p, 0], offset[p, 1]
        r0 += dx[f, c] * ou - dy[f, c] * ov
        r1 += dy[f, c] * ou + dx[f, c] * ov
        if width[p] == 2:  # u enters as (dx, dy), v as (-dy, dx)
            coef[c, 0, 0], coef[c, 0, 1] = dx[f, c], dy[f, c]
            coef[c, 1, 0], coef[c, 1, 1] = -dy[f, c], dx[f, c]
        elif width[p] == 1:  # the parameter t: u = t along[0], v = t along[1]
            ax, ay = along[p, 0], along[p, 1]
            coef[c, 0, 0] = dx[f, c] * ax - dy[f, c] * ay
            coef[c, 0, 1] = dy[f, c] * ax + dx[f, c] * ay
    return r0, r1


@njit(cache=True)
def _add_face(f, corner, layout, coef, residual, data, rhs):
    """Add face ``f``'s normal-equation terms to ``data`` and ``rhs``."""
    nbr_ptr, nbr, width, first, indptr = layout
    r0, r1 = residual
    slot = np.zeros(3, np.int64)
    for c in range(3):
        p = corner[f, c]
        if width[p] == 0:
            continue
        for cc in range(3):  # where each corner's unknowns start in p's rows
            q = corner[f, cc]
            slot[cc] = 0
            for k in range(nbr_ptr[p], nbr_ptr[p + 1]):
                if nbr[k] == q:
                    break
                slot[cc] += width[nbr[k]]
        for j in range(width[p]):
            a = first[p] + j
            rhs[a] -= coef[c, j, 0] * r0 + coef[c, j, 1] * r1
            for cc in range(3):
                q = corner[f, cc]
                at = indptr[a] + slot[cc]
                for jj in range(width[q]):
                    data[at + jj] += coef[c, j, 0] * coef[cc, jj, 0] + \
                        coef[c, j, 1] * coef[cc, jj, 1]


def _best_maps(positions, maps, face_patch, n_patches) -> np.ndarray:
    """(t,) int64 index, per patch, of the map in ``maps`` (each (f, 3, 2) UV, the first the
    arc-length one) with the least area-weighted mean conformal distortion among those that flip
    no face and stay in the tile; ``positions`` (f, 3, 3) are the faces' corners. Where every
    map flips or leaves the tile, the one that flips fewest faces, then the one that leaves it
    least (a patch of a ragged hole with an interior vertex whose neighbours all lie on one
    free side: 4 flat faces arc-length, 1 free)."""

    faces = np.arange(3 * len(positions)).reshape(-1, 3)
    scores, fallbacks = [], []
    for m in maps:
        d = face_distortion(positions.reshape(-1, 3), faces, m, 1.0)
        flat, outside = uv_face_defects(m)
        bad = flat | (outside > tol.FREE_SIDE_OUTSIDE)
        score = np.bincount(face_patch, d.area * np.where(bad, 0.0, d.conformal), n_patches)
        scores.append(np.where(np.bincount(face_patch, bad, n_patches) > 0, np.inf, score))
        most_out = np.zeros(n_patches)
        np.maximum.at(most_out, face_patch, outside)
        # Outside by under a tile's width, so the count of flat faces decides first.
        fallbacks.append(np.bincount(face_patch, flat, n_patches) + np.clip(most_out, 0.0, 0.5))
    scores = np.stack(scores)
    best = np.argmin(scores, axis=0)
    stuck = ~np.isfinite(scores.min(axis=0))
    best[stuck] = np.argmin(np.stack(fallbacks)[:, stuck], axis=0)
    return best


def uv_face_defects(uv: np.ndarray) -> tuple:
    """``(flat, outside)``: (f,) bool faces of per-corner tile-space ``uv`` (f, 3, 2) with
    doubled area at most ``FLAT_FACE_UV_AREA`` (clockwise or degenerate), and (f,) float64 how
    far the corner farthest outside the tile lies beyond its edge lines (negative inside)."""
    a, b = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    flat = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0] <= tol.FLAT_FACE_UV_AREA
    outside = -tile_edge_distance(uv.reshape(-1, 2)).min(axis=1).reshape(-1, 3).min(axis=1)
    return flat, outside
