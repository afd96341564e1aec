"""The cut: defects found by texture edge (crossings, shared points, through texture vertices)."""

import numpy as np

from tests.surface.conftest import grid_square, make_texture_mesh, texture_mesh_on_plane
from tritex.mesh import Mesh
from tritex.surface.cut.geodesics import geodesic_paths
from tritex.surface.cut.insert_points import insert_points
from tritex.surface.cut.overlay import cut_along_paths


def cut(tm):
    ins = insert_points(tm.mesh, tm.host_face, tm.bary)
    none = np.zeros(len(tm.edges), bool)
    paths = geodesic_paths(tm.mesh, ins, tm.edges, none, none)
    return cut_along_paths(tm.mesh, paths, ins.vertex_of_texture)


def edge_index(tm, a, b):
    return int(np.flatnonzero((tm.edges == sorted((a, b))).all(axis=1))[0])


def test_valid_cut_keeps_surface_and_only_splits_crossed_faces():
    tm = make_texture_mesh("spot", 0.05)
    ov = cut(tm)
    assert len(ov.bad_edges) == 0 and len(ov.failed_faces) == 0
    out = Mesh(ov.vertices, ov.faces)
    assert abs(out.area / tm.mesh.area - 1) < 1e-12
    assert set(np.unique(out.edge_face_count)) == {2}
    # Faces no path touches are the input faces, unchanged.
    count = np.bincount(ov.face_source, minlength=len(tm.mesh.faces))
    single = np.flatnonzero(count == 1)
    kept = np.isin(ov.face_source, single)
    assert np.array_equal(ov.faces[kept], tm.mesh.faces[ov.face_source[kept]])
    # Triangles per face = boundary points + 2 interior points - 2: no extra splits.
    assert len(ov.faces) < 4 * len(tm.mesh.faces)


def test_path_through_another_texture_vertex_is_found():
    mesh = grid_square(8)
    # A - C runs straight through B (the triangle A, B, C is flat).
    tm = texture_mesh_on_plane(mesh, [[0.1, 0.47], [0.5, 0.47], [0.9, 0.47], [0.5, 0.9]],
                               [[0, 1, 2], [0, 2, 3]])
    ov = cut(tm)
    assert ov.through_vertex_edges.tolist() == [edge_index(tm, 0, 2)]


def test_paths_meeting_at_a_mesh_vertex_are_found():
    """Two geodesics along grid lines (running along mesh edges) cross at a grid vertex:
    no face sees a crossing chord, the shared node gives it away."""
    mesh = grid_square(8)
    pts = [[0.03, 0.5], [0.97, 0.5], [0.5, 0.03], [0.5, 0.97]]
    tm = texture_mesh_on_plane(mesh, pts, [[0, 2, 1], [0, 1, 3], [2, 3, 1]])
    ov = cut(tm)
    assert len(ov.crossing_pairs) == 0
    assert {edge_index(tm, 0, 1), edge_index(tm, 2, 3)} <= set(ov.shared_node_edges.tolist())


def test_crossing_geodesics_are_found():
    mesh = grid_square(8)
    # Two triangles folded over each other: edge 0-2 crosses edge 1-3 inside faces.
    pts = [[0.1, 0.1], [0.9, 0.13], [0.85, 0.9], [0.12, 0.88]]
    tm = texture_mesh_on_plane(mesh, pts, [[0, 1, 2], [1, 3, 0], [0, 2, 3]])
    ov = cut(tm)
    pair = sorted((edge_index(tm, 0, 2), edge_index(tm, 1, 3)))
    assert pair in ov.crossing_pairs.tolist()
    assert len(ov.failed_faces) > 0
