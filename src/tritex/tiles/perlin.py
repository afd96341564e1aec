"""Perlin-type gradient noise on the triangular lattice (the lattice of simplex noise), meeting
boundary conditions exactly (paper section 4.3).

Octave ``o`` has about ``m = frequency * 2**o`` lattice spacings per tile edge, on a lattice
turned against the tile: the first edge is the lattice vector ``(a, b)`` (coprime, both
positive, see :func:`lattice_vector`), so the corners are nodes but no edge runs along a
lattice row. Nodes still map to nodes under every turn by 60 degrees about a corner and every
180-degree turn about an edge midpoint, so strips and corners are laid by exact integer maps.
Each node holds a plane (the paper's "elevation and normal"): a value and a gradient. The
noise at ``p`` sums the planes of the nodes within ``R`` (a fraction of the small triangle's
height, so at most its three corners) with weights ``(1 - d²/R²)⁴``.

A node within ``band + R`` of an edge can change that edge's band, so its plane comes from the
edge's strip (hashed from the strip's edge type, its draw and the node's coordinates in the
strip frame, the gradient turned with the strip). A node within ``band + R`` of two of the six
lines through a corner comes from the corner's configuration (hashed from the corner's
material, its draw and the node's offset turned into one 60-degree sector, the gradient turned
back): invariant under turns by 60 degrees, with a zero gradient and a random value on the
corner node itself. Every other node is the tile's own and has value 0. Each material's corner
draw and each edge type's strip draw is picked typical among candidates (:func:`pick_draw`).
All random values come from a counter-based hash, as in the paper: nothing is stored, the same
key always gives the same plane.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .._numba import njit
from ..errors import ParameterError
from .frames import SQRT3_2, distance_to_tile
from .homogeneity import CORNER_ZONE, EDGE_HEIGHTS, GREY, INTERIOR_ZONE, local_stats
from .options import PerlinOptions, PrefilterOptions, TileOptions

# Integer lattice maps on (a, b): a turn by 60 degrees, and the tile corners.
_TURN60 = np.array([[0, -1], [1, 1]], dtype=np.int64)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_KIND_CORNER, _KIND_STRIP, _KIND_TILE = 1, 2, 3
# Octave lattices are turned against the tile edges by an angle in this range (degrees), away
# from 0 and 60 where lattice rows would run along an edge; successive octaves step through it
# by this fraction per doubling (the golden ratio's: no two octaves alike).
PERLIN_TURN_RANGE = (12.0, 48.0)
PERLIN_TURN_STEP = 0.618034
# Choosing the edge vector trades the spacing's departure (relative) against the angle's
# (degrees) at these scales: coarse octaves have few coprime vectors to choose from.
PERLIN_SPACING_SLACK = 0.1
PERLIN_TURN_SLACK_DEG = 10.0
# Nodes this much (tile units) beyond the kernel's reach of a band count as reaching it: with
# turned lattices node distances come arbitrarily close to the reach, and samples stray a hair.
_REACH_MARGIN = 0.005
# Draws scored per material's corners and per edge type's strips: each is one draw shared by
# every vertex or edge, so it is chosen typical (see pick_draw), not left to chance.
PERLIN_DRAW_CANDIDATES = 16
# Corner node value, in one octave's deviations: a bump with zero gradient (all a 60-degree
# turn allows) where every octave's noise would otherwise vanish flat.
PERLIN_CORNER_VALUE = 1.5
# check_homogeneity's scale of local statistics (tile edges), what a draw is judged by; the
# probe tiles scored per candidate, and the unconstrained ones giving the spread to keep.
PERLIN_PROBE_SIGMA = 1.0 / 32.0
PERLIN_PROBE_TILES = 8
PERLIN_PROBE_FREE_TILES = 6
# check_homogeneity's smoothing before its gradients (pixels); probes sample every this many
# pixels (statistics at 8 pixels change little, the cost falls with its square).
PERLIN_PROBE_SMOOTH_PX = 0.8
PERLIN_PROBE_STEP_PX = 4.0


@dataclass(frozen=True)
class LatticeKnobs:
    """What the lattice classification and the noise read of the options.

    Attributes
    ----------
    kernel, scale : float
        :class:`~tritex.tiles.options.PerlinOptions` ``kernel`` and ``scale``.
    taper : float
        :attr:`BandOptions.taper <tritex.tiles.options.BandOptions>`: the band is ``band[1]``
        wide within it of each corner.
    """

    kernel: float
    scale: float
    taper: float

    @classmethod
    def of(cls, options: TileOptions) -> LatticeKnobs:
        return cls(options.perlin.kernel, options.perlin.scale, options.band.taper)


def probe_prefilter_px(prefilter: PrefilterOptions) -> float:
    """The atlas's 7-tap prefilter as a Gaussian of the same variance (pixels)."""
    return float(np.sqrt((1.0 - prefilter.centre) / 2.0) * prefilter.radius_px)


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
        ``perlin.min_spacing_px`` are dropped (they would only alias).
    reach : float or None
        How far from the tile (tile units) the field is shaded: the atlas's apron and its
        filter (None: ``band[0]``); beyond the band it is the tile's own.
    options : TileOptions
        Reads ``perlin``, ``band.taper`` and ``prefilter`` (which the probes imitate).
    """

    def __init__(self, conditions, style: PerlinStyle, band, seed: int, tile_size: int,
                 reach: float | None, options: TileOptions):
        self.conditions = conditions
        self.style = style
        self.band = tuple(band)
        self.reach = self.band[0] if reach is None else max(float(reach), self.band[0])
        self.seed = np.uint64(seed & 0xFFFFFFFFFFFFFFFF)
        self.tile_size = int(tile_size)
        self.options = options.perlin
        self.knobs = LatticeKnobs.of(options)
        self.prefilter_px = probe_prefilter_px(options.prefilter)
        fine = [o for o in range(style.octaves)
                if tile_size / (style.frequency * 2**o) >= self.options.min_spacing_px]
        self.octaves = max(len(fine), 1)
        for o in range(self.octaves):
            _check_octave(_edge_length(lattice_vector(style.frequency * 2**o)), self.band[0],
                          self.knobs.kernel)
        # The draw of each material's corners and each edge type's strips (-1: not yet
        # picked, see pick_draw).
        self.picks = (np.full(len(conditions.materials), -1, dtype=np.int64),
                      np.full(len(conditions.edge_types), -1, dtype=np.int64))
        self.spread = None  # grey spread of unconstrained probe tiles (see pick_draw)

    def tables(self, signature, tile_key: int) -> list:
        """One :class:`NodeTable` per octave for a tile, its strips' and corners' draws
        picked (strips first: the corners are then picked among picked strips)."""
        cs = self.conditions
        for kind, items in ((1, cs.label_type[signature]), (0, cs.start_material[signature])):
            for item in sorted(set(items.tolist())):
                if self.picks[kind][item] < 0:
                    self.picks[kind][item] = pick_draw(self, kind, item)
        return [node_table(cs, signature, self.style.frequency * 2**o, self.band,
                           self.seed + np.uint64(o), tile_key, self.knobs, self.reach,
                           self.picks)
                for o in range(self.octaves)]

    def shader(self, signature, rng):
        """A function mapping tile-space points (k, 2) to colours (k, 3) for one new tile."""
        sig = self.conditions.check_signature(signature)
        tables = self.tables(sig, int(rng.integers(0, 2**62)))
        return lambda points: colour(self.style, tables, points, self.options)


def colour(style: PerlinStyle, tables, points, options: PerlinOptions) -> np.ndarray:
    """(k, 3) float64 colours of the octaves ``tables`` (list of NodeTable) at (k, 2) points
    (``options``: the ridge modes' level and softness)."""
    octs = np.stack([lattice_noise(t, points) for t in tables])  # (o, k)
    amp = style.gain ** np.arange(len(tables))[:, None]
    n = style.contrast * (amp * octs).sum(axis=0) / amp.sum()
    # Every mode is a function of the fractal sum: per-octave absolute values would crease
    # along each octave's lattice-aligned zeros.
    if style.mode == "fbm":
        v = 0.5 + 0.5 * n
    elif style.mode == "marble":
        v = 0.5 + 0.5 * np.sin(2 * np.pi * style.veins * (n - options.ridge_level))
    else:  # a smoothed absolute value: ridges along a level set of the sum
        d = n - options.ridge_level
        v = np.sqrt(d**2 + options.abs_softness**2) - options.abs_softness
        v = 1.0 - v if style.mode == "lava" else v
    return style.ramp(v)


def pick_draw(texture: PerlinTexture, kind: int, item: int) -> int:
    """The draw (0 to ``PERLIN_DRAW_CANDIDATES - 1``) of material ``item``'s corners
    (``kind`` 0) or edge type ``item``'s strips (``kind`` 1): every vertex of a material shows
    the same corner content and every edge of a type the same strip, so each must be a typical
    sample. Each candidate is scored on ``PERLIN_PROBE_TILES`` probe tiles (the set's first
    signatures holding the item, fixed keys): grey mean, local contrast and edge density of
    their corner regions (largest barycentric coordinate over 0.9) and edge bands (smallest
    under 0.05) against their interiors, as check_homogeneity measures them (not against
    the stationary field's: the interiors feel the coarse octaves' constrained nodes too),
    and their grey spread against that of ``PERLIN_PROBE_FREE_TILES`` tiles with no
    constrained node (else faint draws would win); the smallest largest departure wins.
    Undecided draws count as 0."""
    cs = texture.conditions
    sigs = cs.signatures()
    holds = cs.start_material[sigs] if kind == 0 else cs.label_type[sigs]
    sigs = sigs[(holds == item).any(axis=1)][:PERLIN_PROBE_TILES]
    picks = tuple(np.maximum(p, 0) for p in texture.picks)
    if texture.spread is None:
        free = [_probe_stats(texture, cs.signatures()[0], picks, key, free=True)
                for key in range(PERLIN_PROBE_FREE_TILES)]
        texture.spread = float(np.mean([f[1] for f in free]))
    best, choice = np.inf, 0
    for cand in range(PERLIN_DRAW_CANDIDATES):
        picks[kind][item] = cand
        probes = [_probe_stats(texture, sig, picks, key) for key, sig in enumerate(sigs)]
        stats = np.mean([p[0] for p in probes], axis=0)
        ratios = stats[:2] / stats[2]
        spread = np.mean([p[1] for p in probes]) / texture.spread
        score = max(np.abs(ratios - 1.0).max(), abs(spread - 1.0))
        if score < best:
            best, choice = score, cand
    return choice


def _probe_stats(texture, sig, picks, key: int, free: bool = False):
    """Statistics of a probe tile with signature ``sig`` (3,), draws ``picks`` (see
    :func:`node_table`) and tile key ``key`` (with ``free``, every node the tile's own).

    Returns
    -------
    stats : (4, 3) float64
        Grey mean, local contrast and edge density (check_homogeneity's, at the texture's
        tile size, on a grid of ``PERLIN_PROBE_STEP_PX`` pixels) over the corner regions, the
        edge band, the interior and the whole tile.
    spread : float
        Standard deviation of grey over the tile.
    """
    from scipy import ndimage

    size = texture.tile_size / PERLIN_PROBE_STEP_PX
    tables = [node_table(texture.conditions, sig, texture.style.frequency * 2**o,
                         texture.band, texture.seed + np.uint64(o), key, texture.knobs,
                         texture.reach, picks)
              for o in range(texture.octaves)]
    if free:
        tables = [_freed(t, texture.seed + np.uint64(o), key) for o, t in enumerate(tables)]
    sigma = PERLIN_PROBE_SIGMA * size
    margin = int(np.ceil(3 * sigma))
    xs, ys = np.meshgrid((np.arange(-margin, int(size) + margin) + 0.5) / size,
                         (np.arange(-margin, int(SQRT3_2 * size) + margin) + 0.5) / size)
    pts = np.column_stack([xs.ravel(), ys.ravel()])
    rgb = colour(texture.style, tables, pts, texture.options)
    g = (np.clip(rgb, 0.0, 1.0) @ GREY * 255.0).reshape(xs.shape)
    g = ndimage.gaussian_filter(g, texture.prefilter_px / PERLIN_PROBE_STEP_PX)
    m, contrast, edges = local_stats(g, sigma, PERLIN_PROBE_SMOOTH_PX / PERLIN_PROBE_STEP_PX)
    bary = _barycentric(pts)
    inside = bary.min(axis=1) >= 0
    corner = inside & (bary.max(axis=1) > 1.0 - CORNER_ZONE)
    edge = inside & (bary.min(axis=1) < EDGE_HEIGHTS)
    interior = (bary.min(axis=1) > INTERIOR_ZONE[0]) & (bary.max(axis=1) < INTERIOR_ZONE[1])
    stats = np.array([[mp.ravel()[sel].mean() for mp in (m, contrast, edges)]
                      for sel in (corner, edge, interior, inside)])
    return stats, float(g.ravel()[inside].std())


def _freed(table: NodeTable, seed, key: int) -> NodeTable:
    """``table`` with every node's plane the tile's own (no strip or corner constraint)."""
    a, b = np.indices(table.zone.shape)
    ab = np.column_stack([a.ravel(), b.ravel()]) + table.origin
    grad = _gradients(seed, _KIND_TILE, np.column_stack([np.full(len(ab), key), ab]))
    return dataclasses.replace(table, value=np.zeros_like(table.value),
                               grad=grad.reshape(table.grad.shape))


def _barycentric(p) -> np.ndarray:
    """(k, 3) float64 barycentric coordinates of tile-space points (k, 2)."""
    b1 = p[:, 0] - p[:, 1] / np.sqrt(3.0)
    b2 = p[:, 1] / SQRT3_2
    return np.column_stack([1.0 - b1 - b2, b1, b2])


@dataclass(frozen=True)
class NodeTable:
    """The planes of one tile's lattice nodes at one octave.

    Attributes
    ----------
    m : float
        Lattice spacings per tile edge (the length of the edge vector in lattice units).
    knobs : LatticeKnobs
        The kernel radius and scale the noise is summed with.
    origin : (2,) int64
        Lattice coordinates ``(a, b)`` of entry ``[0, 0]``.
    value : (A, B) float64
        Value at each node (0 but at the corners: a bump with zero gradient, where every
        octave's gradient must vanish).
    grad : (A, B, 2) float64
        Gradient at each node, in the lattice frame, per lattice spacing (0 where the node
        cannot reach the rendered region).
    zone : (A, B) int64
        0 tile interior, 1-3 strip of edge 0-2, 4-6 corner 0-2, -1 unused (for tests).
    frame : (2, 2) float64
        Turn taking tile-space points to the lattice frame.
    corners : (3, 2) int64
        Lattice coordinates of the tile corners.
    """

    m: float
    knobs: LatticeKnobs
    origin: np.ndarray
    value: np.ndarray
    grad: np.ndarray
    zone: np.ndarray
    frame: np.ndarray
    corners: np.ndarray


@lru_cache(maxsize=128)
def lattice_vector(m: int) -> tuple:
    """Lattice coordinates ``(a, b)`` (coprime, both positive) of the first tile edge for about
    ``m`` subdivisions per edge: the lattice is turned against the tile edges, by an angle that
    differs from octave to octave, so that no edge runs along a lattice row and the nodes on
    an edge are its two corners alone (an edge then meets nodes no more than the interior)."""
    target = np.radians(PERLIN_TURN_RANGE[0] + (PERLIN_TURN_RANGE[1] - PERLIN_TURN_RANGE[0])
                        * ((PERLIN_TURN_STEP * np.log2(m)) % 1.0))
    best, choice = np.inf, (m, 0)
    for a in range(1, 2 * m + 1):
        for b in range(1, 2 * m + 1):
            if np.gcd(a, b) != 1:
                continue
            length = np.sqrt(a * a + a * b + b * b)
            angle = np.arctan2(SQRT3_2 * b, a + 0.5 * b)
            cost = (abs(np.log(length / m)) / PERLIN_SPACING_SLACK
                    + abs(angle - target) / np.radians(PERLIN_TURN_SLACK_DEG))
            if cost < best:
                best, choice = cost, (a, b)
    return choice


def node_table(conditions, signature, m: int, band, seed, tile_key: int, knobs: LatticeKnobs,
               reach: float | None = None, picks=None) -> NodeTable:
    """Classify and hash every lattice node that can reach a tile or its gutter.

    Parameters
    ----------
    conditions : ConditionSet
    signature : (3,) int64
    m : int
        About this many subdivisions per tile edge (see :func:`lattice_vector`).
    band : (float, float)
        Band half-width along the middle of each edge, and within ``knobs.taper`` of its
        ends (tile units).
    seed : numpy.uint64
        Per texture and octave.
    tile_key : int
        Identifies the tile's own (interior) nodes.
    knobs : LatticeKnobs
    reach : float, optional
        Distance from the tile (tile units) out to which the field is needed (default
        ``band[0]``).
    picks : ((materials,) int, (edge types,) int), optional
        The draw of each material's corners and each edge type's strips (see
        :func:`pick_draw`; default 0).

    Returns
    -------
    NodeTable
    """
    ev = lattice_vector(int(m))
    geometry = (ev, tuple(band), float(band[0] if reach is None else reach), knobs)
    ab, zone, shape, origin = _classify(*geometry)
    corners_ab = np.array([[0, 0], ev, (-ev[1], ev[0] + ev[1])], dtype=np.int64)
    grad = np.zeros((len(ab), 2))
    value = np.zeros(len(ab))
    for z in range(7):
        sel = zone == z
        if not sel.any():
            continue
        if z == 0:
            keys = np.column_stack([np.full(sel.sum(), tile_key), ab[sel]])
            grad[sel] = _gradients(seed, _KIND_TILE, keys)
        elif z <= 3:
            label = int(signature[z - 1])
            etype = int(conditions.label_type[label])
            item = (etype, bool(conditions.flipped[label]),
                    bool(conditions.edge_types[etype].symmetric))
            pick = 0 if picks is None else int(picks[1][etype])
            value[sel], grad[sel] = _zone_planes(*geometry, z, item, pick, seed)
        else:
            mat = int(conditions.start_material[signature[z - 4]])
            pick = 0 if picks is None else int(picks[0][mat])
            value[sel], grad[sel] = _zone_planes(*geometry, z, mat, pick, seed)
    return NodeTable(_edge_length(ev), knobs, origin, value.reshape(shape), grad.reshape(*shape, 2),
                     zone.reshape(shape), _frame(ev), corners_ab)


@lru_cache(maxsize=1024)
def _zone_planes(ev, band, reach, knobs, z: int, item, pick: int, seed):
    """Values (k,) and gradients (k, 2) of the nodes of strip zone ``z`` 1-3 (``item``: edge
    type, flipped, symmetric) or corner zone 4-6 (``item``: material), read-only: the same
    for every tile with that strip or corner (see :func:`_classify`)."""
    ab, zone, _, _ = _classify(ev, band, reach, knobs)
    corners_ab = np.array([[0, 0], ev, (-ev[1], ev[0] + ev[1])], dtype=np.int64)
    sel = zone == z
    if z <= 3:
        value = np.zeros(sel.sum())
        grad = _strip_gradients(*item, z - 1, ab[sel], corners_ab, seed, pick)
    else:
        value, grad = _corner_planes(item, pick, ab[sel] - corners_ab[z - 4], seed,
                                     knobs.scale)
    value.setflags(write=False)
    grad.setflags(write=False)
    return value, grad


@lru_cache(maxsize=128)
def _classify(ev: tuple, band: tuple, reach: float, knobs: LatticeKnobs):
    """Lattice nodes (k, 2) int64 round the tile with first edge ``ev`` and their zones (k,)
    (see :class:`NodeTable`), the table's shape and origin; read-only, shared by every tile."""
    m = _edge_length(ev)
    radius = knobs.kernel * SQRT3_2 / m + _REACH_MARGIN
    reach = max(reach, band[0]) + radius
    pad = int(np.ceil(2 * reach * m)) + 1
    corners_ab = np.array([[0, 0], ev, (-ev[1], ev[0] + ev[1])], dtype=np.int64)
    lo, hi = corners_ab.min(axis=0) - pad, corners_ab.max(axis=0) + pad
    a, b = np.meshgrid(np.arange(lo[0], hi[0] + 1), np.arange(lo[1], hi[1] + 1), indexing="ij")
    ab = np.stack([a.ravel(), b.ravel()], axis=1).astype(np.int64)
    xy = lattice_xy(ab, m) @ _frame(ev)
    zone = np.full(len(ab), -1, dtype=np.int64)
    zone[distance_to_tile(xy) < reach] = 0
    corners_xy = lattice_xy(corners_ab, m) @ _frame(ev)
    for i in range(3):
        near = _reaches_band(xy, corners_xy[i], corners_xy[(i + 1) % 3] - corners_xy[i],
                             band, radius, knobs.taper)
        zone[near & (zone == 0)] = 1 + i
    for c in range(3):
        rays = sum(_reaches_band(xy, corners_xy[c], np.array([np.cos(k * np.pi / 3),
                                                              np.sin(k * np.pi / 3)]),
                                 band, radius, knobs.taper).astype(np.int64)
                   for k in range(6))
        hit = rays >= 2
        if np.any(hit & (zone >= 4)):
            raise ParameterError(
                f"parameter 'frequency' - {m:.1f} spacings per edge is too coarse for a band "
                f"of {band[0]:.3f}: the corners' configurations overlap; use a higher frequency"
            )
        zone[hit & (zone >= 0)] = 4 + c
    ab.setflags(write=False)
    zone.setflags(write=False)
    return ab, zone, a.shape, lo.astype(np.int64)


def _edge_length(ev) -> float:
    """Lattice spacings along the edge vector ``ev`` (a, b)."""
    return float(np.sqrt(ev[0] ** 2 + ev[0] * ev[1] + ev[1] ** 2))


def _frame(ev) -> np.ndarray:
    """(2, 2) float64 turn taking tile space to the lattice frame of edge vector ``ev``."""
    t = np.arctan2(SQRT3_2 * ev[1], ev[0] + 0.5 * ev[1])
    return np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])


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
    return njit(_noise_kernel)(q, table.frame, table.m, table.origin[0], table.origin[1],
                               table.value, table.grad, table.knobs.kernel, table.knobs.scale)


