"""Exact closest points on a mesh, as surface points."""

from __future__ import annotations

import numpy as np


def closest_surface_points(mesh, points: np.ndarray):
    """Closest points on ``mesh`` to ``points``, as faces and barycentric coordinates.

    Uses libigl's exact point-triangle distance (DESIGN.md section 6: trimesh's proximity
    query is slower and returned farther points).

    Parameters
    ----------
    mesh : Mesh
    points : (k, 3) float

    Returns
    -------
    faces : (k,) int64
        Face holding each closest point.
    bary : (k, 3) float64
        Barycentric coordinates of the closest point in that face (clipped to the triangle).
    distance : (k,) float64
        Distance from each query point to the surface.
    """
    pts = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    sq, faces, closest = mesh.aabb.squared_distance(mesh.vertices, mesh.faces, pts)
    faces = np.asarray(faces, np.int64).ravel()
    return faces, barycentric(mesh, faces, closest), np.sqrt(np.maximum(sq, 0.0))


def barycentric(mesh, faces: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(k, 3) float64 barycentric coordinates of ``points`` (k, 3) in ``faces`` (k,), clipped
    to the triangle and renormalised so that they are non-negative and sum to 1."""
    a, b, c = (mesh.vertices[mesh.faces[faces, j]] for j in range(3))
    v0, v1, v2 = b - a, c - a, points - a
    d00 = np.einsum("ij,ij->i", v0, v0)
    d01 = np.einsum("ij,ij->i", v0, v1)
    d11 = np.einsum("ij,ij->i", v1, v1)
    d20 = np.einsum("ij,ij->i", v2, v0)
    d21 = np.einsum("ij,ij->i", v2, v1)
    den = d00 * d11 - d01 * d01
    den = np.where(den == 0, 1.0, den)
    w1 = (d11 * d20 - d01 * d21) / den
    w2 = (d00 * d21 - d01 * d20) / den
    bary = np.clip(np.stack([1.0 - w1 - w2, w1, w2], axis=1), 0.0, None)
    return bary / bary.sum(axis=1, keepdims=True)
