"""Geodesic relaxation of the texture mesh: the triangle shape measure by hand, and what a round
does to the shared meshes' distortion."""

import numpy as np
import pytest

from tests.conftest import shared_mesh
from tests.surface.conftest import make_texture_mesh
from tritex import Options, SurfaceOptions, TilingOptions, tile_surface
from tritex import tolerances as tol
from tritex.surface.texture_mesh.conformal_relax import tangent_frames
from tritex.surface.tiling.geodesic_relax import (
    RELAX_MOVES,
    _star_kernel,
    geodesic_star_triangles,
    relaxed_texture_mesh,
    shape_distortion_p95,
    triangle_shape_distortion,
)
from tritex.surface.tiling.loop import _cut, _Run
from tritex.surface.tiling.options import GeodesicRelaxOptions

DEFAULTS = Options()
RELAX = DEFAULTS.texture_mesh.relax


def test_shape_distortion_by_hand():
    # Equilateral: 1; right isosceles with legs 1 onto the unit tile: J = [[1, 1/2], [0, sqrt3/2]]
    # has |J|_F^2 = 2 and det = sqrt3/2, so sigma1/sigma2 = (2 + 1) / sqrt3 = sqrt3.
    d, area = triangle_shape_distortion(np.array([[2.0, 2.0, 2.0], [1.0, np.sqrt(2), 1.0]]))
    assert d == pytest.approx([1.0, np.sqrt(3)], abs=1e-12)
    assert area == pytest.approx([np.sqrt(3), 0.5], abs=1e-12)
    # Scale does not matter, a degenerate triangle is infinitely distorted.
    assert triangle_shape_distortion(np.array([[3.0, 3.0, 3.0]]))[0] == pytest.approx(1.0)
    assert np.isinf(triangle_shape_distortion(np.array([[1.0, 1.0, 2.0]]))[0][0])


def test_geodesic_star_triangle_by_hand():
    # Log vectors at 0 and 90 degrees, all three geodesic sides 1: the equilateral triangle's
    # 60 degrees at the centre, centred on the 45 degree bisector (15 and 75 degrees).
    q = geodesic_star_triangles(np.array([[2.0, 0.0]]), np.array([[0.0, 3.0]]),
                                np.array([[1.0, 1.0, 1.0]]))
    r15, r75 = np.radians(15.0), np.radians(75.0)
    assert q[0] == pytest.approx([np.cos(r15), np.sin(r15), np.cos(r75), np.sin(r75)], abs=1e-12)


def test_star_step_recentres_a_regular_hexagon():
    # A vertex 0.1 off the centre of a regular hexagon: the least MIPS energy is at the centre.
    off = np.array([0.1, -0.05])
    a = np.radians(60.0 * np.arange(6))
    h = np.stack([np.cos(a), np.sin(a)], axis=1)
    q = np.concatenate([h - off, np.roll(h, -1, axis=0) - off], axis=1)
    start, star = np.array([0, 6, 6]), np.arange(6)
    step, ok = _star_kernel(q, start, star, np.array([True, True]), RELAX.area_floor,
                            RELAX.newton_steps, RELAX.backtracks)
    assert ok.tolist() == [True, False]  # vertex 1 has no star
    assert step[0] == pytest.approx(-off, abs=1e-9)
    q[0, 0] = np.nan  # an unknown log vector: no step
    assert not _star_kernel(q, start, star, np.array([True, False]), RELAX.area_floor,
                            RELAX.newton_steps, RELAX.backtracks)[1].any()


def test_tangent_frames_are_right_handed_orthonormal():
    n = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.6, 0.0, -0.8]])
    e1, e2 = tangent_frames(n)
    for u, w in ((e1, e1), (e2, e2)):
        assert np.einsum("ij,ij->i", u, w) == pytest.approx(1.0, abs=1e-12)
    assert np.abs(np.einsum("ij,ij->i", e1, n)).max() < 1e-12
    assert np.abs(np.einsum("ij,ij->i", e2, n)).max() < 1e-12
    assert np.cross(e1, e2) == pytest.approx(n, abs=1e-12)


@pytest.mark.parametrize("move", RELAX_MOVES)
def test_a_round_moves_interior_vertices_of_distorted_triangles_only(move):
    import igl

    tm = make_texture_mesh("stanford-bunny", 0.03)
    tiling = tile_surface(tm.mesh, tm)
    tm = tiling.texture_mesh
    cut = _cut(_Run(tm.mesh, SurfaceOptions(), {"geodesics": 0.0, "cut": 0.0}), tm)
    relaxed = relaxed_texture_mesh(tm, cut.paths, move)
    moved = tm.moved_in(relaxed)
    d, _ = triangle_shape_distortion(cut.paths.length[tm.triangle_edges])
    candidates = np.zeros(len(moved), bool)
    candidates[tm.triangles[d > DEFAULTS.tiling.relax.distortion].ravel()] = True
    assert moved.any() and not (moved & ~candidates).any()
    assert not (moved & tm.on_boundary).any()
    d2, _, _ = igl.point_mesh_squared_distance(relaxed.positions, tm.mesh.vertices,
                                               tm.mesh.faces)
    assert np.sqrt(d2.max()) <= tol.ON_SURFACE_REL * tm.mesh.diagonal
    assert np.array_equal(relaxed.triangles, tm.triangles)


@pytest.mark.parametrize("name, before, after", [
    # Measured with the MIPS refinement (uv_mips); before it, with shared sides reparameterised
    # by LSCM alone: 1.436 -> 1.299, 1.483 -> 1.314, 1.557 -> 1.433; with arc-length sides
    # 1.498 -> 1.406, 1.602 -> 1.463 and 1.841 -> 1.696.
    ("fandisk", 1.41, 1.30),  # measured 1.417 -> 1.293
    ("stanford-bunny", 1.42, 1.31),  # measured 1.425 -> 1.299
    ("armadillo", 1.49, 1.40),  # measured 1.498 -> 1.395 (claw tips refined first)
])
def test_relaxation_lowers_the_conformal_p95(name, before, after):
    mesh = shared_mesh(name)
    tm = make_texture_mesh(name, 0.03)
    relaxed = tile_surface(mesh, tm)
    plain = tile_surface(mesh, tm, options=SurfaceOptions(
        tiling=TilingOptions(relax=GeodesicRelaxOptions(rounds=0))))
    assert plain.figures.relax_rounds == 0 and relaxed.figures.relax_rounds >= 1
    assert plain.figures.distortion["conformal_p95"] >= before
    assert relaxed.figures.distortion["conformal_p95"] <= after
    assert relaxed.figures.distortion["flipped_faces"] == 0
    assert relaxed.figures.crossing_chords == 0


def test_meshes_below_the_bar_are_not_relaxed():
    tm = make_texture_mesh("spot", 0.03)
    tiling = tile_surface(tm.mesh, tm)
    cut = _cut(_Run(tm.mesh, SurfaceOptions(), {"geodesics": 0.0, "cut": 0.0}),
               tiling.texture_mesh)
    assert shape_distortion_p95(tiling.texture_mesh, cut.paths) <= DEFAULTS.tiling.relax.above_p95
    assert tiling.figures.relax_rounds == 0
