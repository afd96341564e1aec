"""Pictures of a tile set for people: a contact sheet of its tiles, and tiles assembled on a
planar patch of the triangular lattice by the real assignment (to judge seams, corners and
repetition at a glance)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from .assign import assign
from .frames import CORNERS, SQRT3_2, distance_to_tile


def contact_sheet(tileset, columns: int = 6) -> np.ndarray:
    """Every tile with its gutter, its index, signature and corner materials written below.

    Parameters
    ----------
    tileset : TileSet
    columns : int
        Tiles per row.

    Returns
    -------
    (h, w, 3) uint8
    """
    from PIL import Image, ImageDraw

    t, g = tileset.tile_size_px, tileset.gutter_px
    cell_w, cell_h = int(t + 2 * g + 8), int(t * SQRT3_2 + 2 * g + 36)
    cols = max(1, min(columns, len(tileset)))
    rows = int(np.ceil(len(tileset) / cols))
    sheet = Image.new("RGB", (cols * cell_w, rows * cell_h), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    atlas = Image.fromarray(tileset.atlas)
    cs = tileset.conditions
    for k in range(len(tileset)):
        r, c = divmod(k, cols)
        # Upright view: the tile's pixels resampled so that c0 is bottom-left, c2 on top.
        crop = _upright(atlas, tileset.corners_px[k], t, g)
        x0, y0 = c * cell_w + 4, r * cell_h + 4
        sheet.paste(crop, (x0, y0))
        sig = " ".join(cs.label_name(s) for s in tileset.signatures[k])
        mats = ""
        if len(cs.materials) > 1:
            mats = " / " + ",".join(cs.materials[m] for m in tileset.corner_materials[k])
        draw.text((x0, y0 + crop.height + 4), f"#{k}  {sig}{mats}", fill=(0, 0, 0))
    return np.asarray(sheet)


def _upright(atlas, corners_px, t: int, g: int):
    """The tile and its gutter as an image with c0 bottom-left and c2 on top."""
    from PIL import Image

    w, h = int(t + 2 * g), int(t * SQRT3_2 + 2 * g)
    c = np.asarray(corners_px, dtype=np.float64)
    ex = c[1] - c[0]
    ey = (c[2] - c[0] - 0.5 * ex) / SQRT3_2
    # Output pixel (X, Y) is tile point ((X - g) / t, (h - g - Y) / t); PIL wants the inverse
    # map as the coefficients of atlas x, y in terms of X, Y.
    ax = ex / t
    ay = -ey / t
    origin = c[0] - g * ax - (h - g) * ay
    coeffs = (ax[0], ay[0], origin[0], ax[1], ay[1], origin[1])
    view = np.asarray(atlas.transform((w, h), Image.AFFINE, coeffs, resample=Image.BILINEAR))
    # Only the tile and its own gutter: blank out neighbours caught by the rectangle.
    ys, xs = np.mgrid[0:h, 0:w]
    pts = np.column_stack([(xs.ravel() + 0.5 - g) / t, (h - g - ys.ravel() - 0.5) / t])
    outside = (distance_to_tile(pts) * t > g).reshape(h, w)
    view = view.copy()
    view[outside] = 255
    return Image.fromarray(view)


def hexagon_lattice(radius: int):
    """Triangles of the triangular lattice inside a hexagon of ``radius`` edges.

    Returns
    -------
    vertices : (v, 2) float64
        Positions, edge length 1.
    triangles : (6 * radius**2, 3) int64
        Counter-clockwise.
    cells : (6 * radius**2, 3) int64
        Each triangle's lattice cell ``(i, j)`` and whether it points down (1) or up (0).
    """
    ij = [(i, j) for i in range(-radius, radius + 1) for j in range(-radius, radius + 1)
          if abs(i + j) <= radius]
    index = {p: n for n, p in enumerate(ij)}
    tris, cells = [], []
    # A down triangle's cell corner (i, j) may lie outside the hexagon: scan a wider square.
    for i, j in [(i, j) for i in range(-radius - 1, radius + 1)
                 for j in range(-radius - 1, radius + 1)]:
        up = [(i, j), (i + 1, j), (i, j + 1)]
        down = [(i + 1, j), (i + 1, j + 1), (i, j + 1)]
        for d, tri in enumerate((up, down)):
            if all(p in index for p in tri):
                tris.append([index[p] for p in tri])
                cells.append([i, j, d])
    ij = np.array(ij, dtype=np.float64)
    vertices = np.column_stack([ij[:, 0] + 0.5 * ij[:, 1], SQRT3_2 * ij[:, 1]])
    return vertices, np.array(tris, dtype=np.int64), np.array(cells, dtype=np.int64)


def assembled(tileset, *, radius: int = 6, tile_px: int = 96, seed: int = 0) -> np.ndarray:
    """Tiles assigned by :func:`assign` to a hexagon of ``6 * radius**2`` lattice triangles,
    drawn through :meth:`TileSet.atlas_uv` and bilinear atlas lookups (as a renderer would).

    Returns
    -------
    (h, w, 3) uint8
        White outside the hexagon.
    """
    _, tris, cells = hexagon_lattice(radius)
    result = assign(SimpleNamespace(triangles=tris), tileset, seed=seed)
    lookup = {tuple(c): n for n, c in enumerate(cells.tolist())}
    size = int(np.ceil(2 * radius * tile_px))
    height = int(np.ceil(2 * radius * SQRT3_2 * tile_px))
    ys, xs = np.mgrid[0:height, 0:size]
    p = np.column_stack([(xs.ravel() + 0.5) / tile_px - radius,
                         radius * SQRT3_2 - (ys.ravel() + 0.5) / tile_px])
    b = p[:, 1] / SQRT3_2
    a = p[:, 0] - 0.5 * b
    i, j = np.floor(a).astype(int), np.floor(b).astype(int)
    fa, fb = a - i, b - j
    down = fa + fb >= 1.0
    bary = np.where(down[:, None],
                    np.column_stack([1.0 - fb, fa + fb - 1.0, 1.0 - fa]),
                    np.column_stack([1.0 - fa - fb, fa, fb]))
    keys = zip(i.tolist(), j.tolist(), down.astype(int).tolist(), strict=True)
    tri = np.array([lookup.get(key, -1) for key in keys], dtype=np.int64)
    inside = tri >= 0
    local = bary[inside] @ CORNERS  # the point in its patch's tile space
    uv = tileset.atlas_uv(result.tile[tri[inside]], result.rotation[tri[inside]], local)
    out = np.full((len(p), 3), 255.0)
    out[inside] = bilinear(tileset.atlas, uv * [tileset.atlas.shape[1], tileset.atlas.shape[0]])
    return np.round(out).reshape(height, size, 3).astype(np.uint8)


def bilinear(image, px) -> np.ndarray:
    """Bilinear samples of an (h, w, c) image at pixel positions (n, 2) (centres at +0.5).

    Returns
    -------
    (n, c) float64
    """
    img = np.asarray(image, dtype=np.float64)
    h, w = img.shape[:2]
    u = np.clip(px[:, 0] - 0.5, 0, w - 1.000001)
    v = np.clip(px[:, 1] - 0.5, 0, h - 1.000001)
    x0, y0 = np.floor(u).astype(int), np.floor(v).astype(int)
    fx, fy = (u - x0)[:, None], (v - y0)[:, None]
    top = img[y0, x0] * (1 - fx) + img[y0, x0 + 1] * fx
    bottom = img[y0 + 1, x0] * (1 - fx) + img[y0 + 1, x0 + 1] * fx
    return top * (1 - fy) + bottom * fy
