"""The close-up camera (no OpenGL needed): texel density by hand, and the flat part of a mesh
chosen and framed at one texel per pixel."""

import numpy as np
import pytest

from tritex.export.textured_mesh import TexturedMesh
from tritex.render.closeup import closeup_camera, closeup_view, texel_density


def sheet(nx: int, ny: int, height) -> TexturedMesh:
    """A 4 x 2 grid in xy lifted by ``height(x)``, UVs spanning a 400 x 200 atlas."""
    x, y = np.meshgrid(np.linspace(0, 4, nx + 1), np.linspace(0, 2, ny + 1))
    pos = np.c_[x.ravel(), y.ravel(), height(x.ravel())]
    idx = np.arange(len(pos)).reshape(ny + 1, nx + 1)
    a, b, c, d = idx[:-1, :-1], idx[:-1, 1:], idx[1:, :-1], idx[1:, 1:]
    tris = np.r_[np.c_[a.ravel(), b.ravel(), d.ravel()], np.c_[a.ravel(), d.ravel(), c.ravel()]]
    uv = np.c_[pos[:, 0] / 4, pos[:, 1] / 2]
    return TexturedMesh(positions=pos, normals=np.tile([0.0, 0.0, 1.0], (len(pos), 1)), uv=uv,
                        patch_id=np.zeros(len(pos), np.int64), triangles=tris,
                        atlas=np.zeros((200, 400, 3), np.uint8))


def test_texel_density_of_a_flat_sheet_by_hand():
    # 400 texels over 4 units in x, 200 over 2 in y: 100 texels per unit.
    assert texel_density(sheet(4, 2, np.zeros_like)) == pytest.approx(100.0)


def test_closeup_looks_straight_at_the_flat_half_at_one_texel_per_pixel():
    tm = sheet(80, 40, lambda x: np.where(x > 2, 0.3 * np.sin(8 * x), 0.0))
    view = closeup_view(tm, size=64)
    assert view.centre[0] < 2.0  # on the flat half, not among the ripples
    assert view.flatness > 0.999
    assert abs(view.normal[2]) == pytest.approx(1.0)
    assert view.half_width == pytest.approx(0.32)  # 64 px at 100 texels per unit
    assert view.texels_per_pixel == pytest.approx(1.0)
    mvp, light = closeup_camera(view)
    ndc = mvp @ np.r_[view.centre + [view.half_width, 0, 0], 1.0]
    assert abs(ndc[0]) == pytest.approx(1.0) and ndc[1] == pytest.approx(0.0)
    assert light @ view.normal > 0.9  # lit from the camera's side


def test_a_small_object_is_seen_magnified_not_whole():
    tm = sheet(8, 4, np.zeros_like)
    view = closeup_view(tm, size=4096)  # 41 units of view asked for a 4-unit sheet
    assert view.half_width < 0.5 and view.texels_per_pixel < 0.05
