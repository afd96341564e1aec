"""Crowded texture vertices collapsed and long edges split next to boundary loops
(surface/density.py): a hand-built strip and fan, and the alligator's thin jaw at 0.05."""

import numpy as np
import pytest

from tritex.mesh import Mesh
from tritex.mesh.closest import closest_surface_points
from tritex.mesh.surface_point import surface_positions
from tritex.metrics.texture_mesh_quality import facing, triangle_angles_deg
from tritex.surface.texture_mesh.density import (
    collapsed_crowded_vertices,
    split_long_texture_edges,
)
from tritex.surface.texture_mesh.draft import Draft

L = 1.0


def flat_grid(x1, y0, y1, n=24):
    """A flat input surface [-x1, x1] x [y0, y1] in the z = 0 plane, n x n squares halved."""
    xs, ys = np.linspace(-x1, x1, n + 1), np.linspace(y0, y1, n + 1)
    vx, vy = np.meshgrid(xs, ys, indexing="ij")
    v = np.c_[vx.ravel(), vy.ravel(), np.zeros(vx.size)]
    i = np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]
    a, b, c, d = i.ravel(), i.ravel() + n + 1, i.ravel() + n + 2, i.ravel() + 1
    return Mesh(v, np.r_[np.c_[a, b, c], np.c_[a, c, d]], "flat")


def on_surface(part, points):
    faces, bary, _ = closest_surface_points(part, np.asarray(points, float))
    return faces, bary


def test_an_interior_vertex_in_a_strip_narrower_than_l_is_collapsed_into_a_zigzag():
    # A strip 3 L long and 0.6 L wide, its sides sampled every L; the middle cell holds an
    # interior vertex near its lower side, whose star has angles of 18.4 degrees.
    w = 0.6 * L
    part = flat_grid(1.5 * L, 0.0, w)
    lower = [[-1.5, 0, 0], [-0.5, 0, 0], [0.5, 0, 0], [1.5, 0, 0]]
    upper = [[-1.5, w, 0], [-0.5, w, 0], [0.5, w, 0], [1.5, w, 0]]
    pts = np.array(lower + upper + [[-0.1, 0.2, 0]])
    g = np.array([[0, 1, 5], [0, 5, 4], [1, 8, 5], [1, 2, 8], [2, 6, 8], [8, 6, 5],
                  [2, 3, 7], [2, 7, 6]])
    on_b = np.r_[np.ones(8, bool), False]
    faces, bary = on_surface(part, pts)
    before = triangle_angles_deg(pts[g]).min()
    assert before < 20.0
    out, n = collapsed_crowded_vertices(Draft(part, faces, bary, g, on_b), L, 0)
    f2, b2, g2, on_b2 = out.host_face, out.bary, out.triangles, out.on_boundary
    assert n == 1 and on_b2.all() and len(g2) == 6
    x = surface_positions(part, f2, b2)
    # Each triangle of the zigzag is a right triangle of legs L and 0.6 L: atan(0.6) = 30.96
    # degrees at its smallest.
    assert triangle_angles_deg(x[g2]).min() == pytest.approx(np.degrees(np.arctan(0.6)), abs=1e-9)
    assert (facing(x, g2, part.face_normals[f2]) > 0.999).all()


def test_a_short_edge_is_collapsed_only_while_the_count_has_room():
    # The same strip with the interior vertex at the cell's centre: star angles of 31 and 50
    # degrees, none poor, but edges of 0.58 L, under DENSITY_SHORT.
    w = 0.6 * L
    part = flat_grid(1.5 * L, 0.0, w)
    pts = np.array([[-1.5, 0, 0], [-0.5, 0, 0], [0.5, 0, 0], [1.5, 0, 0],
                    [-1.5, w, 0], [-0.5, w, 0], [0.5, w, 0], [1.5, w, 0], [0, 0.3, 0]])
    g = np.array([[0, 1, 5], [0, 5, 4], [1, 8, 5], [1, 2, 8], [2, 6, 8], [8, 6, 5],
                  [2, 3, 7], [2, 7, 6]])
    on_b = np.r_[np.ones(8, bool), False]
    faces, bary = on_surface(part, pts)
    draft = Draft(part, faces, bary, g, on_b)
    assert collapsed_crowded_vertices(draft, L, 0)[1] == 0
    assert collapsed_crowded_vertices(draft, L, 1)[1] == 1


def test_long_spokes_are_split_at_their_midpoints_longest_first_no_triangle_twice():
    # A hexagonal fan of spokes 1.60-1.85 L (over DENSITY_LONG x L) from an interior centre;
    # a split takes both triangles on its spoke: spokes 5, 3 and 1 are split, in that order.
    r = 1.6 * L + 0.05 * L * np.arange(6)
    part = flat_grid(2.0, -2.0, 2.0)
    ang = np.arange(6) * np.pi / 3
    pts = np.r_[np.c_[r * np.cos(ang), r * np.sin(ang), np.zeros(6)], [[0.0, 0.0, 0.0]]]
    g = np.array([[6, i, (i + 1) % 6] for i in range(6)])
    on_b = np.r_[np.ones(6, bool), False]
    faces, bary = on_surface(part, pts)
    draft = Draft(part, faces, bary, g, on_b)
    out, n = split_long_texture_edges(draft, L, 10)
    f2, b2, g2, on_b2 = out.host_face, out.bary, out.triangles, out.on_boundary
    assert n == 3 and len(g2) == 12 and not on_b2[7:].any()
    x = surface_positions(part, f2, b2)
    np.testing.assert_allclose(x[7:], pts[[5, 3, 1]] / 2, atol=1e-12)
    assert (facing(x, g2, part.face_normals[f2]) > 0.999).all()
    assert split_long_texture_edges(draft, L, 1)[1] == 1  # room caps it
