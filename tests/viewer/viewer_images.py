"""Numbers from viewer screenshots: where the model is, how textured it looks, what changed.

Images are ``(h, w, 3) float`` arrays of 0-255 RGB. The viewer clears to one flat colour
(:data:`BACKGROUND`, ``#2e3440``), so the model is every pixel far enough from it.
"""

from __future__ import annotations

import numpy as np

BACKGROUND = np.array([46.0, 52.0, 64.0])
#: A pixel is the model's when some channel differs from the background by more than this.
MODEL_TOL = 12.0
#: A pixel changed between two screenshots when some channel differs by more than this.
CHANGE_TOL = 10.0
#: Width of the side panel in CSS pixels (viewer/src/viewer.css, #panel).
PANEL_PX = 280


def load(path) -> np.ndarray:
    """``(h, w, 3) float`` RGB of a PNG."""
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"), dtype=np.float64)


def model_mask(img: np.ndarray) -> np.ndarray:
    """``(h, w) bool``: pixels that are not the background."""
    return np.abs(img - BACKGROUND).max(axis=2) > MODEL_TOL


def erode(mask: np.ndarray, r: int = 2) -> np.ndarray:
    """``mask`` shrunk by ``r`` pixels (a square structuring element), so that silhouette
    pixels, half background, stay out of texture statistics."""
    out = mask.copy()
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            out &= np.roll(np.roll(mask, dy, axis=0), dx, axis=1)
    return out


def bbox(mask: np.ndarray) -> tuple[int, int, int, int]:
    """``(x0, y0, x1, y1)`` of the mask's pixels, inclusive."""
    ys, xs = np.nonzero(mask)
    return int(xs.min()), int(ys.min()), int(xs.max()), int(ys.max())


def luminance(img: np.ndarray) -> np.ndarray:
    return img @ np.array([0.2126, 0.7152, 0.0722])


def detail(img: np.ndarray, mask: np.ndarray) -> float:
    """RMS of the luminance Laplacian over the eroded mask: high where a texture puts detail
    at the pixel scale, low on smoothly shaded plain surfaces."""
    y = luminance(img)
    lap = 4 * y - np.roll(y, 1, 0) - np.roll(y, -1, 0) - np.roll(y, 1, 1) - np.roll(y, -1, 1)
    inner = erode(mask, 2)
    return float(np.sqrt(np.mean(lap[inner] ** 2)))


def saturation(img: np.ndarray, mask: np.ndarray) -> float:
    """Mean (max - min) / max of RGB over the mask: 0 for greys."""
    px = img[mask]
    hi = px.max(axis=1)
    return float(np.mean((hi - px.min(axis=1)) / np.maximum(hi, 1.0)))


def changed(a: np.ndarray, b: np.ndarray, mask: np.ndarray | None = None) -> float:
    """Fraction of pixels (of ``mask``, or of all) that differ between ``a`` and ``b``."""
    diff = np.abs(a - b).max(axis=2) > CHANGE_TOL
    return float(diff[mask].mean() if mask is not None else diff.mean())
