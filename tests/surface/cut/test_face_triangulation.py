"""One triangulation per face of all its points and chords: hand-computed cases."""

import numpy as np

from tritex import mesh_from_arrays
from tritex.surface.cut.face_triangulation import EDGE, FACE, ExtraNodes, triangulate_faces


def one_triangle():
    return mesh_from_arrays(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0.0]]), [[0, 1, 2]])


def nodes(kind, element, t, bary=None):
    k = len(kind)
    return ExtraNodes(np.asarray(kind, np.int8), np.asarray(element, np.int64),
                      np.asarray(t, float), np.zeros((k, 3)) if bary is None else np.asarray(bary))


def edge_of(mesh, a, b):
    return int(np.flatnonzero((mesh.edges == sorted((a, b))).all(axis=1))[0])


def areas(mesh, nd, faces):
    v = np.concatenate([mesh.vertices, nd.positions(mesh)])
    p = v[faces]
    return 0.5 * np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])[:, 2]


def test_one_chord_cuts_a_triangle_into_three():
    mesh = one_triangle()
    # Points at the middle of sides 0-1 and 0-2, joined by a chord.
    nd = nodes([EDGE, EDGE], [edge_of(mesh, 0, 1), edge_of(mesh, 0, 2)], [0.5, 0.5])
    out = triangulate_faces(mesh, nd, [[3, 4]], [0])
    assert len(out.faces) == 3 and len(out.crossings) == 0
    a = areas(mesh, nd, out.faces)
    assert (a > 0).all() and np.isclose(a.sum(), 0.5, atol=1e-15)
    # The corner piece is the triangle (0, 3, 4); the chord is an edge of the output.
    assert any(sorted(f) == [0, 3, 4] for f in out.faces.tolist())
    # Sides on the input face are tagged with the input side they lie on.
    assert set(out.face_side.ravel().tolist()) == {-1, 0, 1, 2}


def test_points_and_chords_in_one_triangulation():
    mesh = one_triangle()
    e01, e12 = edge_of(mesh, 0, 1), edge_of(mesh, 1, 2)
    # Three points on side 0-1, one on 1-2, an interior point with chords to three of them.
    nd = nodes(
        [EDGE, EDGE, EDGE, EDGE, FACE],
        [e01, e01, e01, e12, 0],
        [0.2, 0.5, 0.8, 0.5, 0.0],
        [[0, 0, 0]] * 4 + [[0.4, 0.3, 0.3]],
    )
    chords = [[7, 4], [7, 6], [7, 0]]
    out = triangulate_faces(mesh, nd, chords, [0, 0, 0])
    nb, ni = 3 + 4, 1
    assert len(out.faces) == nb + 2 * ni - 2
    a = areas(mesh, nd, out.faces)
    assert (a > 1e-6).all() and np.isclose(a.sum(), 0.5, atol=1e-15)
    faces = out.faces.tolist()
    edges = {tuple(sorted(e)) for f in faces for e in zip(f, f[1:] + f[:1], strict=True)}
    assert {(4, 7), (6, 7), (0, 7)} <= edges


def test_free_point_inserted_without_chords():
    mesh = one_triangle()
    nd = nodes([FACE, FACE], [0, 0], [0, 0], [[0.6, 0.2, 0.2], [0.2, 0.2, 0.6]])
    out = triangulate_faces(mesh, nd)
    assert len(out.faces) == 5
    assert (areas(mesh, nd, out.faces) > 0).all()


def test_crossing_chords_are_reported_not_triangulated():
    mesh = one_triangle()
    e01, e12, e20 = edge_of(mesh, 0, 1), edge_of(mesh, 1, 2), edge_of(mesh, 0, 2)
    nd = nodes([EDGE, EDGE, EDGE, EDGE], [e01, e12, e01, e20], [0.3, 0.5, 0.7, 0.5])
    # 3-4 (side 0-1 to side 1-2) and 5-6 (side 0-1 further on to side 2-0) cross.
    out = triangulate_faces(mesh, nd, [[3, 4], [5, 6]], [0, 0])
    assert out.crossings.tolist() == [[0, 1]]
    assert out.failed_faces.tolist() == [0]
    assert len(out.faces) == 0


def test_duplicate_chords_are_a_conflict():
    mesh = one_triangle()
    nd = nodes([EDGE, EDGE], [edge_of(mesh, 0, 1), edge_of(mesh, 0, 2)], [0.5, 0.5])
    out = triangulate_faces(mesh, nd, [[3, 4], [4, 3]], [0, 0])
    assert len(out.crossings) == 1
