"""Outer boundary loops sampled by dynamic programming: hand-made planar loops."""

import numpy as np

from tritex.surface.texture_mesh.boundary_samples import boundary_sample_parameters


def loop(points, per_side=7):
    """A closed polyline through ``points`` (k, 2) in the z = 0 plane, each side cut into
    ``per_side`` segments, counter-clockwise (the surface on its left); with cumulative arc
    lengths and +z normals."""
    corners = np.asarray(points, float)
    p = np.concatenate([np.linspace(a, b, per_side, endpoint=False)
                        for a, b in zip(corners, np.roll(corners, -1, axis=0), strict=True)])
    p = np.c_[p, np.zeros(len(p))]
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1))]
    return p, s, np.tile([0.0, 0.0, 1.0], (len(p), 1))


def test_a_square_four_edges_a_side_is_sampled_at_its_corners_and_every_edge():
    # Side 4 L: chords of exactly L from corner to corner cost nothing but the four 90-degree
    # corners, which every chain has somewhere; cutting a corner would bulge it out.
    p, s, n = loop([[0, 0], [4, 0], [4, 4], [0, 4]], per_side=8)
    t = boundary_sample_parameters(p, s, n, 1.0, 0.0)
    assert np.allclose(t, np.arange(16.0))


def test_the_chain_runs_into_a_slit_rather_than_across_it():
    # A 6 x 3 rectangle (L = 1) with a slit 0.1 wide and 2 deep cut down from its top side:
    # a chord across the slit's mouth would skip an arc of 4 L (> 1.5 x the longest chord).
    pts = [[0, 0], [6, 0], [6, 3], [3.05, 3], [3.05, 1], [2.95, 1], [2.95, 3], [0, 3]]
    p, s, n = loop(pts, per_side=10)
    t = boundary_sample_parameters(p, s, n, 1.0, 0.3)
    i = np.searchsorted(s, t, side="right") - 1
    w = ((t - s[i]) / (s[i + 1] - s[i]))[:, None]
    q = (1 - w) * p[i] + w * p[(i + 1) % len(p)]
    assert np.linalg.norm(q[:, :2] - [3.0, 1.0], axis=1).min() < 0.1  # a vertex at its end
    chords = np.linalg.norm(np.roll(q, -1, axis=0) - q, axis=1)
    assert chords.min() >= 0.6 - 1e-9 and chords.max() <= 1.5 + 1e-9  # BOUNDARY_CHORD_RANGE


def test_holes_are_told_from_outer_loops_on_the_input():
    from tritex.mesh import mesh_from_arrays
    from tritex.surface.texture_mesh.remesh import _hole_vertices

    # A flat annulus, radii 1 and 2: its inner loop is a hole, its outer one is not.
    k = 24
    a = 2 * np.pi * np.arange(k) / k
    ring = np.c_[np.cos(a), np.sin(a), np.zeros(k)]
    v = np.r_[ring, 2 * ring]
    i, j = np.arange(k), (np.arange(k) + 1) % k
    f = np.r_[np.c_[i, k + j, j], np.c_[i, k + i, k + j]]  # counter-clockwise seen from +z
    is_hole = _hole_vertices(mesh_from_arrays(v, f))
    assert is_hole(0.99 * ring).all() and not is_hole(2.01 * ring).any()
