"""Repair of defective texture edges: intrinsic-Delaunay flips, then bisection; end to end."""

import numpy as np
import pytest

import tritex
from tests.conftest import shared_mesh
from tests.surface.conftest import make_texture_mesh
from tritex import tolerances as tol
from tritex.surface.texture_mesh.triangulation import TextureMesh, apart_from_vertices
from tritex.surface.tiling.loop import _cut, _Run
from tritex.surface.tiling.options import RepairOptions
from tritex.surface.tiling.repair import (
    _corner_angles,
    _flip_non_delaunay,
    _path_point,
    repair_texture_mesh,
)

MAX_CORNER = RepairOptions().flip_max_corner_deg


def cut_of(tm):
    """The tiling loop's cut of ``tm``, with the default options."""
    return _cut(_Run(tm.mesh, tritex.SurfaceOptions(), {"geodesics": 0.0, "cut": 0.0}), tm)



def test_corner_angles_of_an_equilateral_and_a_flat_triangle():
    a = _corner_angles(np.array([[1.0, 1.0, 1.0], [1.0, 1.0, 2.0]]))
    assert np.allclose(a[0], np.pi / 3)
    # Sides 0-1 and 1-2 of length 1, 2-0 of length 2: flat, 180 degrees at corner 1.
    assert np.isclose(a[1, 1], np.pi)


def test_edge_through_the_opposite_corner_is_flipped():
    tm = make_texture_mesh("spot", 0.05)
    e = 10
    left = np.flatnonzero((tm.triangle_edges == e).any(axis=1))
    length = np.ones(len(tm.edges))
    # The triangle on one side is flat: its two other sides add up to edge e.
    length[e] = 2.0
    triangles, flipped = _flip_non_delaunay(tm, length, np.array([e]), frozenset(), MAX_CORNER)
    assert flipped.tolist() == [e]
    assert np.array_equal(np.delete(triangles, left, 0), np.delete(tm.triangles, left, 0))
    tris = triangles[left].tolist()
    edges = {tuple(sorted(x)) for t in tris for x in zip(t, t[1:] + t[:1], strict=True)}
    assert tuple(tm.edges[e]) not in edges


def test_folded_texture_mesh_is_repaired_or_refused():
    """Moving a texture vertex over its neighbours makes geodesics cross: found, counted, and
    the tiling either comes back valid or fails with a clear error."""
    tm = make_texture_mesh("spot", 0.03)
    nbr = tm.edges[tm.edges[:, 0] == 50, 1][0]
    faces, bary = tm.host_face.copy(), tm.bary.copy()
    faces[50], bary[50] = tm.host_face[nbr], 0.5 * tm.bary[nbr] + 0.5 / 3
    bad = TextureMesh(tm.mesh, faces, bary, tm.triangles, tm.edge_length, tm.on_boundary)
    try:
        t = tritex.tile_surface(tm.mesh, bad)
    except tritex.TritexError as err:
        assert "finer texture scale" in str(err)
        return
    assert t.figures.defective_edges_found > 0 and t.figures.repair_rounds > 0
    assert t.figures.crossing_chords == 0 and (t.face_patch >= 0).all()


def test_a_repaired_texture_mesh_keeps_what_it_says_of_its_refinement():
    from dataclasses import replace

    tm = replace(make_texture_mesh("woody", 0.02), thin_parts_refined=True)
    t = tritex.tile_surface(tm.mesh, tm)
    assert t.figures.repair_rounds >= 1  # woody at 0.02 needs one round
    assert t.texture_mesh.thin_parts_refined


@pytest.mark.parametrize("method", ["harmonic", "geodesic"])
def test_repaired_tiling_is_complete(method):
    tm = make_texture_mesh("spot", 0.03)
    t = tritex.tile_surface(tm.mesh, tm, options=tritex.SurfaceOptions(
        uv=tritex.UVOptions(method=method)))
    assert np.array_equal(np.unique(t.face_patch), np.arange(len(t.texture_mesh.triangles)))


def test_flip_never_brings_back_an_edge_flipped_away():
    tm = make_texture_mesh("spot", 0.05)
    e = 10
    length = np.ones(len(tm.edges))
    length[e] = 2.0
    triangles, flipped = _flip_non_delaunay(tm, length, np.array([e]), frozenset(), MAX_CORNER)
    new = {tuple(sorted(x)) for t in triangles.tolist() for x in zip(t, t[1:] + t[:1],
                                                                       strict=True)}
    new -= {tuple(x) for x in tm.edges.tolist()}
    (x, y), = new
    _, again = _flip_non_delaunay(tm, length, np.array([e]), frozenset({("edge", x, y)}),
                                  MAX_CORNER)
    assert flipped.tolist() == [e] and again.tolist() == []


