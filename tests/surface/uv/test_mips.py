"""MIPS refinement: hand cases whose minimum is known (a regular star, a symmetric pair of
patches gliding along their shared side), a star below the bar that moves points, a free point
whose minimum lies beyond the tile, and the whole tiling of the alligator (boundary patches,
slits) refined without a flip, inside the tile, its seams exact."""

import numpy as np

from tests.conftest import shared_mesh
from tritex import MipsOptions, Options
from tritex.metrics.distortion import face_distortion
from tritex.surface.uv.boundary import TILE_CORNERS, tile_edge_distance
from tritex.surface.uv.mips import mips_points

DEFAULTS = Options()

H = np.sqrt(3.0) / 2.0
CENTRE = TILE_CORNERS.mean(axis=0)


def mips_energy(positions, corner, points):
    """Sum over faces of area x (s1 / s2 + s2 / s1), straight from the singular values."""
    d = face_distortion(positions.reshape(-1, 3), np.arange(3 * len(corner)).reshape(-1, 3),
                        points[corner], 1.0)
    return float(np.sum(d.area * (d.conformal + 1.0 / d.conformal)))


# No early stops: every unit moves until Newton's decrease is at rounding level.
TO_THE_END = MipsOptions(active=1.0, sweep_gain=0.0, decrement=1e-15)


def hexagon_star():
    """Six equilateral faces round vertex 0 in 3D (unit sides); in UV the same star at 0.2 x
    scale about the tile's centre, turned by 0.3 rad: ``(positions, corner, points)``."""
    angle = np.arange(6) * np.pi / 3
    ring = np.column_stack([np.cos(angle), np.sin(angle), np.zeros(6)])
    xyz = np.vstack([np.zeros(3), ring])
    corner = np.array([[0, 1 + i, 1 + (i + 1) % 6] for i in range(6)])
    turn = angle + 0.3
    points = np.vstack([CENTRE, CENTRE + 0.2 * np.column_stack([np.cos(turn), np.sin(turn)])])
    return xyz[corner], corner, points


def test_a_regular_star_centre_returns_to_its_exact_place():
    positions, corner, points = hexagon_star()
    start = points.copy()
    start[0] += [0.05, -0.03]
    free = np.zeros(7, bool)
    free[0] = True
    out, shift = mips_points(positions, corner, start, free, options=TO_THE_END)
    assert np.abs(out[0] - CENTRE).max() <= 1e-9
    assert np.array_equal(out[1:], start[1:])  # fixed points exactly as given
    assert len(shift) == 0
    # A similarity everywhere: s1 / s2 + s2 / s1 = 2 on each face of area sqrt(3) / 4.
    assert abs(mips_energy(positions, corner, out) - 6 * 2 * np.sqrt(3) / 4) <= 1e-9


def test_a_star_distorted_less_than_the_active_bar_is_left_as_it_is():
    positions, corner, points = hexagon_star()
    start = points.copy()
    start[0] += [0.004, 0.0]
    free = np.zeros(7, bool)
    free[0] = True
    d = face_distortion(positions.reshape(-1, 3), np.arange(18).reshape(-1, 3), start[corner], 1)
    assert 1.0 < d.conformal.max() < DEFAULTS.uv.mips.active
    out, _ = mips_points(positions, corner, start, free)
    assert np.array_equal(out, start)
    start[0] += [0.04, 0.0]  # past the bar: it moves
    assert not np.array_equal(mips_points(positions, corner, start, free)[0], start)


def subdivided(c0, c1, c2):
    """A triangle cut in four at its side midpoints: points (6, k) (corners, then the midpoints
    of sides 01, 12, 20) and faces (4, 3)."""
    c = np.array([c0, c1, c2], float)
    pts = np.vstack([c, (c[0] + c[1]) / 2, (c[1] + c[2]) / 2, (c[2] + c[0]) / 2])
    return pts, np.array([[0, 3, 5], [3, 1, 4], [5, 4, 2], [3, 4, 5]])


