"""Patch labelling: a patch is accepted by its sides, orientation and topology, not corners."""

import numpy as np

from tests.surface.conftest import make_texture_mesh
from tritex.surface.cut.geodesics import geodesic_paths
from tritex.surface.cut.insert_points import insert_points
from tritex.surface.cut.overlay import cut_along_paths
from tritex.surface.cut.patches import label_patches, left_triangles
from tritex.surface.texture_mesh.triangulation import TextureMesh


def labels(tm):
    ins = insert_points(tm.mesh, tm.host_face, tm.bary)
    left = left_triangles(tm.triangles, tm.triangle_edges, tm.edges)
    boundary = (left < 0).any(axis=1)
    paths = geodesic_paths(tm.mesh, ins, tm.edges, boundary, left[:, 0] >= 0)
    ov = cut_along_paths(tm.mesh, paths, ins.vertex_of_texture)
    return label_patches(ov, tm.triangles, tm.triangle_edges, tm.edges)


def test_every_face_labelled_once_on_a_valid_tiling():
    tm = make_texture_mesh("spot", 0.05)
    p = labels(tm)
    assert len(p.bad_triangles) == 0
    assert np.array_equal(np.unique(p.face_patch), np.arange(len(tm.triangles)))


def test_inverted_triangles_are_rejected():
    """A texture vertex moved across its neighbours turns triangles over on the surface: their
    regions have the right corners but not their sides on the left, and are refused."""
    tm = make_texture_mesh("spot", 0.05)
    v = 50
    nbr = tm.edges[tm.edges[:, 0] == v, 1][0]
    faces, bary = tm.host_face.copy(), tm.bary.copy()
    faces[v], bary[v] = tm.host_face[nbr], 0.5 * tm.bary[nbr] + 0.5 / 3
    bad = TextureMesh(tm.mesh, faces, bary, tm.triangles, tm.edge_length, tm.on_boundary)
    p = labels(bad)
    around = np.flatnonzero((tm.triangles == v).any(axis=1))
    assert len(p.bad_triangles) > 0
    assert set(p.bad_triangles.tolist()) & set(around.tolist())
    assert (p.face_patch[np.isin(p.face_patch, p.bad_triangles)] == -1).all()


def test_left_triangles():
    tri = np.array([[0, 1, 2], [2, 1, 3]])
    tm_edges = np.array([[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]])
    te = np.array([[0, 2, 1], [2, 3, 4]])
    left = left_triangles(tri, te, tm_edges)
    assert left.tolist() == [[0, -1], [-1, 0], [0, 1], [1, -1], [-1, 1]]