def lattice_xy(ab, m: int) -> np.ndarray:
    """(k, 2) float64 tile-space positions of lattice nodes (k, 2) int at ``m`` per edge."""
    ab = np.asarray(ab, dtype=np.float64)
    return np.column_stack([(ab[:, 0] + 0.5 * ab[:, 1]) / m, SQRT3_2 * ab[:, 1] / m])


def _noise_kernel(q, frame, m, a0, b0, value, grad, kernel, scale):
    h = 1.0 / m
    r2 = (kernel * 0.8660254037844386 * h) ** 2  # R: a fraction of the small triangle's height
    na, nb = grad.shape[0], grad.shape[1]
    out = np.zeros(q.shape[0])
    for k in range(q.shape[0]):
        px = frame[0, 0] * q[k, 0] + frame[0, 1] * q[k, 1]  # in the lattice frame
        py = frame[1, 0] * q[k, 0] + frame[1, 1] * q[k, 1]
        fb = py / (0.8660254037844386 * h)
        fa = px / h - 0.5 * fb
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
            dx = px - x
            dy = py - y
            d2 = dx * dx + dy * dy
            if d2 >= r2:
                continue
            w = (1.0 - d2 / r2) ** 4
            ia = ci - a0
            ib = cj - b0
            if ia < 0 or ib < 0 or ia >= na or ib >= nb:
                continue
            num += w * (value[ia, ib] + (grad[ia, ib, 0] * dx + grad[ia, ib, 1] * dy) / h)
        out[k] = num * scale
    return out


