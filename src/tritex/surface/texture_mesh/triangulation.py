"""The texture mesh type: a triangulation whose vertices are points on the input surface
(paper sections 2.1 and 3.1 step 1; shared/DESIGN.md section 1, step 2)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ... import tolerances as tol
from ...mesh import Mesh
from ...mesh.surface_point import surface_positions
from ...mesh.topology import edge_topology
from ...metrics.texture_mesh_quality import texture_mesh_quality


@dataclass(frozen=True, eq=False)
class TextureMesh:
    """A triangulation whose vertices are points on an input mesh.

    Attributes
    ----------
    mesh : Mesh
        The input surface the texture mesh lies on.
    host_face : (k,) int64
        Input face holding each texture vertex.
    bary : (k, 3) float64
        Barycentric coordinates of each texture vertex in its face.
    triangles : (t, 3) int64
        Texture triangles, counter-clockwise seen from outside like the surface under them.
    edge_length : float
        Target edge length ``L`` in mesh units.
    on_boundary : (k,) bool
        Whether each texture vertex lies on a boundary loop of the input.
    refinements : tuple of ComponentRefinement
        Components remeshed at a finer length than asked, because the requested one was too
        coarse for them (a thin limb or a handle); empty when none was.
    thin_parts_refined : bool
        Whether closed components were made denser on their thin parts (``refine_thin``).
    refined_near : (m, 3) float64
        Places whose thin parts the tiling's repair made denser
        (:func:`~tritex.surface.texture_mesh.remesh.refine_thin_parts_near`); no rows when none.
    """

    mesh: Mesh
    host_face: np.ndarray
    bary: np.ndarray
    triangles: np.ndarray
    edge_length: float
    on_boundary: np.ndarray
    refinements: tuple = ()
    thin_parts_refined: bool = False
    refined_near: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))

    @cached_property
    def positions(self) -> np.ndarray:
        """(k, 3) float64 positions of the texture vertices on the input surface."""
        return surface_positions(self.mesh, self.host_face, self.bary)

    def moved_in(self, other: TextureMesh) -> np.ndarray:
        """(k,) bool: vertices that ``other`` (these vertices first, maybe more appended, as
        repairs and relaxation leave them) has on another surface point."""
        k = len(self.host_face)
        return (other.host_face[:k] != self.host_face) | (other.bary[:k] != self.bary).any(axis=1)

    @cached_property
    def edges(self) -> np.ndarray:
        """(e, 2) int64 unique texture edges, each row sorted."""
        return self._edge_topology[0]

    @cached_property
    def triangle_edges(self) -> np.ndarray:
        """(t, 3) int64 index into :attr:`edges` of side ``j`` (corner j to corner j+1)."""
        return self._edge_topology[1]

    @cached_property
    def _edge_topology(self):
        return edge_topology(self.triangles)

    def as_mesh(self) -> Mesh:
        """The texture mesh as a plain :class:`Mesh` (positions and triangles)."""
        return Mesh(self.positions, self.triangles, f"texture mesh of {self.mesh.name}")

    def summary(self) -> dict:
        """The ``texture_mesh`` block of the report (shared/DESIGN.md, section 4)."""

        return texture_mesh_quality(self)


def apart_from_vertices(tm: TextureMesh, points: np.ndarray, own: np.ndarray) -> np.ndarray:
    """(m,) bool: which of the new texture vertex places ``points`` (m, 3) lie at least
    ``REPAIR_MIN_GAP x L`` from every vertex of ``tm`` (but ``own[i]``, the vertex that moves
    there, if any) and from every other point of ``points``: a repair or relaxation move
    that would put two texture vertices (nearly) at one place is not made.

    Parameters
    ----------
    tm : TextureMesh
    points : (m, 3) float64
    own : (m,) int64
        The vertex moving to each point, or an empty array for new vertices.
    """
    from scipy.spatial import cKDTree

    gap = tol.REPAIR_MIN_GAP * tm.edge_length
    ok = np.ones(len(points), bool)
    if not len(points):
        return ok
    for i, near in enumerate(cKDTree(tm.positions).query_ball_point(points, gap)):
        ok[i] = all(v == own[i] for v in near) if len(own) else not near
    for i, j in cKDTree(points).query_pairs(gap):
        ok[i] = ok[j] = False
    return ok
