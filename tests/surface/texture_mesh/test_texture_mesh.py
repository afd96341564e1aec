"""The texture mesh (tritex.surface.texture_mesh, tritex.surface.texture_mesh.remesh)."""

import numpy as np
import pytest

from tests.conftest import ALL_MESHES, CLOSED_MESHES, shared_mesh
from tritex import ParameterError, mesh_from_arrays, texture_mesh
from tritex.metrics.texture_mesh_quality import facing, triangle_angles_deg
from tritex.surface.texture_mesh.options import SlideOptions

ON_SURFACE_TOL = 1e-9  # x diagonal


def unit_square(n=4):
    """The unit square in z = 0 as an n x n grid of quads, two triangles each."""
    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    v = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    i = np.arange(n * (n + 1)).reshape(n, n + 1)[:, :n].ravel()
    f = np.r_[np.stack([i, i + 1, i + n + 2], 1), np.stack([i, i + n + 2, i + n + 1], 1)]
    return mesh_from_arrays(v, f)


def regular_tetrahedron():
    v = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float)
    return mesh_from_arrays(v, [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])


def test_unit_square_hand_computed():
    mesh = unit_square()
    tm = texture_mesh(mesh, edge_length=0.25)
    x = tm.positions
    # Flat: every vertex in the plane and inside the square; boundary vertices on its sides.
    assert np.abs(x[:, 2]).max() == 0.0
    assert x[:, :2].min() >= 0.0 and x[:, :2].max() <= 1.0
    on_side = np.isclose(x[:, :2], 0.0, atol=1e-12) | np.isclose(x[:, :2], 1.0, atol=1e-12)
    assert (on_side.any(axis=1) == tm.on_boundary).all()
    # Perimeter 4 at spacing 0.25: 16 arcs, but chords that cut a corner are shorter, so
    # equal chords near L take 15 or 16 edges (the corners need not be vertices).
    loops = tm.as_mesh().boundary_loops
    assert len(loops) == 1 and len(loops[0]) in (15, 16)
    # Resampled at chords within [0.9, 1.15] L, then slid along the sides to better triangles
    # within SlideOptions.edge_range x L.
    chords = np.linalg.norm(x[np.roll(loops[0], -1)] - x[loops[0]], axis=1)
    lo, hi = SlideOptions().edge_range
    assert chords.min() >= lo * 0.25 and chords.max() <= hi * 0.25
    # Euler characteristic of a disk; area / (sqrt(3)/4 L^2) = 36.95 triangles, within 10%.
    assert tm.as_mesh().component_euler().tolist() == [1]
    assert abs(len(tm.triangles) / (1 / (np.sqrt(3) / 4 * 0.25**2)) - 1) <= 0.10
    # All counter-clockwise seen from +z, like the square.
    p = x[tm.triangles]
    cross_z = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])[:, 2]
    assert (cross_z > 0).all()
    assert triangle_angles_deg(p).min() >= 30.0


def test_tetrahedron_hand_computed():
    mesh = regular_tetrahedron()  # edge length 2 sqrt 2, area 8 sqrt 3
    tm = texture_mesh(mesh, edge_length=0.7)
    assert tm.as_mesh().component_euler().tolist() == [2]
    assert not tm.refinements
    # 8 sqrt(3) / (sqrt(3) / 4 x 0.49) = 65.3 equilateral triangles of edge 0.7 cover it (at
    # L = 1 triangles fold over its corners and it is refined).
    assert abs(len(tm.triangles) / 65.3 - 1) <= 0.25
    assert (facing(tm.positions, tm.triangles, mesh.face_normals[tm.host_face]) > 0).all()
    # Every vertex lies on one of the four planes |x| + ... : check via barycentrics.
    assert np.allclose(tm.bary.sum(axis=1), 1.0) and (tm.bary >= 0).all()


