"""Where a surface is thin: the shape diameter at its vertices, by rays cast inward."""

from __future__ import annotations

import numpy as np

from ... import tolerances as tol
from ...mesh import Mesh
from .options import ThinPartOptions


def thin_vertices(part: Mesh, length: float,
                  options: ThinPartOptions = ThinPartOptions()) -> np.ndarray:
    """(n,) bool: input vertices on parts thinner than ``options.thickness x length``.

    Thickness is the shape diameter along the inward normal: the distance to the first
    surface hit by a ray from the vertex into the solid (libigl's AABB ray cast), the least
    of three rays a little apart, so that a ray slipping through an edge does not count.
    """
    v, f, n = part.vertices, part.faces, part.vertex_normals
    side = np.cross(n, np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]]))
    side /= np.maximum(np.linalg.norm(side, axis=1, keepdims=True), 1e-300)
    start = v - tol.RAY_OFFSET_REL * part.diagonal * n  # just inside, off its own faces
    thickness = np.full(len(v), np.inf)
    for tilt in (0.0, 0.2, -0.2):
        d = -n + tilt * side
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        hit, t, _ = part.aabb.intersect_ray_first(v, f, start, d)
        thickness = np.minimum(thickness, np.where(np.asarray(hit) >= 0, t, np.inf))
    return thickness < options.thickness * length
