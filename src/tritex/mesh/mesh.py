"""The validated input mesh that every stage reads."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np


@dataclass(frozen=True, eq=False)
class Mesh:
    """A validated, manifold, consistently oriented triangle mesh.

    Build one with :func:`tritex.load_mesh` or :func:`tritex.mesh_from_arrays`, which repair
    what is safe and refuse the rest; the constructor itself trusts its arrays.

    Attributes
    ----------
    vertices : (n, 3) float64
        Vertex positions.
    faces : (m, 3) int64
        Vertex indices, counter-clockwise seen from outside (closed components face outwards).
    name : str
        Where the mesh came from (a file path, or ``"<arrays>"``), used in messages.
    repairs : dict of str to int
        What loading changed, e.g. ``{"merged_vertices": 12, "degenerate_faces": 3}``.
    """

    vertices: np.ndarray
    faces: np.ndarray
    name: str = "<arrays>"
    repairs: dict = field(default_factory=dict)

    @cached_property
    def diagonal(self) -> float:
        """Length of the bounding-box diagonal (the unit of every ``*_rel`` quantity)."""
        return float(np.linalg.norm(self.vertices.max(0) - self.vertices.min(0)))

    def reoriented(self, flip: np.ndarray, repairs: dict) -> Mesh:
        """This mesh with the faces ``flip`` ((m,) bool) turned over and ``repairs`` recorded.

        Its edges, and which edge each face side is, are carried over (a turned face
        ``(a, b, c) -> (c, b, a)`` has sides ``b-c, a-b, c-a``), and so are its components, so
        that loading a large mesh builds them once.
        """
        faces = self.faces.copy()
        faces[flip] = faces[flip][:, ::-1]
        out = Mesh(self.vertices, faces, self.name, repairs)
        face_edges = self.face_edges.copy()
        face_edges[flip] = face_edges[flip][:, [1, 0, 2]]
        # cached_property stores in the instance dict, which a frozen dataclass leaves open.
        out.__dict__["_edge_topology"] = (self.edges, face_edges)
        out.__dict__["face_components"] = self.face_components
        return out

    @cached_property
    def face_normals(self) -> np.ndarray:
        """(m, 3) float64 unit normals (zero for zero-area faces)."""
        n = self._cross
        length = np.linalg.norm(n, axis=1, keepdims=True)
        return np.divide(n, length, out=np.zeros_like(n), where=length > 0)

    @cached_property
    def vertex_normals(self) -> np.ndarray:
        """(n, 3) float64 area-weighted unit vertex normals."""
        return vertex_normals(self.vertices, self.faces)

    @cached_property
    def face_areas(self) -> np.ndarray:
        """(m,) float64 face areas."""
        return 0.5 * np.linalg.norm(self._cross, axis=1)

    @cached_property
    def area(self) -> float:
        """Total surface area."""
        return float(self.face_areas.sum())

    @cached_property
    def _cross(self) -> np.ndarray:
        v = self.vertices[self.faces]
        return np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])

    @cached_property
    def aabb(self):
        """libigl's AABB tree over the faces, built once, for exact closest points."""
        import igl

        tree = igl.AABB()
        tree.init(self.vertices, self.faces)
        return tree

    @cached_property
    def edges(self) -> np.ndarray:
        """(e, 2) int64 unique undirected edges, each row sorted."""
        return self._edge_topology[0]

    @cached_property
    def face_edges(self) -> np.ndarray:
        """(m, 3) int64 index into :attr:`edges` of face edge ``k`` (corner k to corner k+1)."""
        return self._edge_topology[1]

    @cached_property
    def _edge_topology(self):
        from .topology import edge_topology

        return edge_topology(self.faces)

    @cached_property
    def edge_face_count(self) -> np.ndarray:
        """(e,) int64 number of faces on each edge (1 on the boundary, 2 inside)."""
        return np.bincount(self.face_edges.ravel(), minlength=len(self.edges))

    @cached_property
    def face_components(self) -> np.ndarray:
        """(m,) int64 connected-component label of each face (edge-connected), from 0."""
        from .topology import face_components

        return face_components(self.faces, self.face_edges, len(self.edges))

    @cached_property
    def n_components(self) -> int:
        """Number of edge-connected components."""
        return int(self.face_components.max()) + 1 if len(self.faces) else 0

    @cached_property
    def boundary_loops(self) -> list[np.ndarray]:
        """Boundary loops, each a (k,) int64 array of vertex indices in the faces' direction."""
        from .topology import boundary_loops

        return boundary_loops(self.faces, self.edge_face_count[self.face_edges] == 1)

    def component_euler(self) -> np.ndarray:
        """(c,) int64 Euler characteristic V - E + F of each component."""
        comp = self.face_components
        c = self.n_components
        nf = np.bincount(comp, minlength=c)
        edge_comp = np.zeros(len(self.edges), np.int64)
        edge_comp[self.face_edges.ravel()] = np.repeat(comp, 3)
        ne = np.bincount(edge_comp, minlength=c)
        vert_comp = np.zeros(len(self.vertices), np.int64)
        vert_comp[self.faces.ravel()] = np.repeat(comp, 3)
        nv = np.bincount(vert_comp, minlength=c)
        return nv - ne + nf

    def summary(self) -> dict:
        """The ``input`` block of the report (shared/DESIGN.md, section 4)."""
        return {
            "vertices": int(len(self.vertices)),
            "faces": int(len(self.faces)),
            "components": self.n_components,
            "boundary_loops": len(self.boundary_loops),
            "repairs": {k: int(v) for k, v in self.repairs.items()},
        }


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(n, 3) float64 area-weighted unit normals of ``vertices`` (n, 3) over ``faces`` (m, 3)
    (zero at unreferenced vertices)."""
    p = vertices[faces]
    face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])  # length = 2 x area
    corner = np.asarray(faces).T.ravel()  # corner 0 of every face, then 1, then 2
    n = np.stack([np.bincount(corner, np.tile(face_n[:, d], 3), len(vertices))
                  for d in range(3)], axis=1)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
