"""Remeshing very fine components from a decimated copy."""

import numpy as np

from tests.conftest import shared_mesh
from tests.surface.conftest import hexagon
from tritex import Options, TextureMeshOptions, mesh_from_arrays, texture_mesh
from tritex import tolerances as tol
from tritex.mesh.topology import edge_topology
from tritex.metrics.texture_mesh_quality import facing
from tritex.surface.texture_mesh.options import ProxyOptions
from tritex.surface.texture_mesh.proxy import remesh_source, split_long_edges
from tritex.surface.texture_mesh.thickness import thin_vertices

DEFAULTS = Options()
TM = DEFAULTS.texture_mesh


# Let the shared meshes (a few thousand faces) count as very fine.
PROXY_FOR_SMALL_MESHES = TextureMeshOptions(proxy=ProxyOptions(min_faces=0))


def euler(v, f):
    return len(v) - len(edge_topology(f)[0]) + len(f)


def test_small_or_open_components_are_remeshed_from_themselves():
    spot = shared_mesh("spot")
    v, f = remesh_source(spot, 0.05 * spot.diagonal)
    assert v is spot.vertices and f is spot.faces  # 5.8k faces: below PROXY_MIN_FACES


def test_open_fine_component_is_decimated_keeping_loops_thin_parts_and_topology():
    bunny = shared_mesh("stanford-bunny")  # 69k faces, 5 holes
    length = 0.02 * bunny.diagonal
    v, f = remesh_source(bunny, length)
    target = TM.proxy.faces_per_triangle * bunny.area / (np.sqrt(3) / 4 * length**2)
    assert len(f) <= 0.5 * len(bunny.faces) and abs(len(f) - target) <= 0.01 * target
    assert euler(v, f) == euler(bunny.vertices, bunny.faces)
    copy = mesh_from_arrays(v, f)
    assert len(copy.boundary_loops) == len(bunny.boundary_loops)
    for ours, theirs in zip(sorted(copy.boundary_loops, key=len),
                            sorted(bunny.boundary_loops, key=len), strict=True):
        assert sorted(map(tuple, v[ours])) == sorted(map(tuple, bunny.vertices[theirs]))
    # The faces on thin parts and round the holes are the input's own, bit for bit.
    from scipy.spatial import cKDTree

    rim = bunny.vertices[np.concatenate(bunny.boundary_loops)]
    near = cKDTree(rim).query(bunny.vertices)[0]
    kept = (thin_vertices(bunny, length) | (near <= TM.proxy.open_rim * length))[bunny.faces]
    theirs = {tuple(sorted(map(tuple, t))) for t in bunny.vertices[bunny.faces[kept.any(1)]]}
    ours = {tuple(sorted(map(tuple, t))) for t in v[f]}
    assert theirs <= ours


def test_open_component_below_the_bar_is_remeshed_from_itself():
    alligator = shared_mesh("alligator")  # 6k faces
    v, f = remesh_source(alligator, 0.02 * alligator.diagonal)
    assert len(v) == len(alligator.vertices) and np.array_equal(f, alligator.faces)


def test_a_quadric_fin_is_dropped():
    from tritex.surface.texture_mesh.proxy import _without_fins

    v = np.eye(5, 3)
    f = np.array([[0, 1, 2], [1, 3, 2], [2, 3, 4], [3, 2, 4]])  # the last two, one either way
    u, g = _without_fins(v, f)
    assert np.array_equal(u, v[:4]) and np.array_equal(g, f[:2])


def test_closed_fine_component_is_decimated_keeping_its_topology():
    spot = shared_mesh("spot")
    length = 0.05 * spot.diagonal
    v, f = remesh_source(spot, length, PROXY_FOR_SMALL_MESHES)
    target = TM.proxy.faces_per_triangle * spot.area / (np.sqrt(3) / 4 * length**2)
    assert abs(len(f) - target) <= 2  # decimation stops within a collapse of the count
    assert euler(v, f) == euler(spot.vertices, spot.faces)


def test_texture_mesh_from_a_proxy_lies_on_the_input():
    spot = shared_mesh("spot")
    tm = texture_mesh(spot, scale=0.05, options=PROXY_FOR_SMALL_MESHES)
    q = tm.summary()
    d2 = spot.aabb.squared_distance(spot.vertices, spot.faces, tm.positions)[0]
    assert np.sqrt(d2.max()) <= tol.ON_SURFACE_REL * spot.diagonal
    assert facing(tm.positions, tm.triangles, spot.face_normals[tm.host_face]).min() > 0
    assert tm.as_mesh().component_euler().sum() == spot.component_euler().sum()
    assert abs(q["count_ratio"] - 1) <= 0.10 and q["edge_length_cv"] <= 0.15
    assert q["frac_angle_below_30"] <= 0.01


def test_a_quadric_copy_that_breaks_the_topology_is_replaced_by_libigls(monkeypatch):
    import fast_simplification

    spot = shared_mesh("spot")
    length = 0.05 * spot.diagonal

    def one_face_turned(vertices, faces, **kwargs):  # the orientation broken on one face
        f = np.array(faces, np.int64)
        f[0] = f[0, ::-1]
        return vertices, f

    monkeypatch.setattr(fast_simplification, "simplify", one_face_turned)
    v, f = remesh_source(spot, length, PROXY_FOR_SMALL_MESHES)
    target = TM.proxy.faces_per_triangle * spot.area / (np.sqrt(3) / 4 * length**2)
    assert abs(len(f) - target) <= 2  # libigl's decimation, not the turned copy of spot
    assert euler(v, f) == euler(spot.vertices, spot.faces)


def test_closed_manifold_check_on_a_tetrahedron():
    from tritex.surface.texture_mesh.proxy import _is_closed_manifold

    v = np.eye(4, 3)
    f = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    assert _is_closed_manifold(v, f, 2)
    assert not _is_closed_manifold(v, f, 0)  # another Euler characteristic
    assert not _is_closed_manifold(v, f[:3], 1)  # open: a hole where face 3 was
    assert not _is_closed_manifold(v, np.vstack([f[:3], f[3, ::-1]]), 2)  # one face turned
    assert not _is_closed_manifold(np.eye(5, 3), f, 2)  # an unused vertex


def test_split_long_edges_by_hand():
    # A right triangle with legs 1: all three sides over 0.8, so one red split, whose sides
    # (0.5 and 0.71) are short enough.
    v = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    u, g = split_long_edges(v, np.array([[0, 1, 2]]), 0.8)
    assert len(u) == 6 and len(g) == 4
    assert np.array_equal(u[:3], v)
    assert sorted(map(tuple, u[3:].tolist())) == [(0, 0.5, 0), (0.5, 0, 0), (0.5, 0.5, 0)]
    e = u[g[:, [1, 2, 0]]] - u[g]
    assert np.linalg.norm(e, axis=2).max() <= 0.8
    normal = np.cross(e[:, 0], -e[:, 2])
    assert np.allclose(normal[:, 2], 0.25)  # each a quarter of the area, facing +z


def test_open_part_of_few_long_faces_is_split_for_the_remesher():
    # The remesher splits no edge at a boundary vertex: from the 6 faces as they are, the
    # texture mesh was 60 triangles fanned from the centre (600 nominal).
    part = hexagon()
    v, f = remesh_source(part, 0.1)
    e = v[f[:, [1, 2, 0]]] - v[f]
    assert np.linalg.norm(e, axis=2).max() <= TM.remesh.source_max_edge * 0.1
    q = texture_mesh(part, edge_length=0.1).summary()
    assert abs(q["count_ratio"] - 1.0) <= 0.10
    assert q["edge_length_cv"] <= 0.15
