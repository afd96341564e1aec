"""Points on the input surface (shared/DESIGN.md, section 2: SurfacePoint)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SurfacePoint:
    """A point on a mesh: a face and barycentric coordinates in it.

    Attributes
    ----------
    face : int
        Face index in the mesh.
    bary : (3,) float64
        Barycentric coordinates with respect to the face's corners, summing to 1.
    """

    face: int
    bary: np.ndarray

    def position(self, mesh) -> np.ndarray:
        """(3,) float64 position of the point on ``mesh``."""
        return self.bary @ mesh.vertices[mesh.faces[self.face]]


def surface_positions(mesh, faces: np.ndarray, bary: np.ndarray) -> np.ndarray:
    """Positions of many surface points at once.

    Parameters
    ----------
    mesh : Mesh
    faces : (k,) int
        Face of each point.
    bary : (k, 3) float
        Barycentric coordinates of each point in its face.

    Returns
    -------
    (k, 3) float64 positions.
    """
    corners = mesh.vertices[mesh.faces[faces]]
    return np.einsum("kj,kjd->kd", bary, corners)