def test_exactly_one_size_control():
    mesh = unit_square()
    with pytest.raises(ParameterError, match="exactly one"):
        texture_mesh(mesh)
    with pytest.raises(ParameterError, match="exactly one"):
        texture_mesh(mesh, scale=0.1, patches=100)
    with pytest.raises(ParameterError, match="'scale' - value '2.0'"):
        texture_mesh(mesh, scale=2.0)
    with pytest.raises(ParameterError, match="'patches' - value '1.5'"):
        texture_mesh(mesh, patches=1.5)
    with pytest.raises(ParameterError, match="'seed'"):
        texture_mesh(mesh, scale=0.1, seed=-1)


def test_patches_control_sets_the_count():
    tm = texture_mesh(unit_square(), patches=60)
    assert abs(len(tm.triangles) / 60 - 1) <= 0.15


def test_deterministic_per_seed():
    mesh = shared_mesh("woody")
    a = texture_mesh(mesh, scale=0.05, seed=3)
    b = texture_mesh(mesh, scale=0.05, seed=3)
    assert np.array_equal(a.triangles, b.triangles) and np.array_equal(a.bary, b.bary)


@pytest.fixture(scope="module", params=[0.02, 0.05], ids=["s0.02", "s0.05"])
def scale(request):
    return request.param


@pytest.mark.parametrize("name", ALL_MESHES)
def test_invariants_on_shared_meshes(name, scale):
    mesh = shared_mesh(name)
    tm = texture_mesh(mesh, scale=scale)
    tmesh = tm.as_mesh()
    # Topology per component: Euler characteristic and boundary loops.
    assert tmesh.component_euler().sum() == mesh.component_euler().sum()
    assert len(tmesh.boundary_loops) == len(mesh.boundary_loops)
    assert (tmesh.edge_face_count <= 2).all()
    # On the surface: barycentrics valid, boundary vertices exactly on input boundary edges.
    assert (tm.bary >= 0).all() and np.allclose(tm.bary.sum(axis=1), 1.0, atol=1e-12)
    import igl

    d, _, _ = igl.point_mesh_squared_distance(tm.positions, mesh.vertices, mesh.faces)
    assert np.sqrt(d.max()) <= ON_SURFACE_TOL * mesh.diagonal
    # Every triangle facing the way the surface under it does (the one laid sideways across
    # the bunny's ear tip and the one across an armadillo finger at 0.05 are split and
    # collapsed away: surface/sideways.py).
    cos = facing(tm.positions, tm.triangles, mesh.face_normals[tm.host_face])
    assert cos.min() > 0
    q = tm.summary()
    assert q["sideways_triangles"] == 0
    # The bunny's smallest holes are 2.4-5 L round: they take more, shorter boundary edges (down
    # to BOUNDARY_EDGE_MIN x L) so that no arc bulges into the surface; at 0.05 the smallest is
    # 0.9 L across and wiggles, a triangle of 0.61 L sides (0.45 L from its drawn phase).
    assert q["min_angle_deg"] >= 15.0
    assert q["boundary_edge_min_over_L"] is None or q["boundary_edge_min_over_L"] >= 0.5
    assert abs(q["count_ratio"] - 1) <= 0.10
    if name in CLOSED_MESHES:
        assert q["frac_angle_below_30"] <= 0.01
        assert q["edge_length_cv"] <= 0.15
    else:
        assert q["frac_angle_below_30"] <= 0.03
        # Measured: bunny 0.129 / 0.145, woody 0.129 / 0.145, alligator 0.140 / 0.136. The
        # alligator at 0.05 (L = 51, its jaw 25 wide, its body 2.1 L tall) was 0.187 before the
        # connectivity search of surface/edge_spread.py.
        assert q["edge_length_cv"] <= 0.15


