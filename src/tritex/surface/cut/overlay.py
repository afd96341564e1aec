"""The cut: the input mesh split along every geodesic edge (paper section 3.2; shared/DESIGN.md
section 1, step 4).

Every path point on an input edge becomes a vertex shared by the edge's two faces, and each
face crossed by paths is triangulated once with all of its points and chords. Faces that no
path touches are kept as they are. Chords of one face that cross, touch or overlap (an invalid
tiling), paths that share a point, and paths that run through another texture vertex are found
and reported by texture edge, for the caller to repair.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ...mesh.topology import csr_row_ids, index_of
from .face_triangulation import EDGE, FACE, edge_faces, triangulate_faces
from .geodesics import GeodesicPaths


@dataclass(frozen=True, eq=False)
class Overlay:
    """The input mesh cut along the geodesic edges.

    Attributes
    ----------
    vertices : (v, 3) float64
        Output vertices: node ``i`` of the paths (input vertices first); all on the input.
    faces : (f, 3) int64
        Output faces, counter-clockwise like the input.
    face_source : (f,) int64
        Input face each output face lies in.
    cut : (c, 2) int64
        Cut edges (consecutive path nodes), oriented along their path.
    cut_path : (c,) int64
        Texture edge each cut edge belongs to.
    crossing_pairs : (p, 2) int64
        Texture edges whose paths cross inside an input face (0 rows when the tiling is valid).
    shared_node_edges : (q,) int64
        Texture edges whose paths meet another path (or themselves) away from texture vertices.
    through_vertex_edges : (r,) int64
        Texture edges whose paths run through a texture vertex other than their ends.
    failed_faces : (s,) int64
        Input faces that could not be split (their output faces are missing).
    """

    vertices: np.ndarray
    faces: np.ndarray
    face_source: np.ndarray
    cut: np.ndarray
    cut_path: np.ndarray
    crossing_pairs: np.ndarray
    shared_node_edges: np.ndarray
    through_vertex_edges: np.ndarray
    failed_faces: np.ndarray

    @property
    def bad_edges(self) -> np.ndarray:
        """(b,) int64 sorted texture edges involved in any defect."""
        return np.unique(np.r_[self.crossing_pairs.ravel(), self.shared_node_edges,
                               self.through_vertex_edges])


def cut_along_paths(mesh, paths: GeodesicPaths, texture_nodes: np.ndarray) -> Overlay:
    """Split ``mesh`` along every path.

    Parameters
    ----------
    mesh : Mesh
        The input.
    paths : GeodesicPaths
        One path per texture edge.
    texture_nodes : (k,) int64
        Node of each texture vertex.

    Returns
    -------
    Overlay
    """
    n = len(mesh.vertices)
    nodes = paths.nodes
    n_nodes = n + len(nodes.kind)
    path_id = csr_row_ids(paths.ptr)
    seg = np.flatnonzero(path_id[1:] == path_id[:-1])
    a, b = paths.node[seg], paths.node[seg + 1]
    seg_path = path_id[seg]
    kind = np.r_[np.zeros(n, np.int8), nodes.kind]
    elem = np.r_[np.arange(n), nodes.element]
    face = _segment_faces(mesh, kind, elem, a, b)
    chord = face >= 0
    split = triangulate_faces(mesh, nodes, np.c_[a, b][chord], face[chord])
    crossing = np.sort(seg_path[chord][split.crossings], axis=1) if len(split.crossings) else \
        np.zeros((0, 2), np.int64)
    shared, through = _node_conflicts(paths, path_id, texture_nodes, n_nodes)
    # Segments that are neither a chord nor a sub-edge of an input edge are defects too.
    stray = seg_path[face == -2]
    vertices = np.concatenate([mesh.vertices, nodes.positions(mesh)])
    return Overlay(
        vertices=vertices, faces=split.faces, face_source=split.face_source,
        cut=np.c_[a, b], cut_path=seg_path,
        crossing_pairs=np.unique(crossing, axis=0),
        shared_node_edges=np.unique(np.r_[shared, stray]),
        through_vertex_edges=through, failed_faces=split.failed_faces,
    )


def _node_conflicts(paths: GeodesicPaths, path_id, texture_nodes, n_nodes):
    """Texture edges whose paths share an inner node, and those through a texture vertex."""
    inner = np.ones(len(paths.node), bool)
    inner[paths.ptr[:-1]] = False
    inner[paths.ptr[1:] - 1] = False
    node, pid = paths.node[inner], path_id[inner]
    count = np.bincount(node, minlength=n_nodes)
    is_texture = np.zeros(n_nodes, bool)
    is_texture[texture_nodes] = True
    shared = np.unique(pid[(count[node] > 1) & ~is_texture[node]])
    through = np.unique(pid[is_texture[node]])
    return shared, through


def _segment_faces(mesh, kind, elem, a, b):
    """(s,) int64 input face holding each segment a-b; -1 along an input edge; -2 neither."""
    out = _segment_faces_kernel(mesh.faces, mesh.edges, edge_faces(mesh), kind, elem, a, b)
    both = out == -3
    n = len(mesh.vertices)
    key = np.minimum(a[both], b[both]) * n + np.maximum(a[both], b[both])
    on_edge = index_of(mesh.edges[:, 0] * n + mesh.edges[:, 1], key, presorted=True) >= 0
    out[both] = np.where(on_edge, -1, -2)  # a lookup in the sorted edges: np.isin sorted them
    return out


@njit(cache=True)
def _in_face(faces, f, v):
    return faces[f, 0] == v or faces[f, 1] == v or faces[f, 2] == v


@njit(cache=True)
def _segment_faces_kernel(faces, edges, edge_faces, kind, elem, a, b):
    out = np.full(len(a), -2, np.int64)
    for i in range(len(a)):
        u, v = a[i], b[i]
        if kind[u] > kind[v]:
            u, v = v, u
        ku, kv, eu, ev = kind[u], kind[v], elem[u], elem[v]
        if kv == FACE:
            f = ev
            ok = (
                (ku == 0 and _in_face(faces, f, eu))
                or (ku == EDGE and (edge_faces[eu, 0] == f or edge_faces[eu, 1] == f))
                or (ku == FACE and eu == f)
            )
            if ok:
                out[i] = f
        elif kv == EDGE and ku == EDGE:
            if eu == ev:
                out[i] = -1
            else:
                for r in range(2):
                    f = edge_faces[eu, r]
                    if f >= 0 and (edge_faces[ev, 0] == f or edge_faces[ev, 1] == f):
                        out[i] = f
        elif kv == EDGE:  # a vertex and an edge point
            if edges[ev, 0] == eu or edges[ev, 1] == eu:
                out[i] = -1
            else:
                for r in range(2):
                    f = edge_faces[ev, r]
                    if f >= 0 and _in_face(faces, f, eu):
                        out[i] = f
        else:  # two vertices: only an input edge joins them (checked by the caller)
            out[i] = -3
    return out
