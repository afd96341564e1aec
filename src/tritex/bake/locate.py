"""Where each texel's surface point falls on the cut (tiled) mesh, and its atlas position.

The user's mesh is not the tiled copy: loading welds, drops and splits, and the cut splits
every face a geodesic crosses. Each user face is matched to the validated face under its
centroid; a texel point is then found among the output faces cut from that face
(``Tiling.face_source``), so two sheets close together never exchange texels. A face with no
match (dropped as degenerate, or moved by a repair) has its texels located by a closest-point
query on the cut mesh instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._numba import njit


@dataclass(frozen=True, eq=False)
class CutFaces:
    """The cut mesh's faces prepared for point location: affine frames in 3D and in the atlas.

    Attributes
    ----------
    origin, e1, e2 : (f, 3) float64
        Corner 0 and the two edge vectors of each output face.
    gram_inv : (f, 2, 2) float64
        Inverse Gram matrix of ``(e1, e2)`` (zero for a degenerate face).
    atlas : (f, 3, 2) float64
        Atlas pixel position of each corner (x right, y down).
    start : (g + 1,) int64
    members : (f,) int64
        Output faces of validated face ``k``: ``members[start[k]:start[k + 1]]``.
    vertices : (n, 3) float64
    faces : (f, 3) int64
        The cut mesh itself, for closest-point queries.
    """

    origin: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    gram_inv: np.ndarray
    atlas: np.ndarray
    start: np.ndarray
    members: np.ndarray
    vertices: np.ndarray
    faces: np.ndarray

    @staticmethod
    def of(result) -> CutFaces:
        """From a :class:`tritex.Result`: its tiling and its atlas UVs."""
        tiling, tm = result.tiling, result.textured
        q = tiling.vertices[tiling.faces]
        e1, e2 = q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]
        d11, d12, d22 = (np.einsum("ij,ij->i", a, b) for a, b in ((e1, e1), (e1, e2), (e2, e2)))
        det = d11 * d22 - d12 * d12
        ok = det > 1e-30 * np.maximum(d11 * d22, 1e-300)
        inv = np.zeros((len(det), 2, 2))
        safe = np.where(ok, det, 1.0)
        inv[:, 0, 0], inv[:, 1, 1] = d22 / safe, d11 / safe
        inv[:, 0, 1] = inv[:, 1, 0] = -d12 / safe
        inv[~ok] = 0.0
        h, w = tm.atlas.shape[:2]
        atlas = tm.uv[tm.triangles] * np.array([w, h], np.float64)
        n_source = int(result.mesh.faces.shape[0])
        order = np.argsort(tiling.face_source, kind="stable")
        start = np.searchsorted(tiling.face_source[order], np.arange(n_source + 1))
        return CutFaces(q[:, 0].copy(), e1, e2, inv, atlas, start.astype(np.int64),
                        order.astype(np.int64), tiling.vertices, tiling.faces)


def match_faces(positions: np.ndarray, triangles: np.ndarray, mesh, match_rel: float):
    """(m,) int64 validated face of each user triangle, -1 where none lies under it.

    Parameters
    ----------
    positions : (n, 3) float64
    triangles : (m, 3) int64
        The user's mesh, in the space of ``mesh``.
    mesh : Mesh
        The validated copy that was tiled (``Result.mesh``).
    match_rel : float
        Largest centroid distance accepted, as a fraction of the bounding-box diagonal.
    """
    from ..mesh.closest import closest_surface_points

    p = positions[triangles]
    faces, _, dist = closest_surface_points(mesh, p.mean(axis=1))
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    parallel = np.abs(np.einsum("ij,ij->i", n, mesh.face_normals[faces])) >= 0.99
    ok = (dist <= match_rel * max(mesh.diagonal, 1e-300)) & parallel
    return np.where(ok, faces, -1).astype(np.int64)


def locate_texels(cut: CutFaces, point, dpdx, dpdy, source):
    """Atlas position and footprint of each texel.

    Parameters
    ----------
    cut : CutFaces
    point : (k, 3) float64
        Texel centres on the user's surface.
    dpdx, dpdy : (k, 3) float64
        Surface motion per texel step right and down (the user face's UV map inverted).
    source : (k,) int64
        Validated face of each texel's user face (:func:`match_faces`), -1 for none.

    Returns
    -------
    centre : (k, 2) float64
        Atlas pixel position of the texel centre.
    jacobian : (k, 2, 2) float64
        Atlas pixels per texel step: column 0 right, column 1 down.
    """
    forced = np.full(len(point), -1, np.int64)
    lost = source < 0
    if lost.any():
        forced[lost] = _closest_cut_face(cut, point[lost])
    kernel = njit(_locate_kernel)
    face, centre, jac = kernel(point, dpdx, dpdy, source, forced, cut.start, cut.members,
                               cut.origin, cut.e1, cut.e2, cut.gram_inv, cut.atlas)
    missed = face < 0  # every candidate degenerate: fall back to the nearest face
    if missed.any():
        idx = np.flatnonzero(missed)
        forced2 = _closest_cut_face(cut, point[idx])
        _, c2, j2 = kernel(point[idx], dpdx[idx], dpdy[idx], np.full(len(idx), -1, np.int64),
                           forced2, cut.start, cut.members, cut.origin, cut.e1, cut.e2,
                           cut.gram_inv, cut.atlas)
        centre[idx], jac[idx] = c2, j2
    return centre, jac


def _closest_cut_face(cut: CutFaces, points: np.ndarray) -> np.ndarray:
    """(k,) int64 cut face nearest each point (libigl, exact)."""
    import igl

    _, face, _ = igl.point_mesh_squared_distance(np.ascontiguousarray(points), cut.vertices,
                                                 cut.faces)
    return np.asarray(face, np.int64).ravel()


def _locate_kernel(point, dpdx, dpdy, source, forced, start, members, origin, e1, e2, ginv,
                   atlas):
    """Per texel: the candidate output face holding the point best (largest smallest
    barycentric coordinate), and the affine atlas position and derivatives it gives."""
    k = point.shape[0]
    face = np.full(k, -1, np.int64)
    centre = np.zeros((k, 2))
    jac = np.zeros((k, 2, 2))
    for t in range(k):
        if forced[t] >= 0:
            lo, hi = 0, 1
        else:
            lo, hi = start[source[t]], start[source[t] + 1]
        best, best_score, s1b, s2b = -1, -np.inf, 0.0, 0.0
        for c in range(lo, hi):
            o = forced[t] if forced[t] >= 0 else members[c]
            if ginv[o, 0, 0] == 0.0 and ginv[o, 1, 1] == 0.0:
                continue
            r0 = point[t, 0] - origin[o, 0]
            r1 = point[t, 1] - origin[o, 1]
            r2 = point[t, 2] - origin[o, 2]
            a = r0 * e1[o, 0] + r1 * e1[o, 1] + r2 * e1[o, 2]
            b = r0 * e2[o, 0] + r1 * e2[o, 1] + r2 * e2[o, 2]
            s1 = ginv[o, 0, 0] * a + ginv[o, 0, 1] * b
            s2 = ginv[o, 1, 0] * a + ginv[o, 1, 1] * b
            score = min(1.0 - s1 - s2, min(s1, s2))
            if score > best_score:
                best, best_score, s1b, s2b = o, score, s1, s2
        if best < 0:
            continue
        o = best
        face[t] = o
        for d in range(2):
            a0 = atlas[o, 0, d]
            a1 = atlas[o, 1, d] - a0
            a2 = atlas[o, 2, d] - a0
            centre[t, d] = a0 + a1 * s1b + a2 * s2b
            for axis in range(2):
                if axis == 0:
                    v0, v1, v2 = dpdx[t, 0], dpdx[t, 1], dpdx[t, 2]
                else:
                    v0, v1, v2 = dpdy[t, 0], dpdy[t, 1], dpdy[t, 2]
                a = v0 * e1[o, 0] + v1 * e1[o, 1] + v2 * e1[o, 2]
                b = v0 * e2[o, 0] + v1 * e2[o, 1] + v2 * e2[o, 2]
                ds1 = ginv[o, 0, 0] * a + ginv[o, 0, 1] * b
                ds2 = ginv[o, 1, 0] * a + ginv[o, 1, 1] * b
                jac[t, d, axis] = a1 * ds1 + a2 * ds2
    return face, centre, jac
