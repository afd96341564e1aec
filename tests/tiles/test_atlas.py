import numpy as np
import pytest

from tritex.tiles.atlas import (
    ATLAS_APRON,
    apron_px,
    gutter_pixels,
    hexagonal_taps,
    layout_atlas,
    tile_to_px,
)
from tritex.tiles.frames import CORNERS, distance_to_tile


@pytest.mark.parametrize(("n", "size", "gutter"), [(1, 64, 4), (4, 256, 8), (24, 100, 6)])
def test_gutters_never_overlap_and_fit(n, size, gutter):
    layout = layout_atlas(n, size, gutter)
    owner = np.full(layout.shape, -1)
    for k, corners in enumerate(layout.corners_px):
        rows, cols, _ = gutter_pixels(corners, size, gutter, layout.shape)
        assert np.all(owner[rows, cols] == -1)
        owner[rows, cols] = k
        # The whole gutter is inside the image.
        assert corners.min() >= gutter and corners[:, 0].max() <= layout.shape[1] - gutter
        assert corners[:, 1].max() <= layout.shape[0] - gutter


def test_corners_map_tile_space_exactly():
    layout = layout_atlas(3, 64, 4)
    for corners in layout.corners_px:
        np.testing.assert_allclose(tile_to_px(corners, CORNERS), corners, atol=1e-12)
        # Edges keep their length: a tile edge is tile_size pixels.
        assert np.allclose(np.linalg.norm(np.roll(corners, -1, 0) - corners, axis=1), 64)


def test_gutter_pixels_are_within_the_gutter():
    layout = layout_atlas(1, 64, 4)
    _, _, pts = gutter_pixels(layout.corners_px[0], 64, 4, layout.shape)
    assert distance_to_tile(pts).max() * 64 <= 4 + 1e-9
    assert (distance_to_tile(pts) > 0).any()


def test_taps_are_invariant_under_turns_and_mirrors():
    offsets, weights = hexagonal_taps(0.7, 0.25)
    assert np.isclose(weights.sum(), 1.0)
    c, s = np.cos(np.pi / 3), np.sin(np.pi / 3)
    for m in (np.array([[c, -s], [s, c]]), np.diag([1.0, -1.0])):
        moved = offsets @ m.T
        d = np.linalg.norm(moved[:, None] - offsets[None], axis=2).min(axis=1)
        assert d.max() < 1e-12


@pytest.mark.parametrize(("size", "gutter", "expected"), [(256, 8, 24), (64, 8, 8), (512, 4, 48)])
def test_apron_is_the_wider_of_the_gutter_and_a_fraction_of_the_tile(size, gutter, expected):
    assert apron_px(size, gutter) == expected
    assert apron_px(size, gutter) >= max(gutter, ATLAS_APRON * size)
