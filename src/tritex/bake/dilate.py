"""Padding: rings of texels around the charts, each the mean of its already-set neighbours."""

from __future__ import annotations

import numpy as np

from .._numba import njit


def dilate(image: np.ndarray, written: np.ndarray, padding: int) -> np.ndarray:
    """``image`` grown ``padding`` rings of texels out of the ``written`` ones, the rest set to
    the mean written colour (so coarse mip levels keep the texture's tone).

    Ring ``r`` holds the unwritten texels with a neighbour (of 8) in ring ``r - 1`` or
    written; each takes the mean of those neighbours. Written texels are never changed.

    Parameters
    ----------
    image : (h, w, c) float32
        Changed in place (and returned).
    written : (h, w) bool
    padding : int
        Rings; 0 leaves only the mean fill.

    Returns
    -------
    (h, w, c) float32
        ``image``.

    Example
    -------
    >>> img = np.zeros((1, 4, 1), np.float32); img[0, 0] = 8
    >>> dilate(img, np.array([[True, False, False, False]]), 2)[0, :, 0].tolist()
    [8.0, 8.0, 8.0, 8.0]
    """
    h, w, c = image.shape
    if image.dtype != np.float32 or not image.flags.c_contiguous:
        raise TypeError("dilate works in place on a C-contiguous float32 image")
    done = np.ascontiguousarray(written, np.bool_).reshape(h * w).copy()
    if done.any():
        njit(_rings)(image.reshape(h * w, c), done, h, w, int(padding))
    return image


def _rings(img, done, h, w, padding):
    """Set ``padding`` rings of texels in ``img`` (h * w, c) around the ``done`` ones, and the
    rest to the mean of the ``done`` ones."""
    n, c = img.shape
    mean = np.zeros(c)
    m = 0
    queued = done.copy()
    front = np.zeros(n, np.int32)
    count = 0
    for k in range(n):
        if done[k]:
            m += 1
            for j in range(c):
                mean[j] += img[k, j]
            continue
        y, x = k // w, k % w
        if 0 < y < h - 1 and 0 < x < w - 1:  # inside: no bounds to check
            near = (done[k - w - 1] or done[k - w] or done[k - w + 1] or done[k - 1]
                    or done[k + 1] or done[k + w - 1] or done[k + w] or done[k + w + 1])
        else:
            near = False
            for dy in range(-1, 2):
                for dx in range(-1, 2):
                    yy, xx = y + dy, x + dx
                    if 0 <= yy < h and 0 <= xx < w and done[yy * w + xx]:
                        near = True
        if near:
            front[count] = k
            count += 1
            queued[k] = True
    mean /= m
    nxt = np.zeros(n, np.int32)
    for _ in range(padding):
        if count == 0:
            break
        value = np.zeros((count, c))
        for q in range(count):
            k = front[q]
            y, x = k // w, k % w
            m = 0
            for dy in range(-1, 2):
                for dx in range(-1, 2):
                    yy, xx = y + dy, x + dx
                    if 0 <= yy < h and 0 <= xx < w and done[yy * w + xx]:
                        value[q] += img[yy * w + xx]
                        m += 1
            value[q] /= m
        grown = 0
        for q in range(count):
            k = front[q]
            img[k] = value[q]
            done[k] = True
        for q in range(count):
            y, x = front[q] // w, front[q] % w
            for dy in range(-1, 2):
                for dx in range(-1, 2):
                    yy, xx = y + dy, x + dx
                    if 0 <= yy < h and 0 <= xx < w and not queued[yy * w + xx]:
                        queued[yy * w + xx] = True
                        nxt[grown] = yy * w + xx
                        grown += 1
        front, nxt, count = nxt, front, grown
    for k in range(n):
        if not done[k]:
            for j in range(c):
                img[k, j] = mean[j]

