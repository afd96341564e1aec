"""A texture mesh while it is built on one component: what every remeshing step takes and
returns."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ...mesh import Mesh
from ...mesh.surface_point import surface_positions


@dataclass(frozen=True, eq=False)
class Draft:
    """Texture vertices as surface points of one input component, with their triangles.

    Attributes
    ----------
    part : Mesh
        The input component.
    host_face : (k,) int64
        The face of ``part`` each texture vertex lies in.
    bary : (k, 3) float64
        Its barycentric coordinates there.
    triangles : (t, 3) int64
        Texture triangles, counter-clockwise seen from outside.
    on_boundary : (k,) bool
        Vertices on a boundary loop of ``part``.
    """

    part: Mesh
    host_face: np.ndarray
    bary: np.ndarray
    triangles: np.ndarray
    on_boundary: np.ndarray

    @property
    def positions(self) -> np.ndarray:
        """(k, 3) float64 texture vertex positions."""
        return surface_positions(self.part, self.host_face, self.bary)

    @property
    def up(self) -> np.ndarray:
        """(k, 3) float64 normal of the face under each texture vertex."""
        return self.part.face_normals[self.host_face]

    def moved(self, faces: np.ndarray, bary: np.ndarray) -> Draft:
        """The same triangles with the vertices at other surface points."""
        return dataclasses.replace(self, host_face=faces, bary=bary)

    def with_triangles(self, triangles: np.ndarray) -> Draft:
        """The same vertices with other triangles."""
        return dataclasses.replace(self, triangles=triangles)