# -- node classification -----------------------------------------------------------------------


def _check_octave(m: float, band: float, kernel: float) -> None:
    """Refuse an octave whose corner configurations would meet (see :func:`node_table`)."""
    reach = band + kernel * SQRT3_2 / m + _REACH_MARGIN
    # The nodes nearest the middle of an edge must belong to neither corner: the corner zone
    # reaches about reach / sin(60 degrees) along the edge from each end.
    if 2 * reach / SQRT3_2 + 1.0 / m >= 1.0:
        raise ParameterError(
            f"parameter 'frequency' - {m:.1f} spacings per edge is too coarse for a band of "
            f"{band:.3f} tile edges (the corners' configurations would meet); raise the "
            "frequency, the tile size, or lower the gutter"
        )


def _reaches_band(p, start, direction, band, radius: float, taper: float) -> np.ndarray:
    """(k,) bool: which points (k, 2) lie within ``radius`` of the band of the unit segment
    ``start -> start + direction``: ``band[0]`` wide along its middle, ``band[1]`` within
    ``taper`` of either end."""
    rel = p - start
    along = rel @ direction
    off = np.abs(rel[:, 0] * direction[1] - rel[:, 1] * direction[0])

    def to_segment(lo, hi):
        t = np.clip(along, lo, hi)
        return np.hypot(along - t, off)

    narrow = to_segment(0.0, 1.0) < band[1] + radius
    wide = to_segment(taper, 1.0 - taper) < band[0] + radius
    return narrow | wide


