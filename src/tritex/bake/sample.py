"""Read the tile atlas over a texel's footprint: supersamples, each from a mip level."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._numba import njit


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


def sample_footprints(pyramid: Pyramid, centre, jacobian, samples: int,
                      max_samples: int, width: float = 1.0) -> np.ndarray:
    """(k, c) float32 mean colour over each texel's footprint in the atlas.

    Parameters
    ----------
    pyramid : Pyramid
    centre : (k, 2) float64
        Atlas pixel position of each texel centre (x right, y down, pixel centres at +0.5).
    jacobian : (k, 2, 2) float64
        Atlas pixels per texel step (column 0: one texel right; column 1: one texel down).
    samples : int
        Supersamples per axis; a footprint wider than the coarsest level's pixel takes more,
        up to ``max_samples``.
    max_samples : int
    width : float
        Filter width in texels: 1 is a box over the texel; wider is a tent over ``width``
        texels (a band limit that bilinear reconstruction on either side of a seam agrees on).

    Returns
    -------
    (k, c) float32
        Each texel the weighted mean of ``n x n`` stratified samples over ``width`` texels,
        each read trilinearly at the mip level of its ``width / n`` share of the footprint.
    """
    return njit(_sample_kernel)(
        np.ascontiguousarray(centre, np.float64), np.ascontiguousarray(jacobian, np.float64),
        int(samples), int(max_samples), float(width), pyramid.data, pyramid.levels,
        pyramid.channels)


def _sample_kernel(centre, jac, samples, max_samples, width, data, levels, ch):
    k = centre.shape[0]
    out = np.zeros((k, ch), np.float32)
    top = levels.shape[0] - 1
    acc = np.zeros(ch)
    for t in range(k):
        fx = np.sqrt(jac[t, 0, 0] ** 2 + jac[t, 1, 0] ** 2)
        fy = np.sqrt(jac[t, 0, 1] ** 2 + jac[t, 1, 1] ** 2)
        foot = max(fx, fy) * width
        n = samples
        if foot / n > 2.0 ** top:
            n = min(max_samples, int(np.ceil(foot / 2.0 ** top)))
        lod = min(max(np.log2(max(foot / n, 1e-30)), 0.0), float(top))
        l0 = min(int(lod), top)
        l1 = min(l0 + 1, top)
        frac = lod - l0
        acc[:] = 0.0
        total = 0.0
        for a in range(n):
            ox = ((a + 0.5) / n - 0.5) * width
            for b in range(n):
                oy = ((b + 0.5) / n - 0.5) * width
                x = centre[t, 0] + jac[t, 0, 0] * ox + jac[t, 0, 1] * oy
                y = centre[t, 1] + jac[t, 1, 0] * ox + jac[t, 1, 1] * oy
                w = 1.0
                if width > 1.0:  # a tent over the width
                    w = (1.0 - abs(ox) / (0.5 * width)) * (1.0 - abs(oy) / (0.5 * width))
                total += w
                for q in range(2):
                    lvl = l0 if q == 0 else l1
                    weight = w * (1.0 - frac) if q == 0 else w * frac
                    if weight == 0.0:
                        continue
                    offset, h, wd = levels[lvl, 0], levels[lvl, 1], levels[lvl, 2]
                    scale = 0.5 ** lvl
                    u = min(max(x * scale - 0.5, 0.0), wd - 1.0)
                    v = min(max(y * scale - 0.5, 0.0), h - 1.0)
                    x0, y0 = min(int(u), max(wd - 2, 0)), min(int(v), max(h - 2, 0))
                    x1, y1 = min(x0 + 1, wd - 1), min(y0 + 1, h - 1)
                    gx, gy = u - x0, v - y0
                    for c in range(ch):
                        p00 = data[offset + (y0 * wd + x0) * ch + c]
                        p01 = data[offset + (y0 * wd + x1) * ch + c]
                        p10 = data[offset + (y1 * wd + x0) * ch + c]
                        p11 = data[offset + (y1 * wd + x1) * ch + c]
                        upper = p00 + (p01 - p00) * gx
                        lower = p10 + (p11 - p10) * gx
                        acc[c] += weight * (upper + (lower - upper) * gy)
        for c in range(ch):
            out[t, c] = acc[c] / total
    return out
