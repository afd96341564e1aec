"""Faces with all three corners on one patch side are split open at an uncut edge."""

import numpy as np

from tritex.mesh import Mesh
from tritex.surface.cut.flat_faces import split_flat_faces
from tritex.surface.cut.patch_mesh import PatchMesh


def split(v, f, source, patch, is_cut, flat):
    """``split_flat_faces`` on arrays: ``(vertices, faces, face_source, face_patch)``."""
    mesh, src = split_flat_faces(PatchMesh(v, f, patch), source, is_cut, flat)
    return mesh.vertices, mesh.faces, src, mesh.face_patch


def test_ear_is_split_at_its_uncut_edge_and_the_face_across_it():
    # Square 0-1-2-3 (z = 0) as faces (0, 1, 2) and (0, 2, 3); face 0's sides 0-1 and 1-2 are
    # cut (one patch side runs 0 -> 1 -> 2 around the ear), its side 2-0 is not.
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    f = np.array([[0, 1, 2], [0, 2, 3]])
    is_cut = np.array([[True, True, False], [False, True, True]])
    out_v, out_f, src, patch = split(v, f, np.array([7, 8]), np.array([3, 3]), is_cut,
                                     np.array([True, False]))
    assert np.array_equal(out_v[4], [0.5, 0.5, 0.0])
    assert len(out_f) == 4 and (out_f == 4).sum() == 4
    assert sorted(src.tolist()) == [7, 7, 8, 8] and (patch == 3).all()
    # Same surface, same orientation, still a manifold disk.
    m = Mesh(out_v, out_f)
    assert np.isclose(m.area, 1.0)
    assert (m.face_normals[:, 2] > 0).all()
    assert np.bincount(m.edge_face_count).tolist()[1:] == [4, 4]


def test_nothing_flat_changes_nothing():
    v = np.eye(3)
    f = np.array([[0, 1, 2]])
    out = split(v, f, np.array([0]), np.array([0]), np.zeros((1, 3), bool), np.array([False]))
    assert np.array_equal(out[0], v) and np.array_equal(out[1], f)


def test_two_flat_faces_across_an_edge_choosing_different_edges_still_split():
    # Flat faces A = (0, 1, 2) and B = (0, 2, 3) share edge 0-2: A's longest uncut edge is
    # 0-2, B's is 2-3 (its 3-0 is cut), so B would be split twice. Dropping both edges left
    # them for ever (a scan's ragged hole, one flipped face); the least key, 0-2, goes now.
    v = np.array([[0, 0, 0], [1, -0.3, 0], [2, 0, 0], [2, 2.5, 0], [3, 1, 0]], float)
    f = np.array([[0, 1, 2], [0, 2, 3], [2, 4, 3]])
    is_cut = np.array([[False, False, False], [False, False, True], [False, False, False]])
    out_v, out_f, _, _ = split(v, f, np.arange(3), np.zeros(3, np.int64), is_cut,
                               np.array([True, True, False]))
    assert np.array_equal(out_v[5], [1.0, 0.0, 0.0])  # the midpoint of 0-2
    assert len(out_f) == 5
    m = Mesh(out_v, out_f)
    assert np.isclose(m.area, Mesh(v, f).area) and (m.face_normals[:, 2] > 0).all()