def _strip_gradients(etype: int, flipped: bool, symmetric: bool, edge: int, ab, corners_ab,
                     seed, pick: int):
    """Gradients of strip nodes: keyed by edge type, its draw and strip-frame lattice
    coordinates."""
    corner, ev = corners_ab[edge], corners_ab[1]
    # Tile edge i is the strip frame turned by 120 * i degrees about corner i.
    inv = np.linalg.matrix_power(_TURN60, (6 - 2 * edge) % 6)
    local = (ab - corner) @ inv.T
    sign = 1.0
    if flipped:
        local = ev - local
        sign = -1.0
    if symmetric:
        # Invariant under the 180-degree turn: key both nodes of a pair by the smaller, with
        # the gradient turned for the other (the midpoint node gets a zero gradient).
        partner = ev - local
        swap = (partner[:, 0] < local[:, 0]) | (
            (partner[:, 0] == local[:, 0]) & (partner[:, 1] < local[:, 1]))
        key = np.where(swap[:, None], partner, local)
        grad = _gradients(seed, _KIND_STRIP,
                          np.column_stack([np.full(len(ab), etype), np.full(len(ab), pick), key]))
        grad = np.where(swap[:, None], -grad, grad)
        grad[(partner == local).all(axis=1)] = 0.0
    else:
        grad = _gradients(seed, _KIND_STRIP, np.column_stack(
            [np.full(len(ab), etype), np.full(len(ab), pick), local]))
    return sign * grad @ _turn_matrix(2 * edge).T


