"""tritex.bake.image: a hand-computed case (a quad, a linear colour field) and the figures."""

from types import SimpleNamespace

import numpy as np

from tritex.bake import BakeOptions
from tritex.bake.image import bake_image
from tritex.mesh import mesh_from_arrays


def _linear_result(atlas_px=64):
    """A stand-in for a tiling of the unit square: four faces around its centre, atlas UV =
    position, atlas red and green linear in the pixel column and row (255 across)."""
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    quad = mesh_from_arrays(v, np.array([[0, 1, 2], [0, 2, 3]]))
    cut_v = np.vstack([v, [[0.5, 0.5, 0]]])
    cut_f = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    x = (np.arange(atlas_px) + 0.5)[None, :].repeat(atlas_px, 0)
    y = (np.arange(atlas_px) + 0.5)[:, None].repeat(atlas_px, 1)
    atlas = np.stack([x * 255 / atlas_px, y * 255 / atlas_px, np.full_like(x, 100.0)], axis=2)
    # One vertex per face corner, each with its own UV (as TexturedMesh splits them).
    tris = np.arange(12).reshape(4, 3)
    uv = cut_v[cut_f].reshape(-1, 3)[:, :2]
    tiling = SimpleNamespace(vertices=cut_v, faces=cut_f, face_source=_sources(quad, cut_v,
                                                                                cut_f))
    textured = SimpleNamespace(uv=uv, triangles=tris, atlas=atlas)
    return SimpleNamespace(mesh=quad, tiling=tiling, textured=textured), atlas


def _sources(quad, cut_v, cut_f):
    from tritex.mesh.closest import closest_surface_points

    faces, _, _ = closest_surface_points(quad, cut_v[cut_f].mean(axis=1))
    return faces


def test_linear_field_is_baked_exactly():
    result, atlas = _linear_result()
    # The user's quad: same positions, UVs over the middle of a 32-texel image, v down.
    v = result.mesh.vertices
    uv = np.array([[0.25, 0.75], [0.75, 0.75], [0.75, 0.25], [0.25, 0.25]])
    opts = BakeOptions(size=32, padding=2, samples=2, filter_px=1.0, rim_px=1.5)
    baked = bake_image(result, v, np.array([[0, 1, 2], [0, 2, 3]]), uv, opts)
    img = baked.image.astype(float)
    # Texel (i, j) centre at uv ((i + .5) / 32, (j + .5) / 32): x = (u - .25) * 2, y = 1 - ...
    i = np.arange(8, 24)
    u = (i + 0.5) / 32
    x = (u - 0.25) * 2  # position x of the column's texel centres
    expected_red = x * 255  # atlas red = 255 * x (x in [0, 1] across the atlas)
    row = img[16, 8:24, 0]
    assert np.abs(row - expected_red).max() <= 1.0  # rounding to uint8
    # Green follows position y, which runs up while the image runs down.
    j = np.arange(8, 24)
    y = 1 - ((j + 0.5) / 32 - 0.25) * 2
    assert np.abs(img[8:24, 16, 1] - y * 255).max() <= 1.0
    assert (np.abs(img[8:24, 8:24, 2] - 100) <= 0.5).all()
    f = baked.figures
    assert f["texels"] == 16 * 16 and f["unwritten_texels"] == 0
    assert f["shells"] == 1 and f["mirrored_shells"] == 0 and f["overlapping_shells"] == 0
    # Padding: two texels around the chart copy the nearest, beyond it the mean colour.
    assert (img[16, 6] == img[16, 7]).all()
    assert np.allclose(img[0, 0], img[8:24, 8:24].reshape(-1, 3).mean(axis=0), atol=2)
    # The default tent over two texels keeps a linear field linear away from the atlas border.
    tent = bake_image(result, v, np.array([[0, 1, 2], [0, 2, 3]]), uv, BakeOptions(size=32))
    assert np.abs(tent.image[16, 10:22, 0] - expected_red[2:-2]).max() <= 1.0


def test_overlap_and_mirror_are_counted():
    result, _ = _linear_result()
    v = np.vstack([result.mesh.vertices, result.mesh.vertices])
    tris = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])
    half = np.array([[0.25, 0.75], [0.75, 0.75], [0.75, 0.25], [0.25, 0.25]])
    mirrored = half * [-1, 1] + [1, 0]  # the same square, mirrored in u
    baked = bake_image(result, v, tris, np.vstack([half, mirrored]), BakeOptions(size=32))
    f = baked.figures
    assert f["shells"] == 2 and f["mirrored_shells"] == 1
    assert f["overlapping_shells"] == 2 and f["shared_texels"] == 16 * 16
