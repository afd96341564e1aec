"""The homogeneity figure's statistics, as ``shared/tools/check_homogeneity.py`` takes them:
local maps of grey mean, contrast and edge density, and the figure of a rendered tile set. The
generators use them to pick corners and strips that look like the texture itself."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from .atlas import apron_px, layout_atlas, render_atlas

GREY = np.array([0.299, 0.587, 0.114])  # luma weights, as the homogeneity figure uses
# The figure's zones, in tile heights: the corner (largest barycentric coordinate over
# 1 - CORNER_ZONE), the edge band, and the interior (over 0.15 from every edge, under 0.7).
CORNER_ZONE = 0.1
EDGE_HEIGHTS = 0.05
INTERIOR_ZONE = (0.15, 0.7)


def local_stats(grey, sigma: float, smooth: float = 0.8, mode: str = "reflect"):
    """Local grey mean, contrast (standard deviation) and edge density (gradient magnitude)
    of an image at scale ``sigma`` pixels, gradients taken after a Gaussian of ``smooth``
    pixels: three (h, w) float64 maps (as ``shared/tools/check_homogeneity.py`` measures
    them; ``mode`` is how the Gaussians extend the image past its border)."""

    m = ndimage.gaussian_filter(grey, sigma, mode=mode)
    var = np.maximum(ndimage.gaussian_filter(grey * grey, sigma, mode=mode) - m * m, 0.0)
    soft = ndimage.gaussian_filter(grey, smooth, mode=mode)
    gx = ndimage.sobel(soft, 1) / 8.0
    gy = ndimage.sobel(soft, 0) / 8.0
    return m, np.sqrt(var), np.sqrt(ndimage.gaussian_filter(gx * gx + gy * gy, sigma, mode=mode))


def tile_set_departure(shaders, tile_size: int, gutter: int) -> float:
    """The largest relative departure of edge and corner statistics from the interior's over
    tiles rendered into an atlas, as ``shared/tools/check_homogeneity.py`` measures a tile set.

    Parameters
    ----------
    shaders : list of callable
        Per tile, tile-space points (k, 2) -> colours (k, 3).
    tile_size, gutter : int
        As the atlas (pixels).

    Returns
    -------
    float
        ``max |ratio - 1|`` over grey mean, contrast and edge density, edge and corner zones.
    """
    outer = apron_px(tile_size, gutter)
    atlas = layout_atlas(len(shaders), tile_size, outer)
    img = render_atlas(atlas, tile_size, outer, lambda k, pts: shaders[k](pts))
    maps = local_stats(img.astype(np.float64) @ GREY, max(tile_size / 32.0, 1.5))
    sums = np.zeros((3, 3))  # (zone: edge, corner, interior) x statistic
    for corners in atlas.corners_px:
        rows, cols, b = _tile_pixels(corners)
        low, top = b.min(axis=1), b.max(axis=1)
        zones = [low < EDGE_HEIGHTS, top > 1.0 - CORNER_ZONE,
                 (low > INTERIOR_ZONE[0]) & (top < INTERIOR_ZONE[1])]
        for z, sel in enumerate(zones):
            sums[z] += [m[rows[sel], cols[sel]].mean() for m in maps]
    return float(np.max(np.abs(sums[:2] / sums[2] - 1.0)))


def _tile_pixels(corners):
    """Pixels whose centres lie in the triangle ``corners`` (3, 2) px: rows, cols (k,) int and
    barycentric coordinates (k, 3)."""
    lo = np.floor(corners.min(axis=0)).astype(int)
    hi = np.ceil(corners.max(axis=0)).astype(int)
    xs, ys = np.meshgrid(np.arange(lo[0], hi[0]), np.arange(lo[1], hi[1]))
    p = np.stack([xs.ravel() + 0.5, ys.ravel() + 0.5], axis=1)
    lam = np.linalg.solve(np.stack([corners[1] - corners[0], corners[2] - corners[0]], axis=1),
                          (p - corners[0]).T).T
    b = np.column_stack([1.0 - lam.sum(axis=1), lam])
    inside = np.all(b >= 0.0, axis=1)
    return ys.ravel()[inside], xs.ravel()[inside], b[inside]
