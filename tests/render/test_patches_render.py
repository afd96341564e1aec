"""The patch debugging picture."""

import numpy as np
from PIL import Image

import tritex
from tests.surface.conftest import make_texture_mesh
from tritex.render.patches import patch_colors, render_patches


def test_renders_patches_and_edges(tmp_path):
    tm = make_texture_mesh("spot", 0.05)
    tiling = tritex.tile_surface(tm.mesh, tm)
    out = render_patches(tiling, tmp_path / "patches.png", size=200)
    img = np.asarray(Image.open(out))
    assert img.shape == (400, 315, 3)  # spot is 1.58 times wider than tall: views stacked
    colours = {tuple(c) for c in img.reshape(-1, 3)[::7].tolist()}
    assert len(colours) > 100  # many patches, shaded
    assert (img.reshape(-1, 3) == 20).all(axis=1).sum() > 500  # the geodesic edges


def test_patch_colours_are_stable_and_in_range():
    c = patch_colors(50)
    assert c.shape == (50, 3) and (c >= 0).all() and (c <= 1).all()
    assert np.array_equal(c[:10], patch_colors(10))


def test_long_shape_gets_wide_views_stacked(tmp_path):
    tm = make_texture_mesh("alligator", 0.05)
    out = render_patches(tritex.tile_surface(tm.mesh, tm), tmp_path / "p.png", size=100)
    assert np.asarray(Image.open(out)).shape == (200, 400, 3)  # 1000 x 176: capped at 4 : 1
    assert [p.name for p in tmp_path.iterdir()] == ["p.png"]
