"""Read the tile atlas over a texel's footprint: supersamples, each from a mip level."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Pyramid:
    """A box-filtered mip pyramid packed in one buffer.

    Attributes
    ----------
    data : (t,) float32
        Every level's (h_l, w_l, c) pixels, level 0 first, row-major.
    levels : (L, 3) int64
        ``(offset, h_l, w_l)`` of each level in :attr:`data`; level ``l`` pixel ``i`` covers
        level-0 pixels ``[i * 2**l, (i + 1) * 2**l)`` (odd sizes padded by the edge).
    channels : int
    """

    data: np.ndarray
    levels: np.ndarray
    channels: int


def mip_pyramid(image: np.ndarray, max_lod: int) -> Pyramid:
    """The mip pyramid of ``image`` (h, w, c) uint8 or float, levels 0..``max_lod`` (fewer if
    the image is smaller)."""
    level = np.asarray(image, np.float32)
    if level.ndim == 2:
        level = level[:, :, None]
    parts, meta, offset = [], [], 0
    for lod in range(max_lod + 1):
        h, w = level.shape[:2]
        parts.append(level.ravel())
        meta.append((offset, h, w))
        offset += level.size
        if lod == max_lod or (h == 1 and w == 1):
            break
        padded = np.pad(level, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")
        level = 0.25 * (padded[0::2, 0::2] + padded[1::2, 0::2] + padded[0::2, 1::2]
                        + padded[1::2, 1::2])
    return Pyramid(np.concatenate(parts), np.asarray(meta, np.int64), level.shape[2])


def sample_one(cx, cy, jxx, jxy, jyx, jyy, filt, pyramid):
    """Numba helper: the mean RGB colour over one texel's footprint in the atlas.

    ``(cx, cy)`` is the atlas pixel position of the texel centre (x right, y down, pixel
    centres at +0.5); ``(jxx, jyx)`` and ``(jxy, jyy)`` the atlas pixels per texel step right
    and down. ``filt`` is ``(samples, max_samples, width)``: ``n x n`` stratified samples
    (``n = samples``, more up to ``max_samples`` where the footprint is wider than the
    coarsest level's pixel) over ``width`` texels (1: a box over the texel; wider: a tent),
    each read trilinearly at the mip level of its ``width / n`` share of the footprint.
    ``pyramid`` is ``(data, levels)`` of a 3-channel :class:`Pyramid`. Returns ``(r, g, b)``.
    """
    samples, max_samples, width = filt
    data, levels = pyramid
    top = levels.shape[0] - 1
    coarse = float(1 << top)  # level-0 pixels per pixel of the coarsest level
    foot = np.sqrt(max(jxx * jxx + jyx * jyx, jxy * jxy + jyy * jyy)) * width
    n = samples
    if foot > n * coarse:
        n = min(max_samples, int(np.ceil(foot / coarse)))
    lod = min(max(np.log2(max(foot / n, 1e-30)), 0.0), float(top))
    l0 = min(int(lod), top)
    l1 = min(l0 + 1, top)
    frac = lod - l0
    r = g = b = total = 0.0
    for i in range(n):
        ox = ((i + 0.5) / n - 0.5) * width
        for j in range(n):
            oy = ((j + 0.5) / n - 0.5) * width
            w = 1.0
            if width > 1.0:  # a tent over the width
                w = (1.0 - abs(ox) / (0.5 * width)) * (1.0 - abs(oy) / (0.5 * width))
            total += w
            x, y = cx + jxx * ox + jxy * oy, cy + jyx * ox + jyy * oy
            r0, g0, b0 = level_read(data, levels, l0, x, y)
            r1, g1, b1 = level_read(data, levels, l1, x, y) if frac > 0.0 else (r0, g0, b0)
            r += w * (r0 + (r1 - r0) * frac)
            g += w * (g0 + (g1 - g0) * frac)
            b += w * (b0 + (b1 - b0) * frac)
    return r / total, g / total, b / total


def level_read(data, levels, lvl, x, y):
    """Numba helper: the bilinear RGB read of mip level ``lvl`` at level-0 pixel position
    ``(x, y)``, clamped to the edge."""
    offset, h, wd = levels[lvl, 0], levels[lvl, 1], levels[lvl, 2]
    scale = 1.0 / (1 << lvl)
    u = min(max(x * scale - 0.5, 0.0), wd - 1.0)
    v = min(max(y * scale - 0.5, 0.0), h - 1.0)
    x0, y0 = min(int(u), max(wd - 2, 0)), min(int(v), max(h - 2, 0))
    x1, y1 = min(x0 + 1, wd - 1), min(y0 + 1, h - 1)
    gx, gy = u - x0, v - y0
    p00, p01 = offset + (y0 * wd + x0) * 3, offset + (y0 * wd + x1) * 3
    p10, p11 = offset + (y1 * wd + x0) * 3, offset + (y1 * wd + x1) * 3
    w00, w01, w10, w11 = (1 - gx) * (1 - gy), gx * (1 - gy), (1 - gx) * gy, gx * gy
    return (w00 * data[p00] + w01 * data[p01] + w10 * data[p10] + w11 * data[p11],
            w00 * data[p00 + 1] + w01 * data[p01 + 1] + w10 * data[p10 + 1]
            + w11 * data[p11 + 1],
            w00 * data[p00 + 2] + w01 * data[p01 + 2] + w10 * data[p10 + 2]
            + w11 * data[p11 + 2])
