"""Pack tiles into one atlas image, each with a gutter holding its true continuation.

Tiles sit in rows, alternately pointing up and down, so that neighbours share the slanted
direction and waste little space; parallel edges of neighbours are ``2 * gutter + 1`` pixels
apart, so gutters never overlap. Every pixel whose centre lies within ``gutter`` pixels of a
tile is shaded by evaluating that tile's field there, outside the triangle as well as inside:
across an edge the field *is* the neighbour's (the bands match exactly), so bilinear filtering
and the first mip levels read the same colours on both sides.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .frames import SQRT3_2, distance_to_boundary, distance_to_tile

# Beyond the gutter the atlas shades each tile's field on to this fraction of the tile edge:
# three times the scale of features, what a local statistic or a coarse mip level reads past
# an edge (else it reads the neighbour's gutter, a jump, or the flat fill).
ATLAS_APRON = 3.0 / 32.0


@dataclass(frozen=True)
class AtlasLayout:
    """Where each tile lies in the atlas.

    Attributes
    ----------
    shape : tuple of int
        ``(height, width)`` of the atlas in pixels.
    corners_px : (k, 3, 2) float64
        Pixel positions (x right, y down, pixel centres at +0.5) of tile corners c0, c1, c2.
    """

    shape: tuple
    corners_px: np.ndarray


def layout_atlas(n_tiles: int, tile_size: int, gutter: int) -> AtlasLayout:
    """Place ``n_tiles`` tiles of edge ``tile_size`` pixels in rows, near a square atlas.

    Parameters
    ----------
    n_tiles : int
        At least 1.
    tile_size : int
        Tile edge length in pixels.
    gutter : int
        Gutter width in pixels.

    Returns
    -------
    AtlasLayout
    """
    t, g = float(tile_size), float(gutter)
    height = t * SQRT3_2
    # Parallel slanted edges at least 2g+1 apart; whole-pixel steps, so that every tile pointing
    # one way sits on the pixel grid alike (its gutter pixels are computed once).
    step = float(np.ceil(t / 2 + (2 * g + 1) / SQRT3_2))
    row_h = np.ceil(height + 2 * g + 1)
    # Columns so that the atlas is about as wide as it is tall.
    cols = max(1, int(np.ceil(np.sqrt(n_tiles * row_h / step))))
    cols = min(cols, n_tiles)
    rows = int(np.ceil(n_tiles / cols))
    corners = np.zeros((n_tiles, 3, 2))
    for k in range(n_tiles):
        r, c = divmod(k, cols)
        x = g + c * step
        top = g + r * row_h
        if c % 2 == 0:  # up: tile y up is image y down
            corners[k] = [[x, top + height], [x + t, top + height], [x + t / 2, top]]
        else:  # down: the up placement turned 180 degrees
            corners[k] = [[x + t, top], [x, top], [x + t / 2, top + height]]
    width = int(np.ceil(g + (cols - 1) * step + t + g))
    return AtlasLayout((int(rows * row_h), width), corners)


def apron_px(tile_size: int, gutter: int) -> int:
    """Pixels round each tile the atlas is laid out for and shaded over: the gutter (the
    guaranteed-continuous width) or ``ATLAS_APRON`` of the tile edge, whichever is wider."""
    return max(gutter, int(np.ceil(ATLAS_APRON * tile_size)))


def tile_to_px(corners_px, points) -> np.ndarray:
    """Map tile-space points to pixel positions through a tile's corners.

    Parameters
    ----------
    corners_px : (3, 2) float
    points : (n, 2) float

    Returns
    -------
    (n, 2) float64
    """
    origin, ex, ey = tile_frame(np.asarray(corners_px, dtype=np.float64))
    return np.asarray(points, dtype=np.float64) @ np.stack([ex, ey]) + origin


def tile_frame(corners: np.ndarray) -> np.ndarray:
    """(..., 3, 2) float64 ``[origin, x axis, y axis]`` of the affine map of tile space taking
    the tile corners ``(0, 0), (1, 0), (1/2, sqrt(3)/2)`` to ``corners`` (..., 3, 2)."""
    ex = corners[..., 1, :] - corners[..., 0, :]
    ey = (corners[..., 2, :] - corners[..., 0, :] - 0.5 * ex) / SQRT3_2
    return np.stack([corners[..., 0, :], ex, ey], axis=-2)


def gutter_pixels(corners_px, tile_size: int, gutter: int, shape):
    """Pixels whose centres lie within ``gutter`` pixels of a tile, and where they are in it.

    Returns
    -------
    rows, cols : (m,) int64
        Pixel indices.
    points : (m, 2) float64
        The pixel centres in tile space.
    """
    c = np.asarray(corners_px, dtype=np.float64)
    lo = np.maximum(np.floor(c.min(axis=0) - gutter - 1), 0).astype(int)
    hi = np.minimum(np.ceil(c.max(axis=0) + gutter + 1), [shape[1], shape[0]]).astype(int)
    xs, ys = np.meshgrid(np.arange(lo[0], hi[0]), np.arange(lo[1], hi[1]))
    centres = np.stack([xs.ravel() + 0.5, ys.ravel() + 0.5], axis=1)
    ex = c[1] - c[0]
    ey = (c[2] - c[0] - 0.5 * ex) / SQRT3_2
    pts = np.linalg.solve(np.stack([ex, ey]).T, (centres - c[0]).T).T
    keep = distance_to_tile(pts) * tile_size <= gutter
    return ys.ravel()[keep], xs.ravel()[keep], pts[keep]


def hexagonal_taps(radius_px: float, centre_weight: float):
    """A 7-tap prefilter: the pixel centre and six points around it every 60 degrees.

    Invariant under turns by 60 degrees and mirrors, so every tile, however it is turned or
    mirrored in the atlas, filters its field alike; neighbours' pixels then sample one
    smoothed field, and bilinear lookups across an edge differ less at sharp features.

    Returns
    -------
    offsets : (7, 2) float64
        In pixels.
    weights : (7,) float64
        Summing to 1.
    """
    angles = np.arange(6) * np.pi / 3
    ring = radius_px * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    weights = np.concatenate([[centre_weight], np.full(6, (1.0 - centre_weight) / 6)])
    return np.vstack([[0.0, 0.0], ring]), weights


@dataclass(frozen=True)
class EdgePrefilter:
    """A wider prefilter along tile edges: a Gaussian on two hexagonal rings of taps.

    Bilinear lookups on two pixel grids turned 60 degrees against each other differ where the
    field has detail at pixel scale; within ``full_px`` of the tile's boundary (inside or
    outside: the same distance in both tiles on an edge) each pixel averages the field with
    these weights instead, blending back to the everywhere filter over ``fade_px``.

    Attributes
    ----------
    offsets : (19, 2) float64
        In pixels: the centre, the hexagon of :func:`hexagonal_taps` (``spacing``), then the
        hexagons at ``sqrt(3) * spacing`` (turned 30 degrees) and ``2 * spacing``.
    weights : (19,) float64
        Gaussian of ``sigma_px``, summing to 1.
    full_px, fade_px : float
    """

    offsets: np.ndarray
    weights: np.ndarray
    full_px: float
    fade_px: float

    @classmethod
    def gaussian(cls, spacing_px: float, sigma_px: float, full_px: float, fade_px: float):
        angles = np.arange(6) * np.pi / 3
        rings = [np.zeros((1, 2))]
        for r, turn in ((1.0, 0.0), (np.sqrt(3.0), np.pi / 6), (2.0, 0.0)):
            rings.append(r * spacing_px * np.stack([np.cos(angles + turn),
                                                    np.sin(angles + turn)], axis=1))
        offsets = np.vstack(rings)
        w = np.exp(-0.5 * (offsets**2).sum(axis=1) / sigma_px**2)
        return cls(offsets, w / w.sum(), float(full_px), float(fade_px))

    def share(self, pixels_px) -> np.ndarray:
        """(m,) float64 in [0, 1]: this filter's part at pixels ``pixels_px`` from the boundary
        (1 up to ``full_px``, a smoothstep down to 0 at ``full_px + fade_px``)."""
        s = np.clip((self.full_px + self.fade_px - pixels_px) / self.fade_px, 0.0, 1.0)
        return s * s * (3.0 - 2.0 * s)


def render_atlas(layout: AtlasLayout, tile_size: int, gutter: int, shade, taps=None,
                 edge: EdgePrefilter | None = None):
    """Shade every tile and its gutter into one image.

    Parameters
    ----------
    layout : AtlasLayout
    tile_size, gutter : int
    shade : callable
        ``shade(k, points)`` returns the (m, 3) float colours in [0, 1] of tile ``k`` at
        tile-space points (m, 2).
    taps : (offsets (s, 2), weights (s,)), optional
        Prefilter: each pixel averages the field at these offsets (pixels, in tile space);
        see :func:`hexagonal_taps`. Default: the pixel centre alone.
    edge : EdgePrefilter, optional
        The filter near the boundary, with ``taps`` (required then) its first offsets.

    Returns
    -------
    (h, w, 3) uint8
        Pixels outside every gutter hold the mean colour of the tiles (mip levels beyond the
        gutter then fade to it instead of to black).
    """
    img = np.zeros((*layout.shape, 3))
    covered = np.zeros(layout.shape, dtype=bool)
    templates = {}
    for k, corners in enumerate(layout.corners_px):
        # Tiles differing by whole pixels share their gutter pixels, shifted.
        shift = np.floor(corners.min(axis=0)) - gutter - 1
        key = tuple(np.round(corners - shift, 9).ravel())
        if key not in templates:
            rows, cols, pts = gutter_pixels(corners - shift, tile_size, gutter,
                                            (np.inf, np.inf))
            share = (edge.share(distance_to_boundary(pts) * tile_size) if edge is not None
                     else np.zeros(len(pts)))
            templates[key] = rows, cols, pts, share
        rows, cols, pts, share = templates[key]
        rows, cols = rows + int(shift[1]), cols + int(shift[0])
        if taps is None:
            colour = shade(k, pts)
        else:
            colour = np.zeros((len(pts), 3))
            far = share == 0.0
            colour[far] = _filtered(shade, k, pts[far], *taps, tile_size)
            if not far.all():
                base = np.zeros(len(edge.offsets))
                base[:len(taps[1])] = taps[1]
                s = share[~far, None]
                colour[~far] = _filtered(shade, k, pts[~far], edge.offsets,
                                         (1.0 - s) * base + s * edge.weights, tile_size)
        img[rows, cols] = np.clip(colour, 0.0, 1.0)
        covered[rows, cols] = True
    if covered.any():
        img[~covered] = img[covered].mean(axis=0)
    return np.round(img * 255.0).astype(np.uint8)


def _filtered(shade, k, pts, offsets, weights, tile_size) -> np.ndarray:
    """(m, 3) colours of tile ``k`` averaged over ``offsets`` (pixels) about ``pts``, with
    ``weights`` (s,) shared by every point or (m, s) per point."""
    many = (pts[None, :, :] + offsets[:, None, :] / tile_size).reshape(-1, 2)
    colours = shade(k, many).reshape(len(offsets), len(pts), 3)
    if np.ndim(weights) == 1:
        return np.tensordot(weights, colours, 1)
    return np.einsum("ms,smc->mc", weights, colours)
