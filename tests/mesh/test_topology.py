"""Fans around vertices: bow-ties and cones touching at their apex split, manifold ones kept."""

import numpy as np
import pytest

from tritex.mesh.topology import (
    csr_rows,
    edge_topology,
    grouped,
    red_green_closure,
    split_nonmanifold_vertices,
    split_triangles,
    unique_pairs,
    unique_rows,
)

TETRA = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])


def split(faces):
    edges, face_edges = edge_topology(faces)
    return split_nonmanifold_vertices(faces, face_edges, len(edges))


def test_bow_tie_gets_a_vertex_per_fan():
    faces, source = split(np.array([[0, 1, 2], [0, 3, 4]]))
    assert source.tolist() == [0, 0, 1, 2, 3, 4]
    assert faces.tolist() == [[0, 2, 3], [1, 4, 5]]


def test_two_closed_fans_at_one_vertex_are_split_too():
    # Two tetrahedra sharing vertex 0: every fan closed, so corner counts cannot tell.
    faces, source = split(np.r_[TETRA, np.where(TETRA == 0, 0, TETRA + 3)])
    assert len(source) == 8 and (source == 0).sum() == 2


def test_manifold_mesh_keeps_its_vertices_but_drops_unused_ones():
    faces, source = split(TETRA + 1)  # vertex 0 unused
    assert source.tolist() == [1, 2, 3, 4]
    assert np.array_equal(faces, TETRA)


def test_index_of_finds_keys_or_gives_minus_one():
    from tritex.mesh.topology import index_of, match_rows

    keys = np.array([40, 10, 30])
    assert index_of(keys, np.array([[30, 5], [40, 10]])).tolist() == [[2, -1], [0, 1]]
    assert index_of(np.sort(keys), np.array([10, 99]), presorted=True).tolist() == [0, -1]
    assert index_of(keys[:0], np.array([1])).tolist() == [-1]
    assert match_rows(np.array([[1, 2], [0, 5]]), np.array([[0, 5], [1, 2], [2, 3]])).tolist() \
        == [1, 0]


def test_edge_topology_of_two_triangles_by_hand():
    edges, face_edges = edge_topology(np.array([[0, 1, 2], [2, 1, 3]]))
    assert edges.tolist() == [[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]]
    assert face_edges.tolist() == [[0, 2, 1], [2, 3, 4]]  # sides 0-1, 1-2, 2-0 / 2-1, 1-3, 3-2


def test_unique_pairs_agree_with_unique_rows_on_random_pairs():
    rng = np.random.default_rng(3)
    lo = rng.integers(0, 40, 500)
    hi = rng.integers(0, 60, 500)
    hi[:30] = rng.integers(0, 60) + np.arange(30)  # one vertex with more than 16 values
    lo[:30] = 7
    for got, want in zip(unique_pairs(lo, hi), unique_rows(np.c_[lo, hi]), strict=True):
        assert np.array_equal(got, want)


def test_grouped_is_a_stable_sort_by_key():
    keys = np.array([2, 0, 2, 1, 0, 2])
    ptr, order = grouped(keys, 4)
    assert ptr.tolist() == [0, 2, 3, 6, 6]
    assert order.tolist() == [1, 4, 3, 0, 2, 5]
    assert csr_rows(ptr, np.array([2, 0])).tolist() == [3, 4, 5, 0, 1]


def test_split_triangles_by_hand():
    # Two triangles sharing edge 1-2; edges in edge_topology's order (rows sorted).
    faces = np.array([[0, 1, 2], [2, 1, 3]])
    edges, face_edges = edge_topology(faces)
    assert edges.tolist() == [[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]]
    mid = np.full(len(edges), -1)
    mid[2] = 4  # the shared edge: each face in two, in order, turning the same way
    assert split_triangles(faces, face_edges, mid).tolist() == [
        [1, 4, 0], [4, 2, 0], [2, 4, 3], [4, 1, 3]]
    mid[[0, 1]] = [5, 6]  # the first face's three sides: four faces, the middle one last
    assert split_triangles(faces, face_edges, mid).tolist() == [
        [0, 5, 6], [5, 1, 4], [6, 4, 2], [5, 4, 6], [2, 4, 3], [4, 1, 3]]


def test_two_marked_sides_are_closed_to_three_and_refused_unclosed():
    faces = np.array([[0, 1, 2], [2, 1, 3]])
    edges, face_edges = edge_topology(faces)
    marked = np.zeros(len(edges), bool)
    marked[[0, 1]] = True  # two sides of the first face
    closed = red_green_closure(marked, face_edges)
    assert closed.tolist() == [True, True, True, False, False]
    mid = np.where(marked, 4 + np.arange(len(edges)), -1)
    with pytest.raises(ValueError, match="two sides"):
        split_triangles(faces, face_edges, mid)



def test_first_occurrence_rows_by_hand():
    from tritex.mesh.topology import first_occurrence_rows

    a = np.array([[5, -1, 2], [0, 0, 0], [5, -1, 2], [-7, 3, 1], [0, 0, 0]])
    labels, first = first_occurrence_rows(a)
    assert labels.tolist() == [0, 1, 0, 2, 1] and first.tolist() == [0, 1, 3]
    labels, first = first_occurrence_rows(a[:0])
    assert labels.tolist() == [] and first.tolist() == []


def test_first_occurrence_rows_agree_with_unique_rows():
    from tritex.mesh.topology import first_occurrence_rows

    rng = np.random.default_rng(3)
    # Few distinct values (many collisions of equal rows) and huge ones (packing overflows).
    for a in (rng.integers(-3, 3, (5000, 3)), rng.integers(-2**62, 2**62, (3000, 3)),
              rng.integers(0, 40, (4000, 2))):
        a = np.r_[a, a[rng.integers(0, len(a), 500)]]
        labels, first = first_occurrence_rows(a)
        _, ufirst, inverse = unique_rows(a)
        order = np.argsort(ufirst)
        rank = np.zeros_like(order)
        rank[order] = np.arange(len(order))
        assert np.array_equal(first, ufirst[order]) and np.array_equal(labels, rank[inverse])


def test_oriented_components_agree_with_scipy_and_a_consistent_winding():
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    from tritex.mesh.topology import edge_half_edges, oriented_components

    rng = np.random.default_rng(4)
    # A strip of quads cut into pieces, shuffled, with a third of its faces turned over.
    n = 60
    faces = np.array([f for i in range(n) if i % 7 != 3
                      for f in ([i, i + 1, n + 1 + i], [i + 1, n + 2 + i, n + 1 + i])])
    faces = faces[rng.permutation(len(faces))]
    turned = rng.random(len(faces)) < 0.3
    faces[turned] = faces[turned][:, ::-1]
    edges, face_edges = edge_topology(faces)
    labels, flip, orientable = oriented_components(faces, face_edges, len(edges))
    half = edge_half_edges(face_edges, len(edges))
    inner = half[half[:, 1] >= 0] // 3
    graph = sp.coo_matrix((np.ones(len(inner)), (inner[:, 0], inner[:, 1])),
                          shape=(len(faces), len(faces)))
    assert np.array_equal(labels, connected_components(graph, directed=False)[1])
    assert orientable.all()
    fixed = faces.copy()
    fixed[flip] = fixed[flip][:, ::-1]
    d = fixed[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    assert len(np.unique(d, axis=0)) == len(d)  # every inner edge once each way
    first = np.zeros(len(faces), bool)  # each component's first face keeps its winding
    first[np.unique(labels, return_index=True)[1]] = True
    assert not flip[first].any()
