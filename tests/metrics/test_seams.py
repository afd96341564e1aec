"""Seam figures (tritex.metrics.seams), on hand-computed cases."""

import numpy as np
import pytest

from tritex.metrics.seams import bilinear, seam_figures

S3 = np.sqrt(3) / 2
TILE = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, S3]])


def two_patches(shift=0.0):
    """A square of two faces, one patch each, sharing the diagonal 0-2.

    Face 0 (0, 1, 2) has its corners at tile corners 0, 1, 2: its side 2 -> 0 is tile edge 2.
    Face 1 (0, 2, 3) likewise, so its side 0 -> 2 is tile edge 0, with vertex 0 moved
    ``shift`` along that edge (a side that does not agree).
    """
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    uv = np.stack([TILE, TILE])
    uv[1, 0] += [shift, 0.0]
    return faces, np.array([0, 1]), uv


def test_bilinear_hand_computed():
    img = np.array([[[0.0], [10.0]], [[20.0], [30.0]]])
    assert bilinear(img, np.array([1.0]), np.array([1.0]))[0, 0] == pytest.approx(15.0)
    assert bilinear(img, np.array([0.5]), np.array([0.5]))[0, 0] == pytest.approx(0.0)


def test_constant_atlas_has_no_colour_error_and_exact_sides_no_mismatch():
    faces, patch, uv = two_patches()
    atlas = np.full((8, 8, 3), 100, np.uint8)
    f = seam_figures(faces, patch, uv / 2, uv, atlas, tile_size_px=64)
    assert f["boundary_edges"] == 1
    assert f["color_error_mean"] == 0.0 and f["uv_mismatch_px_max"] == pytest.approx(0.0)


def test_a_shifted_side_is_measured_in_atlas_pixels():
    faces, patch, uv = two_patches(shift=0.1)
    atlas = np.full((8, 8, 3), 100, np.uint8)
    f = seam_figures(faces, patch, uv / 2, uv, atlas, tile_size_px=64)
    # Patch 1's seam end moved 0.1 of a tile edge: the mismatch at sample t is 0.1 (1 - t)
    # tile edges, largest at t = 0.1: 0.09 x 64 px.
    assert f["uv_mismatch_px_max"] == pytest.approx(0.09 * 64, rel=1e-9)
