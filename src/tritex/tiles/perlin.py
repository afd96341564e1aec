"""Perlin-type gradient noise on the triangular lattice (the lattice of simplex noise), meeting
boundary conditions exactly (paper section 4.3).

Octave ``o`` subdivides the tile edge into ``m = frequency * 2**o`` parts; its lattice nodes
(``a * u + b * v`` with ``u = (1/m, 0)``, ``v = (1/(2m), sqrt(3)/(2m))``, integers ``a, b``)
map to nodes under every turn by 60 degrees about a corner and every 180-degree turn about an
edge midpoint, so strips and corners can be laid by exact integer maps. Each node holds a plane
(the paper's "elevation and normal"): a value and a gradient. The noise at ``p`` blends the
planes of the nodes within ``R`` (the small triangle's height, so at most its three corners)
with weights ``(1 - d²/R²)³`` normalised to sum to one: smooth, bounded influence.

A node within ``band + R`` of an edge can change that edge's band, so its plane comes from the
edge's strip (hashed from the strip's edge type and the node's coordinates in the strip frame,
the gradient turned with the strip). A node within ``band + R`` of two of the six lines through
a corner comes from the corner's configuration (hashed from the corner's material and the
node's offset turned into one 60-degree sector, the gradient turned back): invariant under
turns by 60 degrees, with a zero gradient on the corner node itself. Every other node is the
tile's own. All random values come from a counter-based hash, as in the paper: nothing is
stored, the same key always gives the same plane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._numba import njit
from ..errors import ParameterError
from ..tolerances import (
    PERLIN_ABS_SOFTNESS,
    PERLIN_KERNEL,
    PERLIN_MIN_SPACING_PX,
    PERLIN_RIDGE_LEVEL,
    PERLIN_SCALE,
    TILE_BAND_TAPER,
)
from .frames import SQRT3_2, distance_to_tile

# Integer lattice maps on (a, b): a turn by 60 degrees, and the tile corners.
_TURN60 = np.array([[0, -1], [1, 1]], dtype=np.int64)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_KIND_CORNER, _KIND_STRIP, _KIND_TILE = 1, 2, 3


@dataclass(frozen=True)
class PerlinStyle:
    """How Perlin-type noise becomes colour.

    Attributes
    ----------
    frequency : int
        Lattice subdivisions per tile edge at the first octave (at least 4, so the three
        corners' configurations never touch).
    octaves : int
        Octaves, each at twice the frequency of the last.
    gain : float
        Amplitude ratio between successive octaves.
    mode : str
        ``fbm`` (the fractal sum), ``turbulence`` (its absolute value: ridges), ``marble``
        (veins: a sine of the sum) or ``lava`` (bright ridges in a dark crust).
    ramp : Ramp
        Colour of the final value in [0, 1].
    contrast : float
        Scale of the noise before the ramp.
    veins : float
        Marble: sine periods per unit of noise.
    """

    frequency: int
    octaves: int
    ramp: object
    gain: float = 0.5
    mode: str = "fbm"
    contrast: float = 1.0
    veins: float = 2.0

    def __post_init__(self):
        if self.mode not in ("fbm", "turbulence", "marble", "lava"):
            raise ParameterError(
                f"parameter 'mode' - value '{self.mode}' is not one of fbm, turbulence, "
                "marble, lava"
            )


class PerlinTexture:
    """Perlin-type noise tiles for one condition set.

    Parameters
    ----------
    conditions : ConditionSet
    style : PerlinStyle
    band : (float, float)
        Band half-width in tile units (gutter plus filter reach), and near the corners.
    seed : int
    tile_size : int
        Tile edge in pixels: octaves whose lattice would be finer than
        ``PERLIN_MIN_SPACING_PX`` are dropped (they would only alias).
    """

    def __init__(self, conditions, style: PerlinStyle, band, seed: int, tile_size: int):
        self.conditions = conditions
        self.style = style
        self.band = tuple(band)
        self.seed = np.uint64(seed & 0xFFFFFFFFFFFFFFFF)
        fine = [o for o in range(style.octaves)
                if tile_size / (style.frequency * 2**o) >= PERLIN_MIN_SPACING_PX]
        self.octaves = max(len(fine), 1)
        for o in range(self.octaves):
            _check_octave(style.frequency * 2**o, self.band[0])

    def shader(self, signature, rng):
        """A function mapping tile-space points (k, 2) to colours (k, 3) for one new tile."""
        sig = self.conditions.check_signature(signature)
        tile_key = int(rng.integers(0, 2**62))
        tables = [node_table(self.conditions, sig, self.style.frequency * 2**o, self.band,
                             self.seed + np.uint64(o), tile_key)
                  for o in range(self.octaves)]
        st = self.style

        def shade(points):
            octs = np.stack([lattice_noise(t, points) for t in tables])  # (o, k)
            amp = st.gain ** np.arange(len(tables))[:, None]
            n = st.contrast * (amp * octs).sum(axis=0) / amp.sum()
            # Every mode is a function of the fractal sum: per-octave absolute values would
            # crease along each octave's lattice-aligned zeros.
            if st.mode == "fbm":
                v = 0.5 + 0.5 * n
            elif st.mode == "marble":
                v = 0.5 + 0.5 * np.sin(2 * np.pi * st.veins * (n - PERLIN_RIDGE_LEVEL))
            else:  # a smoothed absolute value: ridges along a level set of the sum (not zero:
                # the noise vanishes at every corner)
                d = n - PERLIN_RIDGE_LEVEL
                v = np.sqrt(d**2 + PERLIN_ABS_SOFTNESS**2) - PERLIN_ABS_SOFTNESS
                v = 1.0 - v if st.mode == "lava" else v
            return st.ramp(v)

        return shade


@dataclass(frozen=True)
class NodeTable:
    """The planes of one tile's lattice nodes at one octave.

    Attributes
    ----------
    m : int
        Subdivisions per tile edge.
    origin : (2,) int64
        Lattice coordinates ``(a, b)`` of entry ``[0, 0]``.
    grad : (A, B, 2) float64
        Gradient at each node, in tile space, per lattice spacing (0 where the node cannot
        reach the rendered region).
    zone : (A, B) int64
        0 tile interior, 1-3 strip of edge 0-2, 4-6 corner 0-2, -1 unused (for tests).
    """

    m: int
    origin: np.ndarray
    grad: np.ndarray
    zone: np.ndarray


def node_table(conditions, signature, m: int, band, seed, tile_key: int) -> NodeTable:
    """Classify and hash every lattice node that can reach a tile or its gutter.

    Parameters
    ----------
    conditions : ConditionSet
    signature : (3,) int64
    m : int
        Subdivisions per tile edge.
    band : (float, float)
        Band half-width along the middle of each edge, and within ``TILE_BAND_TAPER`` of its
        ends (tile units).
    seed : numpy.uint64
        Per texture and octave.
    tile_key : int
        Identifies the tile's own (interior) nodes.

    Returns
    -------
    NodeTable
    """
    radius = PERLIN_KERNEL * SQRT3_2 / m
    reach = band[0] + radius
    pad = int(np.ceil(2 * reach * m)) + 1
    a, b = np.meshgrid(np.arange(-pad, m + pad + 1), np.arange(-pad, m + pad + 1), indexing="ij")
    ab = np.stack([a.ravel(), b.ravel()], axis=1).astype(np.int64)
    xy = lattice_xy(ab, m)
    zone = np.full(len(ab), -1, dtype=np.int64)
    zone[distance_to_tile(xy) < reach] = 0
    corners_ab = np.array([[0, 0], [m, 0], [0, m]], dtype=np.int64)
    corners_xy = lattice_xy(corners_ab, m)
    for i in range(3):
        near = _reaches_band(xy, corners_xy[i], corners_xy[(i + 1) % 3] - corners_xy[i],
                             band, radius)
        zone[near & (zone == 0)] = 1 + i
    for c in range(3):
        rays = sum(_reaches_band(xy, corners_xy[c], np.array([np.cos(k * np.pi / 3),
                                                              np.sin(k * np.pi / 3)]),
                                 band, radius).astype(np.int64) for k in range(6))
        hit = rays >= 2
        if np.any(hit & (zone >= 4)):
            raise ParameterError(
                f"parameter 'frequency' - {m} subdivisions per edge is too coarse for a band of "
                f"{band[0]:.3f}: the corners' configurations overlap; use a higher frequency"
            )
        zone[hit & (zone >= 0)] = 4 + c

    grad = np.zeros((len(ab), 2))
    for z in range(7):
        sel = zone == z
        if not sel.any():
            continue
        if z == 0:
            keys = np.column_stack([np.full(sel.sum(), tile_key), ab[sel]])
            grad[sel] = _gradients(seed, _KIND_TILE, keys)
        elif z <= 3:
            grad[sel] = _strip_gradients(conditions, signature[z - 1], z - 1,
                                                  ab[sel], m, seed)
        else:
            mat = conditions.start_material[signature[z - 4]]
            grad[sel] = _corner_gradients(mat, ab[sel] - corners_ab[z - 4], seed)
    shape = (m + 2 * pad + 1, m + 2 * pad + 1)
    return NodeTable(m, np.array([-pad, -pad], dtype=np.int64), grad.reshape(*shape, 2),
                     zone.reshape(shape))


def lattice_noise(table: NodeTable, points) -> np.ndarray:
    """One octave of the noise at tile-space points (standard deviation about 1).

    Parameters
    ----------
    table : NodeTable
    points : (k, 2) float

    Returns
    -------
    (k,) float64
    """
    q = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
    return njit(_noise_kernel)(q, table.m, table.origin[0], table.origin[1], table.grad,
                               PERLIN_KERNEL, PERLIN_SCALE)


def lattice_xy(ab, m: int) -> np.ndarray:
    """(k, 2) float64 tile-space positions of lattice nodes (k, 2) int at ``m`` per edge."""
    ab = np.asarray(ab, dtype=np.float64)
    return np.column_stack([(ab[:, 0] + 0.5 * ab[:, 1]) / m, SQRT3_2 * ab[:, 1] / m])


def _noise_kernel(q, m, a0, b0, grad, kernel, scale):
    h = 1.0 / m
    r2 = (kernel * 0.8660254037844386 * h) ** 2  # R: a fraction of the small triangle's height
    na, nb = grad.shape[0], grad.shape[1]
    out = np.zeros(q.shape[0])
    for k in range(q.shape[0]):
        fb = q[k, 1] / (0.8660254037844386 * h)
        fa = q[k, 0] / h - 0.5 * fb
        i = int(np.floor(fa))
        j = int(np.floor(fb))
        up = (fa - i) + (fb - j) < 1.0
        num = 0.0
        for c in range(3):
            if up:
                ci = i + (1 if c == 1 else 0)
                cj = j + (1 if c == 2 else 0)
            else:
                ci = i + (0 if c == 2 else 1)
                cj = j + (0 if c == 0 else 1)
            x = (ci + 0.5 * cj) * h
            y = 0.8660254037844386 * cj * h
            dx = q[k, 0] - x
            dy = q[k, 1] - y
            d2 = dx * dx + dy * dy
            if d2 >= r2:
                continue
            w = (1.0 - d2 / r2) ** 4
            ia = ci - a0
            ib = cj - b0
            if ia < 0 or ib < 0 or ia >= na or ib >= nb:
                continue
            num += w * (grad[ia, ib, 0] * dx + grad[ia, ib, 1] * dy) / h
        out[k] = num * scale
    return out


# -- node classification -----------------------------------------------------------------------


def _check_octave(m: int, band: float) -> None:
    """Refuse an octave whose corner configurations would meet (see :func:`node_table`)."""
    reach = band + PERLIN_KERNEL * SQRT3_2 / m
    # The nodes nearest the middle of an edge must belong to neither corner: the corner zone
    # reaches about reach / sin(60 degrees) along the edge from each end.
    if 2 * reach / SQRT3_2 + 1.0 / m >= 1.0:
        raise ParameterError(
            f"parameter 'frequency' - {m} subdivisions per edge is too coarse for a band of "
            f"{band:.3f} tile edges (the corners' configurations would meet); raise the "
            "frequency, the tile size, or lower the gutter"
        )


def _reaches_band(p, start, direction, band, radius: float) -> np.ndarray:
    """(k,) bool: which points (k, 2) lie within ``radius`` of the band of the unit segment
    ``start -> start + direction``: ``band[0]`` wide along its middle, ``band[1]`` within
    ``TILE_BAND_TAPER`` of either end."""
    rel = p - start
    along = rel @ direction
    off = np.abs(rel[:, 0] * direction[1] - rel[:, 1] * direction[0])

    def to_segment(lo, hi):
        t = np.clip(along, lo, hi)
        return np.hypot(along - t, off)

    narrow = to_segment(0.0, 1.0) < band[1] + radius
    wide = to_segment(TILE_BAND_TAPER, 1.0 - TILE_BAND_TAPER) < band[0] + radius
    return narrow | wide


def _strip_gradients(conditions, label, edge, ab, m, seed):
    """Gradients of strip nodes: keyed by edge type and strip-frame lattice coordinates."""
    corner = np.array([[0, 0], [m, 0], [0, m]], dtype=np.int64)[edge]
    # Tile edge i is the strip frame turned by 120 * i degrees about corner i.
    inv = np.linalg.matrix_power(_TURN60, (6 - 2 * edge) % 6)
    local = (ab - corner) @ inv.T
    sign = 1.0
    if conditions.flipped[label]:
        local = np.column_stack([m - local[:, 0], -local[:, 1]])
        sign = -1.0
    etype = int(conditions.label_type[label])
    if conditions.edge_types[etype].symmetric:
        # Invariant under the 180-degree turn: key both nodes of a pair by the smaller, with
        # the gradient turned for the other (the midpoint node gets a zero gradient).
        partner = np.column_stack([m - local[:, 0], -local[:, 1]])
        swap = (partner[:, 0] < local[:, 0]) | (
            (partner[:, 0] == local[:, 0]) & (partner[:, 1] < local[:, 1]))
        key = np.where(swap[:, None], partner, local)
        grad = _gradients(seed, _KIND_STRIP, np.column_stack([np.full(len(ab), etype), key]))
        grad = np.where(swap[:, None], -grad, grad)
        grad[(partner == local).all(axis=1)] = 0.0
    else:
        grad = _gradients(seed, _KIND_STRIP, np.column_stack([np.full(len(ab), etype), local]))
    return sign * grad @ _turn_matrix(2 * edge).T


def _corner_gradients(material, offset, seed):
    """Gradients of corner nodes: keyed by material and the offset turned into one sector."""
    off = offset.copy()
    steps = np.zeros(len(off), dtype=np.int64)
    inv = np.linalg.matrix_power(_TURN60, 5)  # a turn by -60 degrees
    for _ in range(6):
        # Sector: a > 0, b >= 0 (between the 0- and 60-degree rays, the first included).
        out = ~((off[:, 0] > 0) & (off[:, 1] >= 0)) & (off != 0).any(axis=1)
        off[out] = off[out] @ inv.T
        steps[out] += 1
    keys = np.column_stack([np.full(len(off), material), off])
    grad = _gradients(seed, _KIND_CORNER, keys)
    grad[(offset == 0).all(axis=1)] = 0.0  # the corner itself: zero gradient
    out = np.zeros_like(grad)
    for k in range(6):
        sel = steps % 6 == k
        out[sel] = grad[sel] @ _turn_matrix(k).T
    return out


def _turn_matrix(k: int) -> np.ndarray:
    """(2, 2) float64 turn by ``k`` times 60 degrees."""
    c, s = np.cos(k * np.pi / 3), np.sin(k * np.pi / 3)
    return np.array([[c, -s], [s, c]])


def _gradients(seed, kind: int, keys) -> np.ndarray:
    """(k, 2) float64 gradient (random direction, length up to 1) per integer key row."""
    h = _hash(seed, kind, keys)
    angle = 2 * np.pi * _unit(_mix(h ^ np.uint64(2)))
    length = np.sqrt(_unit(_mix(h ^ np.uint64(3))))
    return length[:, None] * np.column_stack([np.cos(angle), np.sin(angle)])


def _hash(seed, kind: int, keys) -> np.ndarray:
    """(k,) uint64 hash of each row of integer ``keys`` (k, c) under ``seed`` and ``kind``."""
    keys = np.asarray(keys, dtype=np.int64)
    with np.errstate(over="ignore"):
        start = np.uint64(seed) ^ (np.uint64(kind) * _GOLDEN)
    h = np.full(len(keys), start, dtype=np.uint64)
    for j in range(keys.shape[1]):
        h = _mix(h ^ (keys[:, j].astype(np.uint64) + _GOLDEN))
    return h


def _mix(x) -> np.ndarray:
    """splitmix64's finaliser."""
    with np.errstate(over="ignore"):
        x = np.asarray(x, dtype=np.uint64)
        x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        return x ^ (x >> np.uint64(31))


def _unit(x) -> np.ndarray:
    """uint64 to float64 in [0, 1)."""
    return (np.asarray(x, dtype=np.uint64) >> np.uint64(11)).astype(np.float64) / float(2**53)
