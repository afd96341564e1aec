"""Padding: texels around the charts take the colour of the nearest written texel."""

from __future__ import annotations

import numpy as np


def dilate(image: np.ndarray, written: np.ndarray, padding: int) -> np.ndarray:
    """``image`` with every unwritten texel within ``padding`` texels of a written one set to
    that texel's colour, and the rest to the mean written colour (so coarse mip levels keep the
    texture's tone).

    Parameters
    ----------
    image : (h, w, c) float32 or uint8
    written : (h, w) bool
    padding : int
        Dilation radius in texels (Euclidean); 0 leaves the background as it is but for the
        mean fill.

    Returns
    -------
    (h, w, c) same dtype as ``image``
    """
    from scipy import ndimage

    out = image.copy()
    if not written.any():
        return out
    mean = image[written].mean(axis=0)
    if padding > 0:
        dist, (iy, ix) = ndimage.distance_transform_edt(~written, return_indices=True)
        near = (dist <= padding) & ~written
        out[near] = image[iy[near], ix[near]]
        rest = ~written & ~near
    else:
        rest = ~written
    out[rest] = mean.astype(image.dtype)
    return out
