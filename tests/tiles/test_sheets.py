import numpy as np

from tests.tiles.conftest import small_tileset
from tritex.tiles.sheets import assembled, contact_sheet, hexagon_lattice


def test_hexagon_counts_and_orientation():
    for r in (1, 2, 6):
        v, t, cells = hexagon_lattice(r)
        assert len(t) == 6 * r * r == len(cells)
        a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
        cross = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
        assert np.all(cross > 0)  # counter-clockwise


def test_pictures_have_content():
    ts = small_tileset()
    sheet = contact_sheet(ts)
    assert sheet.ndim == 3 and sheet.std() > 10
    img = assembled(ts, radius=2, tile_px=32)
    inside = img[img.sum(axis=2) < 765]
    assert len(inside) > 0.6 * img.shape[0] * img.shape[1] and inside.std() > 10