def test_boundary_vertices_lie_on_input_boundary():
    mesh = shared_mesh("stanford-bunny")
    tm = texture_mesh(mesh, scale=0.02)
    boundary_edges = mesh.edges[mesh.edge_face_count == 1]
    a, b = mesh.vertices[boundary_edges[:, 0]], mesh.vertices[boundary_edges[:, 1]]
    x = tm.positions[tm.on_boundary]
    ab = b - a
    t = np.clip(np.einsum("pkd,kd->pk", x[:, None] - a[None], ab) / (ab * ab).sum(1), 0, 1)
    dist = np.linalg.norm(x[:, None] - (a[None] + t[..., None] * ab[None]), axis=2).min(axis=1)
    assert dist.max() <= ON_SURFACE_TOL * mesh.diagonal
    q = tm.summary()
    assert q["boundary_edge_min_over_L"] >= 0.35  # small holes: see the invariants test
    assert q["frac_angle_below_30"] <= 0.03 and q["min_angle_deg"] >= 10.0
    assert q["edge_length_cv"] <= 0.15


def torus(R, r, n=64, m=16):
    """A torus of radii R and r as an n x m grid (closed, genus 1)."""
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, n, endpoint=False),
                       np.linspace(0, 2 * np.pi, m, endpoint=False), indexing="ij")
    ring = R + r * np.cos(v)
    x = np.stack([ring * np.cos(u), ring * np.sin(u), r * np.sin(v)], -1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    a, b = i * m + j, (i + 1) % n * m + j
    c, d = (i + 1) % n * m + (j + 1) % m, i * m + (j + 1) % m
    f = np.r_[np.stack([a.ravel(), b.ravel(), c.ravel()], 1),
              np.stack([a.ravel(), c.ravel(), d.ravel()], 1)]
    return mesh_from_arrays(x, f)


def test_too_coarse_for_a_thin_handle_refines_the_component():
    mesh = torus(1.0, 0.05)  # the tube is 0.31 round: an edge length of 0.3 cannot wrap it
    tm = texture_mesh(mesh, edge_length=0.3)
    assert len(tm.refinements) == 1
    r = tm.refinements[0]
    assert r.component == 0 and r.edge_length < 0.3 and "thinner than L" in r.reason
    assert tm.as_mesh().component_euler().tolist() == [0]
    assert tm.summary()["sideways_triangles"] == 0
    assert tm.summary()["refined_components"][0]["edge_length"] == r.edge_length


def test_fine_enough_torus_is_not_refined():
    tm = texture_mesh(torus(1.0, 0.3), edge_length=0.15)
    assert tm.refinements == () and tm.as_mesh().component_euler().tolist() == [0]


def test_thin_parts_are_found_by_their_thickness():
    from tritex.surface.texture_mesh.thickness import thin_vertices

    tube = torus(1.0, 0.1)  # 0.2 thick
    assert thin_vertices(tube, 0.1).all()  # thinner than 3 x 0.1
    assert not thin_vertices(tube, 0.05).any()  # thicker than 3 x 0.05


def test_refine_thin_makes_thin_parts_denser():
    mesh = torus(1.0, 0.1)
    plain = texture_mesh(mesh, edge_length=0.1)
    dense = texture_mesh(mesh, edge_length=0.1, refine_thin=True)
    assert dense.thin_parts_refined and dense.summary()["thin_parts_refined"]
    assert len(dense.triangles) > 4 * len(plain.triangles)  # ~ THIN_REFINE^2 on a thin tube
    assert dense.as_mesh().component_euler().tolist() == [0]


def test_thin_parts_near_given_points_are_refined_once():
    from tritex.surface.texture_mesh.remesh import refine_thin_parts_near

    tm = texture_mesh(torus(1.0, 0.1), edge_length=0.1)  # 0.2 thick: thin at L = 0.1
    at = tm.positions[:1]
    dense = refine_thin_parts_near(tm, at)
    assert len(dense.triangles) > len(tm.triangles) and dense.summary()["thin_parts_refined"]
    assert dense.as_mesh().component_euler().tolist() == [0]
    assert np.array_equal(dense.refined_near, at)
    assert refine_thin_parts_near(dense, at) is None  # already refined there
    thick = texture_mesh(torus(1.0, 0.3), edge_length=0.1)  # 0.6 thick: not thin
    assert refine_thin_parts_near(thick, thick.positions[:1]) is None


def test_a_thin_part_no_denser_remesh_makes_valid_is_left_for_other_repairs(monkeypatch):
    """A squashed spot's rim, sharper than every denser remesh tried, once raised "the
    component is degenerate or self-intersecting" from inside the tiling's repair."""
    from tritex.surface.texture_mesh import remesh
    from tritex.surface.texture_mesh.remesh import refine_thin_parts_near

    tm = texture_mesh(torus(1.0, 0.1), edge_length=0.1)
    monkeypatch.setattr(remesh, "_try_length", lambda *a: (None, "folded"))
    assert refine_thin_parts_near(tm, tm.positions[:1]) is None


def test_a_small_wiggly_hole_is_walked_from_the_phase_with_the_longest_short_chord():
    from tritex.surface.texture_mesh.remesh import (
        _equal_chords,
        _shortest_chord,
        equal_chord_parameters,
    )

    bunny = shared_mesh("stanford-bunny")
    loop = min(bunny.boundary_loops, key=len)  # 0.9 L across at scale 0.05, wiggling
    p, normals, length = bunny.vertices[loop], bunny.vertex_normals[loop], 0.05 * bunny.diagonal
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1))]
    drawn = _shortest_chord(p, s, _equal_chords(p, s, length, 0.25, normals))
    assert drawn < 0.45 * length  # measured 0.434 L
    got = _shortest_chord(p, s, equal_chord_parameters(p, s, length, 0.25, normals))
    assert got >= 0.5 * length


