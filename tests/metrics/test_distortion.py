"""Distortion measures (shared/DESIGN.md section 5): hand-computed maps."""

import numpy as np

from tritex.metrics.distortion import distortion_summary, face_distortion, weighted_percentile
from tritex.surface.uv.boundary import TILE_CORNERS


def test_equilateral_to_tile_is_undistorted():
    L = 2.0
    v = np.c_[TILE_CORNERS * L, np.zeros(3)]
    d = face_distortion(v, np.array([[0, 1, 2]]), TILE_CORNERS[None].copy(), L)
    assert np.allclose(d.conformal, 1) and np.allclose(d.area_ratio, 1) and not d.flipped.any()


def test_stretch_and_flip():
    v = np.array([[0, 0, 0], [2, 0, 0], [0, 1, 0.0]])
    uv = np.array([[[0, 0], [1, 0], [0, 1.0]]])
    d = face_distortion(v, np.array([[0, 1, 2]]), uv, 1.0)
    # x halved, y kept: s1 = 1, s2 = 1/2.
    assert np.isclose(d.conformal[0], 2) and np.isclose(d.area_ratio[0], 0.5)
    flipped = face_distortion(v, np.array([[0, 1, 2]]), uv[:, ::-1].copy(), 1.0)
    assert flipped.flipped[0] and flipped.area_ratio[0] < 0
    assert distortion_summary(flipped)["flipped_faces"] == 1


def test_weighted_percentile():
    values = np.array([1.0, 2.0, 3.0])
    assert weighted_percentile(values, np.array([1.0, 1.0, 8.0]), 50) == 3.0
    assert weighted_percentile(values, np.array([8.0, 1.0, 1.0]), 50) == 1.0


def test_scale_figures_by_hand():
    """Three unit squares' halves mapped at scale 1, one at linear scale 3 (area ratio 9) and
    one at 0.4: the median scale is 1; 2 of 5 equal areas are off by more than 1.5 and 2."""
    from tritex.metrics.distortion import FaceDistortion, scale_figures

    ratio = np.array([1.0, 1.0, 1.0, 9.0, 0.16])
    d = FaceDistortion(np.ones(5), ratio, np.zeros(5, bool), np.full(5, 0.5))
    got = scale_figures(d)
    assert got["scale_off_1_5x"] == 0.4 and got["scale_off_2x"] == 0.4
    assert got["scale_p99"] == 3.0  # the worst fifth: 3 x too large
    assert distortion_summary(d)["scale_p99"] == 3.0
