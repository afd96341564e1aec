"""Fans around vertices: bow-ties and cones touching at their apex split, manifold ones kept."""

import numpy as np

from tritex.mesh.topology import edge_topology, split_nonmanifold_vertices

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