def test_two_mirror_patches_glide_their_shared_point_back_to_the_middle():
    # Patch A above the x axis, B its mirror image below: both equilateral, their shared side
    # [0, 1] on the x axis (A reads it from x = 0, B from x = 1, as tile edge 0 both).
    xyz_a, faces = subdivided([0, 0, 0], [1, 0, 0], [0.5, H, 0])
    xyz_b, _ = subdivided([1, 0, 0], [0, 0, 0], [0.5, -H, 0])
    tile, _ = subdivided(*TILE_CORNERS)
    corner = np.vstack([faces, faces + 6])
    positions = np.vstack([xyz_a[faces], xyz_b[faces]])
    points = np.vstack([tile, tile])
    points[3] = [0.6, 0.0]  # A's shared midpoint read at s = 0.6 ...
    points[9] = [0.4, 0.0]  # ... and B's at 1 - s
    glides = (np.array([0, 2]), np.array([3, 9]), np.array([[1.0, 0.0], [-1.0, 0.0]]))
    out, shift = mips_points(positions, corner, points, np.zeros(12, bool), glides, TO_THE_END)
    assert abs(shift[0] + 0.1) <= 1e-9
    assert np.abs(out[3] - [0.5, 0.0]).max() <= 1e-9
    assert np.abs(out[9] - [0.5, 0.0]).max() <= 1e-9
    assert out[3, 1] == 0.0 and out[9, 1] == 0.0  # on their tile edge, not near it


def test_a_free_point_whose_minimum_is_beyond_the_tile_stops_inside_it():
    # A tall isosceles face (height 2 x base): its similar image on the fixed base
    # [0.2, 0.8] x {0.1} puts the apex at y = 1.3, above the tile's top (sqrt(3) / 2).
    positions = np.array([[[0, 0, 0], [1, 0, 0], [0.5, 2.0, 0]]], float)
    corner = np.array([[0, 1, 2]])
    points = np.array([[0.2, 0.1], [0.8, 0.1], [0.5, 0.4]])
    free = np.array([False, False, True])
    out, _ = mips_points(positions, corner, points, free)
    assert tile_edge_distance(out).min() >= 0.0
    assert out[2, 1] > 0.6  # it went up, as far as the tile lets it
    assert mips_energy(positions, corner, out) < mips_energy(positions, corner, points)


def test_the_alligator_tiling_is_refined_without_a_flip_inside_the_tile_seams_exact():
    from tritex import texture_mesh, tile_surface
    from tritex.mesh.topology import index_of
    from tritex.surface.uv.boundary import boundary_uv
    from tritex.surface.uv.free_side import free_side_points

    mesh = shared_mesh("alligator")
    tiling = tile_surface(mesh, texture_mesh(mesh, scale=0.03))
    d = face_distortion(tiling.vertices, tiling.faces, tiling.uv, 1.0)
    assert not d.flipped.any()
    assert tile_edge_distance(tiling.uv.reshape(-1, 2)).min() >= -1e-12
    # Every point of a shared side and every corner sits exactly where the glided parameters
    # put it, in both patches: the seams agree bit for bit.
    tm, nv = tiling.texture_mesh, len(tiling.vertices)
    boundary = boundary_uv(tiling.sides, tm.triangles, tm.triangle_edges, tm.edges, nv)
    bkey, buv = boundary.key, boundary.uv
    # Free sides (one patch: texture edges on the input's boundary) may leave their edge.
    one_patch = np.bincount(tm.triangle_edges.ravel(), minlength=len(tm.edges)) == 1
    free_key, _ = free_side_points(tiling.sides, one_patch[tm.triangle_edges], tm.triangle_edges,
                                   nv)
    free = np.isin(bkey, free_key)
    key = tiling.face_patch[:, None] * nv + tiling.faces
    at = index_of(bkey, key, presorted=True)
    shared = (at >= 0) & ~free[np.maximum(at, 0)]
    assert shared.sum() > 1000
    assert np.array_equal(tiling.uv[shared], buv[at[shared]])
    # Seeded regression: 1.523 with the sides' LSCM parameters and the free-side LSCM alone,
    # 1.418 with MIPS on the texture mesh before the density step, 1.348 now.
    assert tiling.figures.distortion["conformal_p95"] <= 1.37