def test_hugging_boundary_vertices_slide_to_where_their_geodesic_leaves_the_loop():
    """Woody's boundary is a sawtooth: geodesics to some boundary texture vertices run round
    a reflex boundary vertex first. Each such vertex slides onto that boundary vertex, and
    the geodesics no longer share the loop."""
    from tritex.surface.tiling.repair import _boundary_nodes, _boundary_slides

    tm = make_texture_mesh("woody", 0.03)
    cut = cut_of(tm)
    assert len(cut.bad_edges) > 0
    vertex, node = _boundary_slides(tm, cut.paths, cut.bad_edges)
    assert len(vertex) > 0 and tm.on_boundary[vertex].all()
    assert _boundary_nodes(tm.mesh, cut.paths.nodes)[node].all()
    repaired, visited = repair_texture_mesh(tm, cut.paths, cut.bad_edges)
    assert len(visited) == len(vertex)
    assert np.array_equal(repaired.triangles, tm.triangles)
    again = cut_of(repaired)
    assert len(again.bad_edges) == 0


def test_a_slide_asked_back_splits_the_boundary_edge_instead():
    from tritex.surface.tiling.repair import _boundary_slides, _node_surface_points, _place

    tm = make_texture_mesh("woody", 0.03)
    cut = cut_of(tm)
    vertex, node = _boundary_slides(tm, cut.paths, cut.bad_edges)
    faces, bary = _node_surface_points(tm.mesh, cut.paths.nodes, node)
    seen = frozenset({(int(vertex[0]), _place(faces[0], bary[0]))})
    repaired, _ = repair_texture_mesh(tm, cut.paths, cut.bad_edges, seen)
    assert len(repaired.host_face) == len(tm.host_face) + 1 and repaired.on_boundary[-1]
    assert len(repaired.triangles) == len(tm.triangles) + 1
    assert np.array_equal(repaired.positions[: len(tm.host_face)], tm.positions)


def test_crossings_on_thin_limbs_are_repaired_by_refining_there():
    # The armadillo at 0.05: geodesics cross on fingers thinner than L, which bisection made
    # worse (368 defective edges after 12 rounds); remeshing the limb denser tiles it.
    tm = make_texture_mesh("armadillo", 0.05)
    t = tritex.tile_surface(tm.mesh, tm)
    assert t.figures.crossing_chords == 0 and (t.face_patch >= 0).all()
    assert len(t.texture_mesh.refined_near) > 0 and t.figures.repair_rounds <= 6


def test_defective_edges_too_short_to_bisect_leave_nothing_to_repair(monkeypatch):
    from dataclasses import replace

    import tritex.surface.tiling.repair as repair
    tm = make_texture_mesh("spot", 0.05)
    paths = cut_of(tm).paths
    monkeypatch.setattr(repair, "refine_thin_parts_near", lambda tm, points, options: None)
    bad = np.array([10, 20])
    # Every side 0.1 L: equilateral (nothing to flip) and too short to bisect again.
    short = replace(paths, length=np.full(len(paths.length), 0.1 * tm.edge_length))
    assert repair_texture_mesh(tm, short, bad)[0] is None
    longer = replace(paths, length=np.full(len(paths.length), 0.2 * tm.edge_length))
    assert len(repair_texture_mesh(tm, longer, bad)[0].host_face) > len(tm.host_face)  # bisected


@pytest.mark.parametrize("seed", [0, 1])
def test_repair_never_puts_two_texture_vertices_at_one_place(seed):
    # The alligator at 0.1 (L = 102 on a body 176 tall) takes 4 repair rounds: with equal
    # boundary chords, seed 1 once had a slide put a boundary vertex on the next one (its
    # geodesic hugged the rim up to it), a broken texture mesh refused as a bad parameter.
    from scipy.spatial import cKDTree

    mesh = shared_mesh("alligator")
    tiling = tritex.tile_surface(mesh, tritex.texture_mesh(mesh, scale=0.1, seed=seed))
    assert tiling.figures.repair_rounds > 0
    x = tiling.texture_mesh.positions
    gap = cKDTree(x).query(x, k=2)[0][:, 1].min()
    assert gap >= tol.REPAIR_MIN_GAP * tiling.texture_mesh.edge_length


def test_placesapart_from_vertices():
    tm = make_texture_mesh("spot", 0.05)
    x, gap = tm.positions, 0.01 * tm.edge_length  # REPAIR_MIN_GAP
    points = np.stack([x[3], x[3] + [0.5 * gap, 0, 0], x[7] + [3 * gap, 0, 0],
                       x[7] + [3 * gap, 0, 0.2 * gap]])
    assert apart_from_vertices(tm, points, np.zeros(0, np.int64)).tolist() == [
        False, False, False, False]  # on a vertex, near one, and two points on one another
    assert apart_from_vertices(tm, points[:3], np.array([3, 3, 7])).tolist() == [
        False, False, True]  # the vertex moving there does not count, but both can't go
    assert apart_from_vertices(tm, points[[0, 2]], np.array([3, 7])).tolist() == [True, True]


def test_path_point_at_a_fraction_of_the_length():
    pos = np.array([[0.0, 0, 0], [1, 0, 0], [1, 3, 0]])
    path = np.array([0, 1, 2])
    assert np.allclose(_path_point(pos, path), [1, 1, 0])
    assert np.allclose(_path_point(pos, path, 0.25), [1, 0, 0])
    assert np.allclose(_path_point(pos, path, 0.125), [0.5, 0, 0])
