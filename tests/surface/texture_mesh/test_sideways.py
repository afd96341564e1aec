"""Texture triangles laid sideways across thin limbs (surface/sideways.py): on the texture
meshes as they come out of the regularisation, before the fix, at scale 0.05."""

import numpy as np
import pytest

import tritex
from tests.conftest import shared_mesh
from tritex.mesh.surface_point import surface_positions
from tritex.metrics.texture_mesh_quality import facing
from tritex.surface.texture_mesh import remesh
from tritex.surface.texture_mesh.draft import Draft
from tritex.surface.texture_mesh.sideways import fix_sideways_triangles


def unfixed_texture_mesh(monkeypatch, name):
    monkeypatch.setattr(remesh, "_without_sideways", lambda draft, length, options: draft)
    return tritex.texture_mesh(shared_mesh(name), scale=0.05)


@pytest.mark.parametrize(("name", "removed", "added"), [
    ("armadillo", 1, 0),  # a finger: one edge collapsed, two triangles fewer
    ("stanford-bunny", 0, 1),  # the ear tip, 2.5 L beyond the triangle: split toward it
])
def test_sideways_triangle_is_collapsed_or_split(monkeypatch, name, removed, added):
    tm = unfixed_texture_mesh(monkeypatch, name)
    mesh = tm.mesh
    cos = facing(tm.positions, tm.triangles, mesh.face_normals[tm.host_face])
    assert (cos <= 0).sum() == 1  # measured -0.49 and -0.19
    fixed = fix_sideways_triangles(Draft(mesh, tm.host_face, tm.bary, tm.triangles,
                                         tm.on_boundary))
    faces, bary, g, on_b = fixed.host_face, fixed.bary, fixed.triangles, fixed.on_boundary
    assert len(faces) == len(tm.host_face) - removed + added
    assert len(g) == len(tm.triangles) - 2 * removed + 2 * added
    x = surface_positions(mesh, faces, bary)
    assert facing(x, g, mesh.face_normals[faces]).min() > 0
    fixed = tritex.TextureMesh(mesh, faces, bary, g, tm.edge_length, on_b).as_mesh()
    assert fixed.component_euler().sum() == mesh.component_euler().sum()
    assert len(fixed.boundary_loops) == len(mesh.boundary_loops)
    assert on_b.sum() == tm.on_boundary.sum()  # no boundary vertex removed or added


def test_nothing_to_fix_leaves_the_mesh_as_it_is():
    tm = tritex.texture_mesh(shared_mesh("spot"), scale=0.05)
    fixed = fix_sideways_triangles(Draft(tm.mesh, tm.host_face, tm.bary, tm.triangles,
                                         tm.on_boundary))
    assert np.array_equal(fixed.host_face, tm.host_face)
    assert np.array_equal(fixed.triangles, tm.triangles)


def test_a_folded_triangle_on_three_boundary_vertices_is_flipped():
    from tritex.surface.texture_mesh.conformal_relax import vertex_stars
    from tritex.surface.texture_mesh.sideways import _flip_move

    # Triangle 0 = (0, 2, 1) has its ear tip 0 dented in over triangle 1 = (1, 2, 3): it runs
    # clockwise under a surface facing +z. No corner of it may be collapsed (all on a hole).
    x = np.array([[1.0, 0.5, 0], [0, 0, 0], [2, 0, 0], [1, 1, 0]])
    g = np.array([[0, 2, 1], [1, 2, 3]])
    up = np.tile([0.0, 0, 1], (4, 1))
    start, star = vertex_stars(g, 4)
    alive = np.ones(2, bool)
    assert facing(x, g, up)[0] < 0
    pair, rows = _flip_move(x, g, up, start, star, alive, 0)
    assert pair.tolist() == [0, 1] and rows.tolist() == [[2, 3, 0], [3, 1, 0]]
    assert (facing(x, rows, up) > 0).all()
    # With 0 already joined to 3 (a third triangle), the flip would double that edge.
    g3 = np.vstack([g, [0, 3, 2]])
    start, star = vertex_stars(g3, 4)
    assert _flip_move(x, g3, up, start, star, np.ones(3, bool), 0) is None