def test_a_fold_or_a_sliver_at_a_small_hole_is_redrawn_not_refined(monkeypatch):
    from tritex.surface.texture_mesh import remesh

    bunny = shared_mesh("stanford-bunny")
    draws = []
    try_length = remesh._try_length
    monkeypatch.setattr(remesh, "_try_length", lambda *a: draws.append(a[1]) or try_length(*a))
    # Seed 4 at 0.03: the first draw folds a triangle over the hole 4 L round, which no flip
    # mends (it was refined twice, to 8786 triangles); seed 33 at 0.05: its first draw had an
    # angle of 2.5 degrees.
    tm = texture_mesh(bunny, scale=0.03, seed=4)
    assert tm.refinements == () and len(draws) == 2 and draws[0] == draws[1]
    assert abs(tm.summary()["count_ratio"] - 1) <= 0.10
    draws.clear()
    tm = texture_mesh(bunny, scale=0.05, seed=33)
    assert len(draws) == 1 and tm.summary()["min_angle_deg"] >= 15  # settled by edge_spread.py
    # Without the edge-spread settle (its CV was over 0.15), the sliver is redrawn away.
    monkeypatch.setattr(remesh, "evened_edge_lengths", lambda draft, length, options: draft)
    draws.clear()
    tm = texture_mesh(bunny, scale=0.05, seed=33)
    assert len(draws) >= 2 and tm.summary()["min_angle_deg"] >= 15


def test_a_sliver_by_a_small_hole_is_collapsed_away(monkeypatch):
    from tritex.surface.texture_mesh import remesh

    bunny = shared_mesh("stanford-bunny")
    assert texture_mesh(bunny, scale=0.05, seed=11).summary()["min_angle_deg"] >= 15
    monkeypatch.setattr(remesh, "_without_slivers", lambda draft, length, options: draft)
    # An interior vertex 0.12 L from a vertex of the 1.5 L hole: 7.6 degrees after 3 draws.
    assert texture_mesh(bunny, scale=0.05, seed=11).summary()["min_angle_deg"] < 15
