"""Geodesic edges: paths recovered as input vertices, texture vertices and edge points."""

import numpy as np
import pytest

from tests.surface.conftest import grid_square, make_texture_mesh, texture_mesh_on_plane
from tritex import GeodesicOptions
from tritex.surface.cut.face_triangulation import EDGE
from tritex.surface.cut.geodesics import TracedBefore, geodesic_paths
from tritex.surface.cut.insert_points import insert_points


def trace(tm, options=GeodesicOptions()):
    ins = insert_points(tm.mesh, tm.host_face, tm.bary)
    none = np.zeros(len(tm.edges), bool)
    return ins, geodesic_paths(tm.mesh, ins, tm.edges, none, none, options=options)


def node_positions(mesh, paths):
    return np.concatenate([mesh.vertices, paths.nodes.positions(mesh)])


def test_straight_on_a_plane_through_vertices_and_along_edges():
    mesh = grid_square(8)
    # Corner-to-corner diagonals pass through grid vertices; the bottom edge runs along
    # mesh edges; the third joins two face interiors.
    pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.31, 0.77]]
    tm = texture_mesh_on_plane(mesh, pts, [[0, 1, 2], [0, 2, 3]])
    ins, paths = trace(tm)
    pos = node_positions(mesh, paths)
    for i, (a, b) in enumerate(tm.edges):
        p = pos[paths.path(i)]
        d = tm.positions[b] - tm.positions[a]
        # Every point on the straight segment, in order.
        off = np.cross(p - tm.positions[a], d)
        assert np.abs(off).max() < 1e-12
        s = (p - tm.positions[a]) @ d / (d @ d)
        assert (np.diff(s) > 0).all() and s[0] == 0 and abs(s[-1] - 1) < 1e-12
        assert np.isclose(paths.length[i], np.linalg.norm(d))
    diagonal = int(np.flatnonzero((tm.edges == [0, 2]).all(axis=1))[0])
    assert (paths.path(diagonal) < len(mesh.vertices)).all()  # only grid vertices
    n = len(mesh.vertices)
    extra = paths.node[paths.node >= n] - n
    on_edge = paths.nodes.kind[extra] == EDGE
    assert ((paths.nodes.t[extra][on_edge] > 0) & (paths.nodes.t[extra][on_edge] < 1)).all()


def test_paths_on_a_curved_mesh_lie_on_the_surface():
    import igl

    tm = make_texture_mesh("spot", 0.05)
    ins, paths = trace(tm)
    pos = node_positions(tm.mesh, paths)
    d2, _, _ = igl.point_mesh_squared_distance(pos[paths.node], tm.mesh.vertices, tm.mesh.faces)
    assert np.sqrt(d2.max()) < 1e-9 * tm.mesh.diagonal
    chord = np.linalg.norm(tm.positions[tm.edges[:, 0]] - tm.positions[tm.edges[:, 1]], axis=1)
    assert (paths.length >= chord - 1e-12).all()


def test_paths_on_a_small_mesh_far_from_the_origin_are_the_unit_ones_scaled():
    """geometry-central's tolerances are absolute: spot a ten-thousandth of its size, a
    thousand units out, once gave paths 0.03 edge lengths off the mesh (and a traceback)."""
    from dataclasses import replace

    from tritex.mesh import Mesh

    tm = make_texture_mesh("spot", 0.05)
    scale, offset = 1e-4, np.array([1e3, -2e3, 5e2])
    far = Mesh(tm.mesh.vertices * scale + offset, tm.mesh.faces, "far spot")
    tm_far = replace(tm, mesh=far, edge_length=tm.edge_length * scale)
    _, paths = trace(tm)
    _, paths_far = trace(tm_far)
    assert np.array_equal(paths.ptr, paths_far.ptr)
    assert np.array_equal(paths.node, paths_far.node)
    assert np.allclose(paths_far.length, paths.length * scale, rtol=1e-6)


def test_a_path_ending_across_a_sliver_face_reaches_its_end_vertex():
    """The end vertex T lies 1e-11 beyond the edge the path reaches it through, the apex of a
    sliver face on the far side: the path's last point matches that edge first, and only its
    repeated copy (``_end_repeated``) reaches T."""
    from tritex.mesh import Mesh
    from tritex.surface.cut.geodesics import _end_repeated, _recover_paths

    eps = 1e-11
    v = np.array([[0.0, 0, 0], [2, -1, 0], [2, 1, 0], [2 + eps, 0, 0]])
    refined = Mesh(v, np.array([[0, 1, 2], [1, 3, 2]]))
    ends, trace = np.array([[0, 3]]), np.array([0])
    plain = [np.array([v[0], v[3]])]
    kind, elem, _, _ = _recover_paths(refined, plain, ends, trace, 1)
    assert kind[-1] == 1  # the edge 1-2, not the end: the path would not join its ends
    kind, elem, _, _ = _recover_paths(refined, [_end_repeated(plain[0])], ends, trace, 1)
    assert kind.tolist() == [0, 1, 0] and elem[-1] == 3


@pytest.mark.parametrize("region", [2.0, 0.3], ids=["local", "rim-reached"])
def test_paths_taken_over_from_an_earlier_round_equal_traced_ones(region):
    """A repair round keeps the paths of edges whose ends did not move and traces the others on
    the faces around them (falling back to the whole mesh when a path reaches the rim of those
    faces: a region of 0.3 chord lengths is too small for any); on the same texture mesh,
    keeping all of them or retracing those at moved vertices gives the same paths."""
    tm = make_texture_mesh("spot", 0.05)
    ins, paths = trace(tm)
    none = np.zeros(len(tm.edges), bool)
    moved = np.zeros(len(tm.host_face), bool)
    moved[::7] = True
    for mask in (np.zeros_like(moved), moved):
        before = TracedBefore(paths, tm.edges, ins.vertex_of_texture, len(ins.nodes.kind), mask)
        again = geodesic_paths(tm.mesh, ins, tm.edges, none, none, before,
                               GeodesicOptions(region=region))
        assert np.array_equal(again.ptr, paths.ptr)
        assert np.array_equal(again.node, paths.node)
        assert np.array_equal(again.nodes.t, paths.nodes.t)
        assert np.array_equal(again.length, paths.length)


@pytest.mark.parametrize("region, rings", [(2.0, 2), (0.05, 0)], ids=["cells", "rims-reached"])
def test_paths_traced_region_by_region_in_workers_equal_one_solver(region, rings):
    """A large mesh is traced region by region (the cells of groups of texture vertices) by
    worker processes: the same paths as one solver over all of it, also when paths reach their
    region's rim (no ring of cells round a group) and are traced again around themselves (a
    region of 0.05 chords, too small) and then over the whole mesh."""
    tm = make_texture_mesh("spot", 0.05)
    ins, paths = trace(tm)
    _, boxed = trace(tm, GeodesicOptions(chunked_faces=1000, chunk_faces=1500, region=region,
                                         cell_rings=rings))
    assert np.array_equal(boxed.ptr, paths.ptr)
    assert np.array_equal(boxed.node, paths.node)
    assert np.array_equal(boxed.length, paths.length)
