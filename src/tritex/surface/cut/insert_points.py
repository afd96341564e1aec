"""Insert the texture vertices into the input mesh, so that geodesics can run between them.

potpourri3d's edge-flip geodesics join mesh vertices only (shared/DESIGN.md section 6), so
each texture vertex becomes a vertex of a refined copy of the input: at an input vertex it is
that vertex; on an input edge it splits the edge (both faces); inside a face it splits the
face. All the points of one face are inserted in one triangulation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ... import tolerances as tol
from ...errors import ParameterError
from .face_triangulation import EDGE, FACE, ExtraNodes, FaceTriangulation, triangulate_faces


@dataclass(frozen=True, eq=False)
class Insertion:
    """The input mesh refined so that every texture vertex is one of its vertices.

    Attributes
    ----------
    vertices : (n', 3) float64
        Refined vertices: the ``n`` input vertices first, then one per extra node.
    faces : (m', 3) int64
        Refined faces, counter-clockwise like the input.
    nodes : ExtraNodes
        Where refined vertex ``n + i`` lies on the input (an edge or a face).
    split : FaceTriangulation
        The split, with the input face and side of each refined face.
    vertex_of_texture : (k,) int64
        Refined vertex of each texture vertex: its input vertex, or ``n + i`` for extra node ``i``.
    """

    vertices: np.ndarray
    faces: np.ndarray
    nodes: ExtraNodes
    split: FaceTriangulation
    vertex_of_texture: np.ndarray


def locate_points(mesh, faces: np.ndarray, bary: np.ndarray):
    """Classify surface points as on a vertex, on an edge or inside a face, snapping near ones.

    Parameters
    ----------
    mesh : Mesh
    faces : (k,) int64
        Face of each point.
    bary : (k, 3) float64
        Barycentric coordinates in that face.

    Returns
    -------
    vertex : (k,) int64
        The input vertex a point snaps to, or -1.
    nodes : ExtraNodes
        One extra node per point that is not at a vertex, in point order.
    node_point : (j,) int64
        The point each extra node comes from.
    """
    b = np.asarray(bary, np.float64).copy()
    small = b < tol.SNAP_BARY
    b[small] = 0.0
    b /= b.sum(axis=1, keepdims=True)
    nsmall = small.sum(axis=1)
    vertex = np.where(nsmall >= 2, mesh.faces[faces, np.argmax(b, axis=1)], -1)
    on_edge = nsmall == 1
    # The edge opposite the zero coordinate: side k = corner k -> k+1 is opposite corner k+2.
    zero = np.argmin(b, axis=1)
    side = (zero + 1) % 3
    edge = mesh.face_edges[faces, side]
    start = mesh.faces[faces, side]
    s = b[np.arange(len(b)), (side + 1) % 3]
    t = np.where(start == mesh.edges[edge, 0], s, 1.0 - s)
    keep = vertex < 0
    kind = np.where(on_edge, EDGE, FACE).astype(np.int8)[keep]
    nodes = ExtraNodes(
        kind=kind,
        element=np.where(on_edge, edge, faces)[keep].astype(np.int64),
        t=np.where(on_edge, t, 0.0)[keep],
        bary=np.where(on_edge[:, None], 0.0, b)[keep],
    )
    return vertex, nodes, np.flatnonzero(keep)


def insert_points(mesh, faces: np.ndarray, bary: np.ndarray) -> Insertion:
    """Refine ``mesh`` so that each surface point ``(faces[i], bary[i])`` is a vertex.

    Parameters
    ----------
    mesh, faces, bary :
        As :func:`locate_points`.

    Returns
    -------
    Insertion

    Raises
    ------
    ParameterError
        Two points at the same place (a broken texture mesh).
    """
    n = len(mesh.vertices)
    vertex, nodes, node_point = locate_points(mesh, faces, bary)
    node_of_point = vertex.copy()
    node_of_point[node_point] = n + np.arange(len(node_point))
    _refuse_duplicates(nodes, vertex)
    split = triangulate_faces(mesh, nodes)
    if len(split.failed_faces):
        raise ParameterError(
            f"parameter 'texture_mesh' - {len(split.failed_faces)} input faces (e.g. face "
            f"{int(split.failed_faces[0])}) hold texture vertices too close together to split; "
            "use a coarser scale or a cleaner texture mesh"
        )
    vertices = np.concatenate([mesh.vertices, nodes.positions(mesh)])
    return Insertion(
        vertices=vertices, faces=split.faces, nodes=nodes, split=split,
        vertex_of_texture=node_of_point,
    )


def _refuse_duplicates(nodes: ExtraNodes, vertex: np.ndarray) -> None:
    at_vertex = vertex[vertex >= 0]
    key = np.c_[nodes.kind, nodes.element, nodes.t, nodes.bary]
    n_unique = len(np.unique(key, axis=0)) if len(key) else 0
    if len(np.unique(at_vertex)) < len(at_vertex) or n_unique < len(key):
        raise ParameterError(
            "parameter 'texture_mesh' - two texture vertices lie at the same surface point; "
            "the texture mesh is broken"
        )
