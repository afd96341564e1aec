"""The tile atlas as a mip pyramid in one buffer, for the bake's per-texel reads
(:mod:`.paint`)."""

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
