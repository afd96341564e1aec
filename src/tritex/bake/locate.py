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


@dataclass(frozen=True, eq=False)
class UVFrames:
    """The user's triangles as affine maps from texels to the surface.

    Attributes
    ----------
    origin, e1, e2 : (m, 3) float64
        Corner 0 and the edges to corners 1 and 2.
    dpdx, dpdy : (m, 3) float64
        Surface motion per texel step right and down; zero where the UV triangle is
        degenerate.
    """

    origin: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    dpdx: np.ndarray
    dpdy: np.ndarray

    def point(self, face, bary):
        """(k, 3) surface points of texels in ``face`` (k,) at ``bary`` (k, 2)."""
        return self.origin[face] + self.e1[face] * bary[:, :1] + self.e2[face] * bary[:, 1:]


def uv_frames(positions, triangles, uv_px) -> UVFrames:
    """The :class:`UVFrames` of triangles ``positions[triangles]`` (m, 3, 3) laid out at
    ``uv_px`` (m, 3, 2) texels."""
    p = positions[triangles]
    origin, e1, e2 = p[:, 0], p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    a, b = uv_px[:, 1] - uv_px[:, 0], uv_px[:, 2] - uv_px[:, 0]
    det = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    inv_det = np.divide(1.0, det, out=np.zeros_like(det), where=np.abs(det) > 1e-12)
    # (b1, b2) = M^-1 (x - x0) with M = [a b] (columns): M^-1 = [[b_y, -b_x], [-a_y, a_x]] / det.
    db1 = np.stack([b[:, 1], -b[:, 0]], axis=1) * inv_det[:, None]  # d b1 / d(x, y)
    db2 = np.stack([-a[:, 1], a[:, 0]], axis=1) * inv_det[:, None]  # d b2 / d(x, y)
    dpdx = e1 * db1[:, :1] + e2 * db2[:, :1]
    dpdy = e1 * db1[:, 1:] + e2 * db2[:, 1:]
    return UVFrames(origin.copy(), e1, e2, dpdx, dpdy)


def closest_cut_face(cut: CutFaces, points: np.ndarray) -> np.ndarray:
    """(k,) int64 cut face nearest each point (libigl, exact)."""
    import igl

    _, face, _ = igl.point_mesh_squared_distance(np.ascontiguousarray(points), cut.vertices,
                                                 cut.faces)
    return np.asarray(face, np.int64).ravel()
