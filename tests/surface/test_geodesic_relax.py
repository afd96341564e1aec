"""Geodesic relaxation of the texture mesh: the triangle shape measure by hand, and what a round
does to the shared meshes' distortion."""

import numpy as np
import pytest

from tests.conftest import shared_mesh
from tests.surface.conftest import make_texture_mesh
from tritex import tile_surface
from tritex import tolerances as tol
from tritex.surface.geodesic_relax import (
    relaxed_texture_mesh,
    shape_distortion_p95,
    triangle_shape_distortion,
)
from tritex.surface.tiling import _cut


def test_shape_distortion_by_hand():
    # Equilateral: 1; right isosceles with legs 1 onto the unit tile: J = [[1, 1/2], [0, sqrt3/2]]
    # has |J|_F^2 = 2 and det = sqrt3/2, so sigma1/sigma2 = (2 + 1) / sqrt3 = sqrt3.
    d, area = triangle_shape_distortion(np.array([[2.0, 2.0, 2.0], [1.0, np.sqrt(2), 1.0]]))
    assert d == pytest.approx([1.0, np.sqrt(3)], abs=1e-12)
    assert area == pytest.approx([np.sqrt(3), 0.5], abs=1e-12)
    # Scale does not matter, a degenerate triangle is infinitely distorted.
    assert triangle_shape_distortion(np.array([[3.0, 3.0, 3.0]]))[0] == pytest.approx(1.0)
    assert np.isinf(triangle_shape_distortion(np.array([[1.0, 1.0, 2.0]]))[0][0])


def test_a_round_moves_interior_vertices_of_distorted_triangles_only():
    import igl

    tm = make_texture_mesh("stanford-bunny", 0.03)
    tiling = tile_surface(tm.mesh, tm)
    tm = tiling.texture_mesh
    cut = _cut(tm.mesh, tm, {"geodesics": 0.0, "cut": 0.0, "repair": 0.0})
    relaxed = relaxed_texture_mesh(tm, cut.paths)
    moved = tm.moved_in(relaxed)
    d, _ = triangle_shape_distortion(cut.paths.length[tm.triangle_edges])
    candidates = np.zeros(len(moved), bool)
    candidates[tm.triangles[d > tol.GEODESIC_RELAX_DISTORTION].ravel()] = True
    assert moved.any() and not (moved & ~candidates).any()
    assert not (moved & tm.on_boundary).any()
    d2, _, _ = igl.point_mesh_squared_distance(relaxed.positions, tm.mesh.vertices,
                                               tm.mesh.faces)
    assert np.sqrt(d2.max()) <= tol.ON_SURFACE_REL * tm.mesh.diagonal
    assert np.array_equal(relaxed.triangles, tm.triangles)


@pytest.mark.parametrize("name, before, after", [
    ("fandisk", 1.49, 1.45),  # measured 1.498 -> 1.438
    ("stanford-bunny", 1.59, 1.51),  # measured 1.602 -> 1.484 (sides all fixed: 1.629 -> 1.500)
])
def test_relaxation_lowers_the_conformal_p95(name, before, after, monkeypatch):
    mesh = shared_mesh(name)
    tm = make_texture_mesh(name, 0.03)
    relaxed = tile_surface(mesh, tm)
    monkeypatch.setattr(tol, "GEODESIC_RELAX_ROUNDS", 0)
    plain = tile_surface(mesh, tm)
    assert plain.figures.relax_rounds == 0 and relaxed.figures.relax_rounds >= 1
    assert plain.figures.distortion["conformal_p95"] >= before
    assert relaxed.figures.distortion["conformal_p95"] <= after
    assert relaxed.figures.distortion["flipped_faces"] == 0
    assert relaxed.figures.crossing_chords == 0


def test_meshes_below_the_bar_are_not_relaxed():
    tm = make_texture_mesh("spot", 0.03)
    tiling = tile_surface(tm.mesh, tm)
    cut = _cut(tm.mesh, tiling.texture_mesh, {"geodesics": 0.0, "cut": 0.0, "repair": 0.0})
    assert shape_distortion_p95(tiling.texture_mesh, cut.paths) <= tol.GEODESIC_RELAX_ABOVE_P95
    assert tiling.figures.relax_rounds == 0
