"""A debugging picture of a tiling: the cut mesh with each patch in its own colour and the
geodesic edges drawn dark, seen from two opposite sides (issue 3, ``--patches-render``).

Software rasterisation (numpy + numba, a z-buffer, orthographic views along the mesh's thinnest
principal axis), written with Pillow, so it runs on any machine with no GPU or display.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numba import njit

from ..errors import check_range
from ..io_atomic import atomic_path
from ..mesh.topology import csr_row_ids

# The views are as wide as the shape, up to this many view heights.
MAX_ASPECT = 4.0


def patch_colors(n: int) -> np.ndarray:
    """(n, 3) float64 well-separated RGB colours in [0, 1], the same for the same patch index."""
    i = np.arange(n)
    hue = (i * 0.6180339887498949) % 1.0
    sat = 0.45 + 0.35 * ((i * 7) % 5) / 4
    val = 0.75 + 0.25 * ((i * 3) % 4) / 3
    h6 = hue * 6
    k = np.stack([(5 + h6) % 6, (3 + h6) % 6, (1 + h6) % 6], axis=1)
    return val[:, None] - val[:, None] * sat[:, None] * np.clip(np.minimum(k, 4 - k), 0, 1)


def render_patches(tiling, path, *, size: int = 800) -> Path:
    """Write a PNG of ``tiling``: patches coloured, geodesic edges dark, two opposite views.

    Parameters
    ----------
    tiling : Tiling
        From :func:`tritex.tile_surface`.
    path : str or os.PathLike
        The PNG to write (atomically: no partial file on failure).
    size : int
        Height of each view in pixels. A view is as wide as the shape (``size`` to
        ``4 * size``); the two views sit side by side, or one above the other for a long shape.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    from PIL import Image

    check_range("size", size, 64, 8192, integer=True)
    v = tiling.vertices
    centre = v.mean(axis=0)
    # View along the thinnest principal axis, from both sides.
    _, _, axes = np.linalg.svd(v - centre, full_matrices=False)
    right, up, forward = axes[0], axes[1], axes[2]
    colors = patch_colors(int(tiling.face_patch.max()) + 1)[tiling.face_patch]
    sides = tiling.sides
    path_id = csr_row_ids(sides.ptr)
    same = path_id[1:] == path_id[:-1]
    segments = np.stack([sides.node[:-1][same], sides.node[1:][same]], axis=1)
    p = v - centre
    # Views as wide as the shape (up to 4 x size), stacked across its long side.
    aspect = np.ptp(p @ right) / max(np.ptp(p @ up), 1e-300)
    width = int(round(size * min(max(aspect, 1.0), MAX_ASPECT)))
    views = [
        _render_view(v, tiling.faces, colors, segments, centre, right, up, forward, size, width),
        _render_view(v, tiling.faces, colors, segments, centre, -right, up, -forward, size,
                     width),
    ]
    image = np.concatenate(views, axis=0 if aspect > 1.0 else 1)
    with atomic_path(path) as tmp:
        Image.fromarray(image).save(tmp, format="PNG")
    return Path(path)


def _render_view(v, faces, colors, segments, centre, right, up, forward, height, width):
    """(height, width, 3) uint8 orthographic view looking along ``forward``."""
    p = v - centre
    x, y, z = p @ right, p @ up, p @ forward
    scale = min(width / np.ptp(x), height / np.ptp(y)) / 1.05
    sx = width / 2 + (x - (x.max() + x.min()) / 2) * scale
    sy = height / 2 - (y - (y.max() + y.min()) / 2) * scale
    depth = z  # smaller is nearer: the camera sits on the -forward side
    e1 = v[faces[:, 1]] - v[faces[:, 0]]
    e2 = v[faces[:, 2]] - v[faces[:, 0]]
    n = np.cross(e1, e2)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    shade = 0.35 + 0.65 * np.abs(n @ forward)
    rgb = np.clip(colors * shade[:, None], 0, 1)
    img = np.full((height, width, 3), 255.0)
    zbuf = np.full((height, width), np.inf)
    screen = np.stack([sx, sy, depth], axis=1)
    _raster_triangles(screen, faces, rgb * 255.0, img, zbuf)
    bias = 2e-3 * (np.ptp(depth) + 1e-300)
    _raster_lines(screen, segments, np.array([20.0, 20.0, 20.0]), img, zbuf, bias)
    return img.astype(np.uint8)


@njit(cache=True)
def _raster_triangles(s, faces, rgb, img, zbuf):
    h, w = zbuf.shape
    for f in range(len(faces)):
        a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
        x0, y0, x1, y1, x2, y2 = s[a, 0], s[a, 1], s[b, 0], s[b, 1], s[c, 0], s[c, 1]
        area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        if area == 0.0:
            continue
        lo_x = max(int(np.floor(min(x0, x1, x2))), 0)
        hi_x = min(int(np.ceil(max(x0, x1, x2))), w - 1)
        lo_y = max(int(np.floor(min(y0, y1, y2))), 0)
        hi_y = min(int(np.ceil(max(y0, y1, y2))), h - 1)
        for py in range(lo_y, hi_y + 1):
            for px in range(lo_x, hi_x + 1):
                qx, qy = px + 0.5, py + 0.5
                w0 = ((x1 - qx) * (y2 - qy) - (x2 - qx) * (y1 - qy)) / area
                w1 = ((x2 - qx) * (y0 - qy) - (x0 - qx) * (y2 - qy)) / area
                w2 = 1.0 - w0 - w1
                if w0 < 0 or w1 < 0 or w2 < 0:
                    continue
                z = w0 * s[a, 2] + w1 * s[b, 2] + w2 * s[c, 2]
                if z < zbuf[py, px]:
                    zbuf[py, px] = z
                    img[py, px, 0] = rgb[f, 0]
                    img[py, px, 1] = rgb[f, 1]
                    img[py, px, 2] = rgb[f, 2]


@njit(cache=True)
def _raster_lines(s, segments, color, img, zbuf, bias):
    h, w = zbuf.shape
    for i in range(len(segments)):
        a, b = segments[i, 0], segments[i, 1]
        dx, dy = s[b, 0] - s[a, 0], s[b, 1] - s[a, 1]
        steps = int(max(abs(dx), abs(dy)) * 2) + 1
        for k in range(steps + 1):
            t = k / steps
            x = s[a, 0] + t * dx
            y = s[a, 1] + t * dy
            z = s[a, 2] + t * (s[b, 2] - s[a, 2])
            px, py = int(x), int(y)
            if 0 <= px < w and 0 <= py < h and z <= zbuf[py, px] + bias:
                img[py, px, 0] = color[0]
                img[py, px, 1] = color[1]
                img[py, px, 2] = color[2]
