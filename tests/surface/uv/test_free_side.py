"""Free boundary sides: a flat patch shaped like the tile but with a dented boundary side maps
exactly conformally (the arc-length map cannot), one with a bulging side stays inside the tile,
and shared sides and patches without a free side are left exactly as they were."""

import numpy as np

from tests.surface.conftest import N, patch_grid
from tritex.metrics.distortion import face_distortion
from tritex.surface.cut.patch_mesh import PatchMesh
from tritex.surface.uv.boundary import (
    TILE_CORNERS,
    boundary_uv,
    side_parameters,
    tile_edge_distance,
)
from tritex.surface.uv.free_side import conformal_gradients, free_side_uv
from tritex.surface.uv.harmonic import harmonic_uv

SCALE = 2.5  # the patch's size in mesh units (tile edge = SCALE)


def tile_grid(bump):
    """The tile as a jittered grid (``patch_grid``) in 3D at ``SCALE``, side 2's inner points
    moved by ``bump * sin(pi s) / N`` along the edge's inward normal.

    Returns ``(vertices, faces, sides)`` as ``patch_grid``'s, positions (v, 3) float64."""
    bary, faces, sides = patch_grid(7)
    xy = bary @ TILE_CORNERS
    d = TILE_CORNERS[0] - TILE_CORNERS[2]
    s = np.linalg.norm(xy[sides[2]] - TILE_CORNERS[2], axis=1)
    xy[sides[2]] += (bump * np.sin(np.pi * s) / N)[:, None] * np.array([-d[1], d[0]])
    return np.column_stack([xy * SCALE, np.zeros(len(xy))]), faces, sides


def one_patch(vertices, faces, sides, free):
    """``(uv_arc_length, uv_free)`` of the single patch ``faces`` with sides ``sides``."""
    nodes = np.concatenate(sides)
    ptr = np.r_[0, np.cumsum([len(s) for s in sides])]
    params = side_parameters(vertices, ptr, nodes)
    triangles = np.array([[sides[0][0], sides[1][0], sides[2][0]]])
    edges = np.array([[s[0], s[-1]] for s in sides])
    triangle_edges = np.array([[0, 1, 2]])
    boundary = boundary_uv(params, triangles, triangle_edges, edges, len(vertices))
    is_boundary = np.isin(np.arange(len(vertices)), nodes)
    face_patch = np.zeros(len(faces), np.int64)
    mesh = PatchMesh(vertices, faces, face_patch)
    uv = harmonic_uv(mesh, is_boundary, boundary)
    freed = free_side_uv(mesh, uv, np.array([free]), params, triangle_edges, boundary)
    return uv, freed


def _residual(vertices, faces, u, v):
    """(f, 2) the conformal residual rows ``u_x - v_y`` and ``u_y + v_x`` per face."""
    dx, dy = conformal_gradients(vertices, faces)
    u, v = u[faces], v[faces]
    return np.stack([(dx * u - dy * v).sum(1), (dy * u + dx * v).sum(1)], axis=1)


def test_conformal_gradients_give_zero_residual_on_a_similarity():
    vertices, faces, _ = tile_grid(0.0)
    rng = np.random.default_rng(3)
    vertices[:, :2] += rng.uniform(-0.2, 0.2, (len(vertices), 2)) / N
    a = 0.7 * np.exp(0.4j)
    z = a * (vertices[:, 0] + 1j * vertices[:, 1]) + (0.3 - 0.1j)
    assert np.abs(_residual(vertices, faces, z.real, z.imag)).max() <= 1e-12
    # A mirror image is as far from conformal as can be: its energy is 2 x its Dirichlet energy.
    assert np.sum(_residual(vertices, faces, z.real, -z.imag) ** 2) > 1.0


def test_a_dented_free_side_maps_exactly_conformally():
    vertices, faces, sides = tile_grid(0.3)
    arc, free = one_patch(vertices, faces, sides, [False, False, True])
    exact = vertices[faces][..., :2] / SCALE
    assert np.abs(free - exact).max() <= 1e-12
    # s1 / s2 comes through a square root of a difference: 1e-12 in UV is 1e-8 there.
    assert np.abs(face_distortion(vertices, faces, free, SCALE).conformal - 1).max() <= 1e-6
    # Fixed on its tile edge by arc length, the dent opens up.
    assert face_distortion(vertices, faces, arc, SCALE).conformal.max() > 1.1


def test_a_bulging_free_side_stays_in_the_tile():
    vertices, faces, sides = tile_grid(-0.5)
    arc, free = one_patch(vertices, faces, sides, [False, False, True])
    assert not np.array_equal(free, arc)
    assert tile_edge_distance(free.reshape(-1, 2)).min() >= -1e-12
    d_free = face_distortion(vertices, faces, free, SCALE)
    d_arc = face_distortion(vertices, faces, arc, SCALE)
    assert not d_free.flipped.any()
    assert np.sum(d_free.area * d_free.conformal) <= np.sum(d_arc.area * d_arc.conformal)
    # Shared sides (0 and 1) exactly where the arc-length map puts them.
    on_shared = np.isin(faces, sides[0] + sides[1])
    assert np.array_equal(free[on_shared], arc[on_shared])


def test_a_patch_without_a_free_side_is_left_alone():
    vertices, faces, sides = tile_grid(0.3)
    arc, free = one_patch(vertices, faces, sides, [False, False, False])
    assert free is arc


def test_a_corner_between_two_free_sides_is_free_and_a_blunt_tip_maps_conformally():
    # The tile flattened to a 90 degree corner 2 between two boundary sides (a blunt toe),
    # affine from the tile: the arc-length map has distortion sqrt(3) everywhere; with corner 2
    # pinned on the tile corner the free sides alone got 1.13; with it free, the map is a
    # similarity and corner 2 lands inside the tile.
    bary, faces, sides = patch_grid(7)
    blunt = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 0.5]])
    vertices = np.column_stack([bary @ blunt * SCALE, np.zeros(len(bary))])
    arc, free = one_patch(vertices, faces, sides, [False, True, True])
    corner2 = np.isin(faces, sides[2][:1])
    assert np.abs(free[corner2] - [0.5, 0.5]).max() <= 1e-9
    assert tile_edge_distance(free.reshape(-1, 2)).min() >= -1e-12
    assert abs(np.average(face_distortion(vertices, faces, arc, SCALE).conformal,
                          weights=face_distortion(vertices, faces, arc, SCALE).area)
               - np.sqrt(3.0)) <= 1e-9
    assert np.abs(face_distortion(vertices, faces, free, SCALE).conformal - 1).max() <= 1e-6


def test_a_patch_every_map_of_which_is_bad_keeps_the_one_with_fewest_flat_faces():
    from tritex.surface.uv.free_side import _best_maps

    positions = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 0], [0, 1, 0]]],
                         float)
    good = [[0.2, 0.1], [0.4, 0.1], [0.3, 0.25]]
    flat = [[0.2, 0.1], [0.3, 0.1], [0.4, 0.1]]
    out = [[0.2, -0.01], [0.4, 0.1], [0.3, 0.25]]  # 0.01 below the tile's edge 0
    one = np.zeros(2, np.int64)
    maps = [np.array(m, float) for m in ([flat, flat], [flat, good], [out, good])]
    assert _best_maps(positions, maps, one, 1).tolist() == [2]  # none flat, a little outside
    maps[1] = np.array([good, good], float)
    assert _best_maps(positions, maps, one, 1).tolist() == [1]  # the one good map
