"""Tile space and the frames strips and corners are laid in (shared/DESIGN.md section 2).

A strip lives in its own frame: ``x`` from 0 to 1 along its edge, ``y > 0`` on its ``E`` side.
Label ``E`` on tile edge ``i`` lays it with ``x`` from corner ``i`` to corner ``i + 1`` and
``y`` along the edge's left normal (into the tile); ``Ē`` first turns it 180 degrees about the
edge's midpoint, ``(x, y) -> (1 - x, -y)``. A neighbour laying the complementary label on the
same edge, traversed the other way, puts every strip point at the same place.
"""

from __future__ import annotations

import numpy as np

SQRT3_2 = float(np.sqrt(3.0) / 2.0)
# Tile corners c0, c1, c2, counter-clockwise; tile area sqrt(3) / 4.
CORNERS = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, SQRT3_2]])
TILE_AREA = float(np.sqrt(3.0) / 4.0)
# Unit direction of edge i (corner i to corner i+1) and its left normal (into the tile).
EDGE_DIR = np.roll(CORNERS, -1, axis=0) - CORNERS
EDGE_NORMAL = np.stack([-EDGE_DIR[:, 1], EDGE_DIR[:, 0]], axis=1)


def strip_transform(edge: int, flipped: bool):
    """The affine map from a strip's frame to tile space for one tile edge and label side.

    Parameters
    ----------
    edge : int
        Tile edge 0, 1 or 2.
    flipped : bool
        True for a ``Ē`` label (the strip turned 180 degrees).

    Returns
    -------
    (2, 2) float64, (2,) float64
        ``A, b`` with tile point ``= A @ strip point + b``; vectors map by ``A`` alone.
    """
    a = np.stack([EDGE_DIR[edge], EDGE_NORMAL[edge]], axis=1)
    b = CORNERS[edge].copy()
    if flipped:
        b = b + a @ np.array([1.0, 0.0])
        a = -a
    return a, b


def segment_transform(start, direction):
    """``A, b`` laying the strip frame on the unit segment ``start -> start + direction``."""
    d = np.asarray(direction, dtype=np.float64)
    a = np.array([[d[0], -d[1]], [d[1], d[0]]])
    return a, np.asarray(start, dtype=np.float64)


def rotation(angle: float) -> np.ndarray:
    """(2, 2) float64 rotation by ``angle`` radians."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def band_samples(width: float, spacing: float, corner_width=None, taper: float = 0.0):
    """Points of the strip frame near the segment (0, 0)-(1, 0), on a grid.

    The band is the set of points within ``width`` of the segment, narrowed to
    ``corner_width`` within ``taper`` of either end (measured along the segment). Every point
    of it lies within ``spacing / sqrt(2)`` of a sample.

    Returns
    -------
    (k, 2) float64
    """
    xs = np.arange(-width, 1.0 + width + spacing / 2, spacing)
    ys = np.arange(-width, width + spacing / 2, spacing)
    g = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    dx = np.maximum(np.maximum(-g[:, 0], g[:, 0] - 1.0), 0.0)
    limit = np.full(len(g), width)
    if corner_width is not None:
        near_end = np.minimum(g[:, 0], 1.0 - g[:, 0]) < taper
        limit[near_end] = corner_width
    keep = np.hypot(dx, g[:, 1]) <= limit + spacing / np.sqrt(2.0)
    return g[keep]


def distance_to_tile(p) -> np.ndarray:
    """Distance from each point to the tile (0 inside), in tile units.

    Parameters
    ----------
    p : (k, 2) float

    Returns
    -------
    (k,) float64
    """
    p = np.asarray(p, dtype=np.float64)
    best = np.full(len(p), np.inf)
    inside = np.ones(len(p), dtype=bool)
    for i in range(3):
        rel = p - CORNERS[i]
        t = np.clip(rel @ EDGE_DIR[i], 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(rel - t[:, None] * EDGE_DIR[i], axis=1))
        inside &= rel @ EDGE_NORMAL[i] >= 0.0
    return np.where(inside, 0.0, best)


def distance_to_boundary(p) -> np.ndarray:
    """Distance from each point to the tile's boundary, inside or outside, in tile units.

    Away from the corners, a point ``d`` inside one tile's edge is ``d`` outside its
    neighbour's, so both tiles see the same distance there.

    Parameters
    ----------
    p : (k, 2) float

    Returns
    -------
    (k,) float64
    """
    p = np.asarray(p, dtype=np.float64)
    inside = np.min([(p - CORNERS[i]) @ EDGE_NORMAL[i] for i in range(3)], axis=0)
    return np.where(inside > 0.0, inside, distance_to_tile(p))