def _corner_planes(material, pick: int, offset, seed, scale: float):
    """Values (k,) and gradients (k, 2) of corner nodes: keyed by material, its draw and the
    offset turned into one sector; the corner node itself has a zero gradient and a value
    uniform in ``[-1, 1] * PERLIN_CORNER_VALUE`` octave deviations (zero mean over draws; the
    noise is multiplied by ``scale``)."""
    off = offset.copy()
    steps = np.zeros(len(off), dtype=np.int64)
    inv = np.linalg.matrix_power(_TURN60, 5)  # a turn by -60 degrees
    for _ in range(6):
        # Sector: a > 0, b >= 0 (between the 0- and 60-degree rays, the first included).
        out = ~((off[:, 0] > 0) & (off[:, 1] >= 0)) & (off != 0).any(axis=1)
        off[out] = off[out] @ inv.T
        steps[out] += 1
    keys = np.column_stack([np.full(len(off), material), np.full(len(off), pick), off])
    grad = _gradients(seed, _KIND_CORNER, keys)
    centre = (offset == 0).all(axis=1)
    grad[centre] = 0.0
    value = np.zeros(len(off))
    value[centre] = (PERLIN_CORNER_VALUE / scale
                     * (2.0 * _unit(_mix(_hash(seed, _KIND_CORNER, keys[centre]) ^ np.uint64(5)))
                        - 1.0))
    out = np.zeros_like(grad)
    for k in range(6):
        sel = steps % 6 == k
        out[sel] = grad[sel] @ _turn_matrix(k).T
    return value, out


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
