import numpy as np
import pytest

from tests.tiles.conftest import small_tileset
from tritex.errors import ParameterError
from tritex.tiles.frames import CORNERS


def test_atlas_uv_hand_computed():
    ts = small_tileset()
    h, w = ts.atlas.shape[:2]
    # Rotation 0: patch corner j is tile corner j.
    uv = ts.atlas_uv(1, 0, CORNERS)
    np.testing.assert_allclose(uv * [w, h], ts.corners_px[1], atol=1e-9)
    # Rotation r: patch corner j shows tile corner (j + r) % 3.
    for r in (1, 2):
        uv = ts.atlas_uv(2, r, CORNERS)
        np.testing.assert_allclose(uv * [w, h], ts.corners_px[2][(np.arange(3) + r) % 3],
                                   atol=1e-9)
    # The centroid is fixed by every rotation.
    centre = CORNERS.mean(axis=0, keepdims=True)
    np.testing.assert_allclose(ts.atlas_uv(0, 1, centre), ts.atlas_uv(0, 0, centre))


def test_atlas_uv_vectorised_and_in_range():
    ts = small_tileset()
    rng = np.random.default_rng(0)
    b = rng.dirichlet([1, 1, 1], 50)
    pts = b @ CORNERS
    tiles = rng.integers(0, len(ts), 50)
    rots = rng.integers(0, 3, 50)
    uv = ts.atlas_uv(tiles, rots, pts)
    assert uv.shape == (50, 2) and uv.min() >= 0 and uv.max() <= 1
    one = np.array([ts.atlas_uv(t, r, p[None])[0] for t, r, p in zip(tiles, rots, pts,
                                                                     strict=True)])
    np.testing.assert_allclose(uv, one)


def test_atlas_uv_validates():
    ts = small_tileset()
    with pytest.raises(ParameterError, match="parameter 'tile'"):
        ts.atlas_uv(99, 0, CORNERS)
    with pytest.raises(ParameterError, match="parameter 'rotation'"):
        ts.atlas_uv(0, 3, CORNERS)
