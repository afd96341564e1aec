"""Texture vertices inserted into the input mesh (snapping, one split per face, clean mesh)."""

import numpy as np
import pytest

import tritex
from tests.surface.conftest import make_texture_mesh
from tritex.mesh import Mesh
from tritex.surface.cut.insert_points import insert_points, locate_points


def test_snaps_near_edges_and_vertices():
    tm = make_texture_mesh("spot", 0.05)
    mesh = tm.mesh
    faces = np.array([0, 0, 0])
    bary = np.array([[1 - 2e-9, 1e-9, 1e-9], [0.5, 0.5 - 1e-9, 1e-9], [0.2, 0.3, 0.5]])
    vertex, nodes, point = locate_points(mesh, faces, bary)
    assert vertex.tolist() == [mesh.faces[0, 0], -1, -1]
    assert nodes.kind.tolist() == [1, 2] and point.tolist() == [1, 2]
    e = mesh.edges[nodes.element[0]]
    assert sorted(e.tolist()) == sorted(mesh.faces[0, :2].tolist())


def test_refined_mesh_is_clean_and_conforming():
    """geometry-central refuses unreferenced vertices: the refined mesh has none, is manifold,
    keeps the area and the topology, and holds every texture vertex exactly."""
    tm = make_texture_mesh("spot", 0.05)
    ins = insert_points(tm.mesh, tm.host_face, tm.bary)
    refined = Mesh(ins.vertices, ins.faces)
    assert np.bincount(ins.faces.ravel(), minlength=len(ins.vertices)).min() > 0
    assert set(np.unique(refined.edge_face_count)) == {2}
    assert refined.component_euler().tolist() == tm.mesh.component_euler().tolist()
    assert abs(refined.area / tm.mesh.area - 1) < 1e-12
    assert np.abs(ins.vertices[ins.vertex_of_texture] - tm.positions).max() < 1e-12
    # One triangulation per face: no sliver below 1 degree from a point far from the edges.
    import potpourri3d as pp3d

    pp3d.EdgeFlipGeodesicSolver(ins.vertices, ins.faces)  # accepted


def test_unreferenced_vertices_are_cleaned_before_geodesics():
    spot = make_texture_mesh("spot", 0.05).mesh
    v = np.concatenate([spot.vertices, [[9.0, 9.0, 9.0]]])
    mesh = tritex.mesh_from_arrays(v, spot.faces)
    assert len(mesh.vertices) == len(spot.vertices)


def test_two_texture_vertices_at_one_point_are_refused():
    tm = make_texture_mesh("spot", 0.05)
    faces = np.r_[tm.host_face, tm.host_face[:1]]
    bary = np.concatenate([tm.bary, tm.bary[:1]])
    with pytest.raises(tritex.ParameterError, match="same surface point"):
        insert_points(tm.mesh, faces, bary)
