"""Mean-value map of patches with a fixed arc-length boundary: hand-computed weights, affine
reproduction on a flat patch (its distortion is its texture triangle's, whatever the interior
map), bijectivity on a curved one, and patches solved together as if alone."""

import numpy as np
import pytest

from tests.surface.conftest import patch_grid
from tritex import UVOptions
from tritex.metrics.distortion import face_distortion
from tritex.surface.cut.patch_mesh import PatchMesh
from tritex.surface.uv.boundary import TILE_CORNERS, BoundaryUV
from tritex.surface.uv.harmonic import harmonic_uv, mean_value_weights

CORNERS = np.array([[0.0, 0.0, 0.0], [1.3, 0.0, 0.2], [0.35, 0.9, -0.1]])  # not equilateral


def arc_length_boundary(vertices, sides):
    """``(bkey, buv)`` of one patch: each side on its tile edge by normalised arc length."""
    key, uv = [], []
    for j, side in enumerate(sides):
        seg = np.linalg.norm(np.diff(vertices[side], axis=0), axis=1)
        s = np.r_[0.0, np.cumsum(seg)] / seg.sum()
        key += side
        uv += list(TILE_CORNERS[j] + s[:, None] * (TILE_CORNERS[(j + 1) % 3] - TILE_CORNERS[j]))
    key, first = np.unique(key, return_index=True)
    return key, np.array(uv)[first]


def solve(vertices, faces, sides):
    key, uv = arc_length_boundary(vertices, sides)
    is_boundary = np.zeros(len(vertices), bool)
    is_boundary[np.concatenate(sides)] = True
    face_patch = np.zeros(len(faces), np.int64)
    return harmonic_uv(PatchMesh(vertices, faces, face_patch), is_boundary, BoundaryUV(key, uv))


def curved(bary):
    """The patch laid on a paraboloid (Gaussian curvature about 2.5 at its centre)."""
    x = bary @ CORNERS
    return x + np.outer(0.8 * ((x[:, :2] - [0.5, 0.3]) ** 2).sum(axis=1), [0.0, 0.0, 1.0])


def test_mean_value_weights_of_a_regular_fan():
    # Centre 0 with six unit neighbours: every angle 60 degrees, weight 2 tan(30) / 1 per edge.
    a = np.arange(6) * np.pi / 3
    vertices = np.vstack([[0.0, 0.0, 0.0], np.column_stack([np.cos(a), np.sin(a), 0 * a])])
    faces = np.array([[0, 1 + k, 1 + (k + 1) % 6] for k in range(6)])
    row, col, w = mean_value_weights(vertices, faces, np.arange(7) == 0)
    assert (row == 0).all()
    summed = np.bincount(col, weights=w, minlength=7)
    assert np.allclose(summed[1:], 2 / np.sqrt(3), rtol=1e-12, atol=0)
    assert summed[0] == 0


def test_flat_patch_maps_affinely():
    # Straight sides by arc length are the affine map's boundary values, and mean-value
    # coordinates reproduce affine maps: every face gets the texture triangle's own distortion.
    bary, faces, sides = patch_grid(seed=1)
    uv = solve(bary @ CORNERS, faces, sides)
    assert np.allclose(uv, (bary @ TILE_CORNERS)[faces], rtol=0, atol=1e-12)
    d = face_distortion(bary @ CORNERS, faces, uv, 1.0)
    assert not d.flipped.any()
    assert d.conformal.min() > 1.1
    assert np.ptp(d.conformal) <= 1e-9


def test_curved_patch_is_one_to_one_inside_the_tile():
    bary, faces, sides = patch_grid(seed=2)
    vertices = curved(bary)
    uv = solve(vertices, faces, sides)
    d = face_distortion(vertices, faces, uv, 1.0)
    assert not d.flipped.any()
    # Every corner inside the tile or on its edges (edge normals point inwards).
    normals = np.array([[0.0, 1.0], [-np.sqrt(3) / 2, -0.5], [np.sqrt(3) / 2, -0.5]])
    offset = np.einsum("fcek,ek->fce", uv[:, :, None] - TILE_CORNERS, normals)
    assert offset.min() >= -1e-12
    # Curvature moves the map off the affine one.
    assert np.abs(uv - (bary @ TILE_CORNERS)[faces]).max() > 1e-3


@pytest.mark.parametrize("block", [10**9, 1], ids=["one-block", "block-per-patch"])
def test_patches_solved_together_as_alone(block):
    """Patches solved as one system, or one factorisation per patch (block_unknowns = 1:
    every run of whole patches holds a single one), as if each were alone."""
    bary, faces, sides = patch_grid(seed=3)
    a, b = bary @ CORNERS, curved(bary)
    n = len(bary)
    vertices = np.vstack([a, b])
    both = np.vstack([faces, faces + n])
    face_patch = np.repeat([0, 1], len(faces))
    key0, uv0 = arc_length_boundary(a, sides)
    key1, uv1 = arc_length_boundary(b, sides)
    # Keys are patch * (2n) + vertex over the joined vertices.
    key = np.r_[key0, 2 * n + n + key1]
    is_boundary = np.zeros(2 * n, bool)
    is_boundary[np.concatenate(sides)] = True
    is_boundary[n + np.concatenate(sides)] = True
    joined = harmonic_uv(PatchMesh(vertices, both, face_patch), is_boundary,
                         BoundaryUV(key, np.vstack([uv0, uv1])), UVOptions(block_unknowns=block))
    assert np.allclose(joined[: len(faces)], solve(a, faces, sides), rtol=0, atol=1e-13)
    assert np.allclose(joined[len(faces):], solve(b, faces, sides), rtol=0, atol=1e-13)
