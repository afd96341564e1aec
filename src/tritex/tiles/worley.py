"""Worley (cellular) fields on triangular tiles that meet their boundary conditions exactly
(paper section 4.2).

Feature points come from one blue-noise process in three kinds of region. A **corner
configuration** per material: a point on the corner and Poisson-disk points on a 60-degree
wedge with their five turned copies (one sample of a disk, so it glues at any valence and each
tile's wedge is a typical piece of it), the most typical of several draws. A **strip** per edge
type, in its own frame (shared/DESIGN.md section 2): blue noise straddling the edge, turned 180
degrees on a ``Ē`` side (a symmetric type's strip is invariant under that turn), also the most
typical of several draws. Each tile's **interior**: blue noise over the rest of the triangle,
thrown among the shared points.

The field at a point depends only on its ``order`` nearest points, so a point ``p`` of an
edge's band (within ``band`` of the edge, gutters included) shows the same value in every tile
on that edge as long as no point outside the band's *shared* set (the strip and the two corner
configurations) comes closer to ``p`` than the ``order``-th nearest shared point. Instead of a
worst-case influence radius (which would need huge corner regions), this is enforced exactly
on the points drawn: strip points are removed while they intrude on the band of any edge that
may meet them at a corner (every label, either side, until nothing changes), and interior
candidates that would intrude on their tile's three bands are refused before the throw. The
band is checked on a grid of samples with a margin covering the gaps between them.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .._numba import njit
from .atlas import apron_px
from .frames import (
    CORNERS,
    TILE_AREA,
    band_samples,
    distance_to_tile,
    rotation,
    segment_transform,
    strip_transform,
)
from .homogeneity import CORNER_ZONE, GREY, local_stats, tile_set_departure
from .options import TileOptions, WorleyOptions
from .points import Features, dart_throw, images, keep_out, kth_distance

# A band point depends on points up to about this many r away (its second-nearest point in
# blue noise): the corner disk covers every point within this of both edges at a corner.
CORNER_REACH = 1.2
# Corner configurations drawn per material; the one whose corner statistics are most typical
# is kept.
CORNER_CANDIDATES = 32
# Strips keep this many r from the strips they may meet at a corner.
NEIGHBOUR_SPACING = 1.0
# Typicality: a square window (tile units) around the corner, starting this far out; the zone
# the homogeneity figure calls the corner (largest barycentric coordinate over 0.9); how many
# plain blue-noise fills give the reference figures; the window's margin around a strip.
CORNER_WINDOW = 0.5
CORNER_PAD = 0.2
CORNER_REFERENCE = 4
EDGE_ZONE = 0.05 * np.sqrt(3.0) / 2.0  # the edge zone: within 0.05 tile heights of the edge
STRIP_PAD = 0.2
STRIP_CANDIDATES = 8  # strips drawn per edge type; the most typical is kept
# Tile sets of at most SCORED_TILES tiles: layouts built on the RANKED_LAYOUTS most typical
# corner configurations are rendered whole as the atlas is, and the most homogeneous kept.
RANKED_LAYOUTS = 4
RANKED_INTERIORS = 2  # interiors drawn for those tiles per layout
RANKED_LARGE = 2  # layouts ranked for a larger tile set
SCORED_TILES = 4


@dataclass(frozen=True)
class WorleyLayout:
    """The shared feature points of one Worley tile set.

    Attributes
    ----------
    corners : tuple of Features
        Per material, the configuration around a corner, relative to it: the corner point,
        then blue noise over a disk, invariant under turns by 60 degrees.
    strips : tuple of Features
        Per edge type, its strip in the strip frame.
    r_min : float
        Poisson-disk distance between feature points, in tile units.
    order : int
        How many nearest points the field uses (1 or 2).
    band : float
        Half-width of each edge's band, in tile units.
    corner_band : float
        Narrower half-width of the band within ``taper`` of the corners: only there may the
        gutter differ from the neighbour's pixels, beyond this distance.
    taper : float
        :attr:`BandOptions.taper <tritex.tiles.options.BandOptions>`.
    options : WorleyOptions
        The knobs the layout was drawn with (its interiors are thrown with them too).
    """

    corners: tuple
    strips: tuple
    r_min: float
    order: int
    band: float
    corner_band: float
    taper: float
    options: WorleyOptions

    def band_points(self) -> tuple:
        """Samples of the band in the strip frame (k, 2) and the margin covering their gaps."""
        spacing = self.options.band_sample_rel * self.r_min
        pts = band_samples(self.band, spacing, self.corner_band, self.taper)
        return pts, np.sqrt(2.0) * spacing

    @property
    def spacing(self) -> float:
        """Typical distance between neighbouring cells, in tile units."""
        return self.r_min * 1.2


def worley_layout(conditions, *, density: float, order: int, band: float,
                  corner_band: float, taper: float, options: WorleyOptions, seed,
                  typicality=None, corners=None):
    """Corner configurations and strips for every material and edge type of ``conditions``.

    Parameters
    ----------
    conditions : ConditionSet
    density : float
        Target number of cells per tile.
    order : int
        1 (the field uses the nearest point) or 2 (also the second nearest).
    band : float
        Half-width in tile units of the region along each edge that must match exactly (the
        gutter plus the reach of bilinear filtering).
    corner_band : float
        Half-width of the band near corners (bilinear reach only): the corner configuration,
        which must repeat itself every 60 degrees, only has to cover this narrower band, so it
        stays small.
    taper : float
        Distance (tile units) from each corner within which the band is ``corner_band`` wide.
    options : WorleyOptions
    seed : int or sequence of int
    typicality : Typicality, optional
        Scores corner configurations and strips: the most typical of ``CORNER_CANDIDATES``
        (``STRIP_CANDIDATES``) draws is kept. Without it, the first draw.
    corners : tuple of Features, optional
        Per material, the corner configuration to use instead of drawing one.

    Returns
    -------
    WorleyLayout
    """
    rng = np.random.default_rng(seed)
    r_min = feature_spacing(density, options.packing)
    if corners is None:
        corners = tuple(ranked_corners(rng, r_min, corner_band, options, typicality)[0]
                        for _ in conditions.materials)
    strips, partners = [], []
    for k, t in enumerate(conditions.edge_types):
        # Keep blue-noise spacing with every strip this one may meet at a corner: the strips
        # drawn before it as seeds, and its own points, laid on the neighbouring edges, as
        # copies inserted with each accepted point.
        seeds = [corners[t.ends[0]].xy, corners[t.ends[1]].xy + [1.0, 0.0]]
        n_fixed = sum(len(x) for x in seeds)
        copies = [[[-1.0, 0.0, 1.0], [0.0, -1.0, 0.0]]] if t.symmetric else []
        for label, m in _corner_neighbours(conditions, k):
            if conditions.label_type[label] == k:
                copies.append(m)
            elif conditions.label_type[label] < k:
                seeds.append(images(strips[conditions.label_type[label]].xy, [m])[0])
        draws = [_strip(rng, r_min, band, np.vstack(seeds), n_fixed, copies, t.symmetric,
                        options)
                 for _ in range(1 if typicality is None else STRIP_CANDIDATES)]
        ends = (corners[t.ends[0]], corners[t.ends[1]])
        best = 0 if typicality is None else int(np.argmin(
            [typicality.strip(d[0], ends, r_min, rng) for d in draws]))
        s, partner = draws[best]
        strips.append(s)
        partners.append(partner)
    layout = WorleyLayout(corners, tuple(strips), r_min, order, band, corner_band, taper,
                          options)
    return _settle_strips(layout, conditions, partners)


def tile_features(layout: WorleyLayout, conditions, signature, rng,
                  apron: float = 0.0) -> Features:
    """Every feature point of one tile, in tile space: corners, strips and a fresh interior.

    The interior is blue noise thrown among the shared points, from candidates that keep out
    of the reach of the tile's three bands, so that its spacing runs on across them; with an
    ``apron``, also beyond the tile, so that the field shown there has cells of the same size.

    Parameters
    ----------
    layout : WorleyLayout
    conditions : ConditionSet
    signature : (3,) int
        Labels of edges 0, 1, 2.
    rng : numpy.random.Generator
        Draws the interior.
    apron : float
        How far beyond the tile (tile units) the field is shown.

    Returns
    -------
    Features
    """
    sig = conditions.check_signature(signature)
    shared = [_band_shared(layout, conditions, i, sig[i]) for i in range(3)]
    placed = Features.concat(
        [layout.corners[conditions.start_material[sig[i]]].transformed(np.eye(2), CORNERS[i])
         for i in range(3)]
        + [_placed_strip(layout, conditions, i, sig[i]) for i in range(3)]
    )
    per_area = layout.options.candidates_per_area
    n_cand = int(per_area * TILE_AREA / layout.r_min**2)
    cand = _in_triangle(rng, n_cand)
    if apron > 0.0:  # a full neighbourhood for every point shown
        cand = np.vstack([cand, _around_triangle(rng, apron + layout.r_min, layout.r_min,
                                                 per_area)])
        cand = cand[rng.permutation(len(cand))]
    cand = cand[kth_distance(placed.xy, cand, 1) >= layout.r_min]  # would be refused anyway
    band0, margin = layout.band_points()
    intrude = np.zeros(len(cand), dtype=bool)
    for i in range(3):
        a, b = strip_transform(i, False)
        band = band0 @ a.T + b
        reach = kth_distance(shared[i].xy, band, layout.order)
        intrude |= keep_out(cand, band, reach, margin)
    cand = cand[~intrude]
    ok = dart_throw(cand, placed.xy, layout.r_min)
    return Features.concat([placed, Features(cand[ok], rng.random(int(ok.sum())))])


def worley_distances(features: Features, points, order: int):
    """Nearest and second-nearest feature distances, and the nearest feature's value.

    Parameters
    ----------
    features : Features
        At least ``order`` points.
    points : (k, 2) float
        Query points, same frame.
    order : int
        1 or 2 (with 1, the second distance is returned equal to the first).

    Returns
    -------
    f1, f2, value : (k,) float64
    """
    q = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
    xy = np.ascontiguousarray(features.xy, dtype=np.float64)
    val = np.ascontiguousarray(features.value, dtype=np.float64)
    return njit(_worley_kernel)(xy, val, q, _grid_cell(xy), int(order))


def _grid_cell(xy) -> float:
    span = np.ptp(xy, axis=0).max() if len(xy) else 1.0
    return float(max(span / np.sqrt(max(len(xy), 1)), 1e-6))


def _worley_kernel(xy, val, q, cell, order):
    # Bucket the points on a grid, then search square rings of cells outwards until the ring
    # is farther than the current order-th distance: exact, and fast for blue noise.
    n = xy.shape[0]
    x0 = xy[:, 0].min() - cell
    y0 = xy[:, 1].min() - cell
    nx = int((xy[:, 0].max() - x0) / cell) + 2
    ny = int((xy[:, 1].max() - y0) / cell) + 2
    cx = np.minimum(((xy[:, 0] - x0) / cell).astype(np.int64), nx - 1)
    cy = np.minimum(((xy[:, 1] - y0) / cell).astype(np.int64), ny - 1)
    key = cy * nx + cx
    order_idx = np.argsort(key)
    start = np.zeros(nx * ny + 1, dtype=np.int64)
    for i in range(n):
        start[key[i] + 1] += 1
    for i in range(nx * ny):
        start[i + 1] += start[i]
    m = q.shape[0]
    f1 = np.zeros(m)
    f2 = np.zeros(m)
    v1 = np.zeros(m)
    for k in range(m):
        px, py = q[k, 0], q[k, 1]
        ix = int(np.floor((px - x0) / cell))
        iy = int(np.floor((py - y0) / cell))
        d1 = np.inf
        d2 = np.inf
        best = -1
        ring = 0
        while True:
            for jy in range(iy - ring, iy + ring + 1):
                if jy < 0 or jy >= ny:
                    continue
                edge_row = jy == iy - ring or jy == iy + ring
                step = 1 if edge_row else 2 * ring
                jx = ix - ring
                while jx <= ix + ring:
                    if 0 <= jx < nx:
                        c = jy * nx + jx
                        for t in range(start[c], start[c + 1]):
                            p = order_idx[t]
                            d = (xy[p, 0] - px) ** 2 + (xy[p, 1] - py) ** 2
                            if d < d1:
                                d2 = d1
                                d1 = d
                                best = p
                            elif d < d2:
                                d2 = d
                    jx += step
            dist_out = ring * cell + min(
                px - (x0 + ix * cell), x0 + (ix + 1) * cell - px,
                py - (y0 + iy * cell), y0 + (iy + 1) * cell - py,
            )
            need = d1 if order == 1 else d2
            if need <= dist_out * dist_out and dist_out > 0:
                break
            if ring > nx + ny + abs(ix) + abs(iy):
                break
            ring += 1
        f1[k] = np.sqrt(d1)
        f2[k] = np.sqrt(d2) if order > 1 else np.sqrt(d1)
        v1[k] = val[best]
    return f1, f2, v1


# -- layout construction ----------------------------------------------------------------------


def feature_spacing(density: float, packing: float) -> float:
    """Poisson-disk distance between feature points (tile units) for ``density`` per tile
    (``packing``: :attr:`WorleyOptions.packing <tritex.tiles.options.WorleyOptions>`)."""
    return float(np.sqrt(packing * TILE_AREA / density))


def ranked_corners(rng, r_min: float, corner_band: float, options: WorleyOptions,
                   typicality=None) -> list:
    """Corner configurations (:func:`_corner`): one draw, or with a :class:`Typicality`
    ``CORNER_CANDIDATES`` draws from the most typical down."""
    radius = 2.0 * (corner_band + CORNER_REACH * r_min)
    per_area = options.candidates_per_area
    if typicality is None:
        return [_corner(rng, r_min, radius, per_area)]
    draws = [_corner(rng, r_min, radius, per_area) for _ in range(CORNER_CANDIDATES)]
    scores = [typicality.corner(c, r_min, rng) for c in draws]
    return [draws[i] for i in np.argsort(scores, kind="stable")]


def _corner(rng, r_min: float, radius: float, per_area: int) -> Features:
    """A point on the corner and blue noise on the 60-degree wedge within ``radius``, with its
    five turned copies.

    The wedge with its copies is one Poisson-disk sample of the disk (the copies are held to
    the full spacing), so at valence 6 the vertex shows the same process as anywhere else,
    and every tile's own wedge is a typical piece of it (``per_area`` candidates per
    ``r_min`` squared).
    """
    n_cand = int(per_area * np.pi * radius**2 / 6.0 / r_min**2)
    rho = radius * np.sqrt(rng.random(n_cand))
    phi = rng.random(n_cand) * np.pi / 3
    cand = np.stack([rho * np.cos(phi), rho * np.sin(phi)], axis=1)
    turns = [np.hstack([rotation(k * np.pi / 3), np.zeros((2, 1))]) for k in range(1, 6)]
    ok = dart_throw(cand, np.zeros((1, 2)), r_min, turns)
    wedge = cand[ok]
    xy = np.vstack([[[0.0, 0.0]], wedge] + [wedge @ rotation(k * np.pi / 3).T
                                            for k in range(1, 6)])
    value = np.concatenate([rng.random(1), np.tile(rng.random(len(wedge)), 6)])
    return Features(xy, value)


def _strip(rng, r_min, band, seeds, n_fixed, copies, symmetric, options: WorleyOptions):
    """Blue noise over ``0 <= x <= 1``, ``|y| <= reach``, clear of ``seeds`` (the first
    ``n_fixed`` held to the full spacing) and of its own
    ``copies`` ((c, 2, 3) affine maps; the first is the 180-degree turn when ``symmetric``).

    Near each end, the strip keeps to within 30 degrees of its edge: beyond is the strip of the
    edge 60 degrees away, so neighbouring strips never overlap.

    Returns the strip and, per point, the index of its turned copy (itself when not symmetric).
    """
    reach = band + options.strip_reach * r_min
    n_cand = int(options.candidates_per_area * 2.0 * reach / r_min**2)
    cand = np.stack([rng.random(n_cand), rng.uniform(-reach, reach, n_cand)], axis=1)
    cand = cand[np.abs(cand[:, 1]) < np.tan(np.pi / 6) * np.minimum(cand[:, 0], 1 - cand[:, 0])]
    spacing = NEIGHBOUR_SPACING * r_min
    seed_r = np.full(len(seeds), spacing)
    seed_r[:n_fixed] = r_min  # the corner configurations are always there
    ok = dart_throw(cand, seeds, r_min, copies, seed_radius=seed_r, copy_radius=spacing)
    xy = cand[ok]
    value = rng.random(len(xy))
    idx = np.arange(len(xy))
    if not symmetric:
        return Features(xy, value), idx
    partner = np.concatenate([idx + len(xy), idx])
    return (Features(np.vstack([xy, images(xy, copies[:1])[0]]), np.concatenate([value, value])),
            partner)


def _corner_neighbours(conditions, k: int):
    """Every label that may lie on an edge meeting edge type ``k`` at one of its corners.

    Yields ``(label, map)``: the (2, 3) affine map laying that label's strip, in the frame of
    type ``k``'s strip, on the unit segment leaving the corner at 60 degrees on either side.
    """
    ends = conditions.edge_types[k].ends
    for origin, base, m in (((0.0, 0.0), 0.0, ends[0]), ((1.0, 0.0), np.pi, ends[1])):
        for turn in (np.pi / 3, -np.pi / 3):
            a, b = segment_transform(origin, rotation(base + turn) @ [1.0, 0.0])
            for label in np.flatnonzero(conditions.start_material == m):
                if conditions.flipped[label]:  # (x, y) -> (1 - x, -y) first
                    a_l, b_l = -a, a @ [1.0, 0.0] + b
                else:
                    a_l, b_l = a, b
                yield int(label), np.hstack([a_l, b_l[:, None]])


def _placed_strip(layout, conditions, edge: int, label: int) -> Features:
    a, b = strip_transform(edge, bool(conditions.flipped[label]))
    return layout.strips[conditions.label_type[label]].transformed(a, b)


def _band_shared(layout, conditions, edge: int, label: int) -> Features:
    """The points a band of tile edge ``edge`` with ``label`` depends on, in tile space."""
    ends = [conditions.start_material[label], conditions.end_material[label]]
    corners = [layout.corners[m].transformed(np.eye(2), CORNERS[(edge + j) % 3])
               for j, m in enumerate(ends)]
    return Features.concat(corners + [_placed_strip(layout, conditions, edge, label)])


def _settle_strips(layout: WorleyLayout, conditions, partners) -> WorleyLayout:
    """Remove strip points that intrude on the band of an edge meeting theirs at a corner,
    for every label that edge may carry, until none does."""
    band0, margin = layout.band_points()
    strips = list(layout.strips)
    for _ in range(64):
        removed = 0
        for k in range(len(strips)):
            hit = np.zeros(len(strips[k]), dtype=bool)
            for label, m in _corner_neighbours(conditions, k):
                shared = _segment_shared(layout, strips, conditions, label, m)
                band = images(band0, [m])[0]  # the stadium is symmetric: no flip needed
                reach = kth_distance(shared.xy, band, layout.order)
                hit |= keep_out(strips[k].xy, band, reach, margin)
            hit |= hit[partners[k]]
            if hit.any():
                keep = ~hit
                remap = np.cumsum(keep) - 1
                partners[k] = remap[partners[k][keep]]
                strips[k] = strips[k].subset(keep)
                removed += int(hit.sum())
        if not removed:
            break
    return dataclasses.replace(layout, strips=tuple(strips))


def _segment_shared(layout, strips, conditions, label, m) -> Features:
    """Shared points of the band of ``label`` laid by the (2, 3) map ``m``: its strip and the
    corner configurations at both ends of the segment."""
    ends = images(np.array([[0.0, 0.0], [1.0, 0.0]]), [m])[0]
    if conditions.flipped[label]:
        ends = ends[::-1]
    corners = [layout.corners[conditions.start_material[label]].transformed(np.eye(2), ends[0]),
               layout.corners[conditions.end_material[label]].transformed(np.eye(2), ends[1])]
    strip = strips[conditions.label_type[label]]
    return Features.concat(corners + [Features(images(strip.xy, [m])[0], strip.value)])


def _around_triangle(rng, reach: float, r_min: float, per_area: int) -> np.ndarray:
    """(k, 2) float64 uniform random points outside the tile within ``reach`` of it, at
    ``per_area`` per ``r_min`` squared."""
    lo, hi = CORNERS.min(axis=0) - reach, CORNERS.max(axis=0) + reach
    n = int(per_area * np.prod(hi - lo) / r_min**2)
    p = rng.uniform(lo, hi, (n, 2))
    d = distance_to_tile(p)
    return p[(d > 0.0) & (d <= reach)]


def _in_triangle(rng, n: int) -> np.ndarray:
    """(n, 2) float64 uniform random points in the tile."""
    u = rng.random((n, 2))
    flip = u.sum(axis=1) > 1.0
    u[flip] = 1.0 - u[flip]
    return u[:, :1] * (CORNERS[1] - CORNERS[0]) + u[:, 1:] * (CORNERS[2] - CORNERS[0])


@dataclass(frozen=True)
class WorleyStyle:
    """How a Worley field becomes colour.

    With ``s`` the cell spacing, ``F1, F2`` the nearest and second-nearest distances and ``v``
    the nearest point's random value: a cell's colour is ``ramp(v)`` darkened towards its rim
    by ``dome * q / (1/2 + q)`` with ``q = (F1 / s)^2``, and ``edge_colour`` fills where
    ``F2 - F1`` is below ``edge_width * s`` (the Voronoi borders), with a soft fade over
    ``edge_soft * s``.

    Attributes
    ----------
    density : float
        Cells per tile.
    ramp : Ramp
        Colour of a cell by its random value.
    edge_colour : tuple of float
        RGB of cell borders.
    edge_width, edge_soft : float
        Border half-width and fade, in cell spacings (both 0: no borders; the field then only
        needs the nearest point, and cells meet with a jump of colour).
    dome : float
        Darkening from a cell's centre to its rim, 0 to 1.
    """

    density: float
    ramp: object
    edge_colour: tuple = (0.0, 0.0, 0.0)
    edge_width: float = 0.1
    edge_soft: float = 0.15
    dome: float = 0.3

    @property
    def order(self) -> int:
        """Nearest points the field needs: 2 with borders, 1 without."""
        return 2 if self.edge_width > 0 or self.edge_soft > 0 else 1


class WorleyTexture:
    """A Worley tile texture for one condition set: its layout, and a shader per tile.

    Layouts are built on each of the most typical corner configurations and ranked by the
    homogeneity figure of a small tile set rendered into an atlas (:func:`tile_set_departure`):
    the whole set when it has at most ``SCORED_TILES`` tiles, else that many tiles carrying
    every label. The ranked tiles keep their interiors (the first tile of each signature).

    Parameters
    ----------
    conditions : ConditionSet
    style : WorleyStyle
    band : (float, float)
        Band half-width in tile units (gutter plus filter reach), and near the corners.
    seed : int
    tile_size : int
        Tile edge in pixels: borders never fade over less than ``worley.min_soft_px`` (they
        would alias, differently in differently turned tiles).
    options : TileOptions
        Reads ``worley`` and ``band``.
    """

    def __init__(self, conditions, style: WorleyStyle, band, seed: int, tile_size: int,
                 options: TileOptions):
        self.conditions = conditions
        self.style = style
        worley = options.worley
        self.min_soft = worley.min_soft_px / tile_size
        typicality = Typicality(self._shade, tile_size, worley.candidates_per_area)
        r_min = feature_spacing(style.density, worley.packing)
        rng = np.random.default_rng(seed)
        ranked = [ranked_corners(rng, r_min, band[1], worley, typicality)
                  for _ in conditions.materials]
        sigs = conditions.signatures()
        # A set of few tiles is all there is to the figure: rank whole layouts on it; a larger
        # set on a few of its tiles that carry every label.
        few = len(sigs) <= SCORED_TILES
        choices, draws = (RANKED_LAYOUTS, RANKED_INTERIORS) if few else (RANKED_LARGE, 1)
        sigs = sigs if few else _covering_signatures(conditions, SCORED_TILES)
        extra = options.band.extra_px
        gutter = max(round(band[0] * tile_size - extra), 0)
        # The atlas shows each tile's field this far out, and its prefilter reads a bit beyond.
        self.apron = (apron_px(tile_size, gutter) + extra) / tile_size
        best = None
        for j in range(choices):
            corners = tuple(r[min(j, len(r) - 1)] for r in ranked)
            layout = worley_layout(conditions, density=style.density, order=style.order,
                                   band=band[0], corner_band=band[1],
                                   taper=options.band.taper, options=worley, seed=[seed, j],
                                   typicality=typicality, corners=corners)
            for _ in range(draws):
                tiles = [tile_features(layout, conditions, s, rng, self.apron) for s in sigs]
                score = tile_set_departure(
                    [lambda p, f=f, s=layout.spacing: self._shade(f, p, s) for f in tiles],
                    tile_size, gutter)
                if best is None or score < best[0]:
                    best = (score, layout, dict(zip(map(_key, sigs), tiles, strict=True)))
        self.layout, self.kept = best[1], best[2]

    def shader(self, signature, rng):
        """A function mapping tile-space points (k, 2) to colours (k, 3) for one new tile: the
        first of a ranked signature keeps the interior it was ranked with."""
        feats = self.kept.pop(_key(signature), None)
        if feats is None:
            feats = tile_features(self.layout, self.conditions, signature, rng, self.apron)
        return lambda points: self._shade(feats, points, self.layout.spacing)

    def _shade(self, feats, points, s):
        st = self.style
        # The ramp per feature, looked up by the nearest one's index: the same colours, cheaper.
        index = Features(feats.xy, np.arange(len(feats), dtype=np.float64))
        f1, f2, nearest = worley_distances(index, points, st.order)
        q = (f1 / s) ** 2  # the rim darkening saturates smoothly (a clamp would crease)
        colour = st.ramp(feats.value)[nearest.astype(np.int64)]
        colour *= (1.0 - st.dome * q / (0.5 + q))[:, None]
        if st.order == 1:
            return colour
        # F2 - F1 grows about twice as fast as the distance across a border.
        soft = max(st.edge_soft * s, 2.0 * self.min_soft)
        t = _smoothstep(st.edge_width * s, st.edge_width * s + soft, f2 - f1)
        return np.asarray(st.edge_colour) + (colour - np.asarray(st.edge_colour)) * t[:, None]


class Typicality:
    """How far a shared piece of the texture looks from the texture itself: the largest
    relative departure of grey mean, local contrast and edge density (at 1/32 of the tile)
    next to a corner or along an edge from their means over plain blue noise, as
    ``shared/tools/check_homogeneity.py`` measures a tile set.

    Parameters
    ----------
    shade : callable
        ``shade(features, points, spacing)`` -> (k, 3) colours.
    tile_size : int
        Pixels per tile edge: the scale the figures are taken at.
    per_area : int
        Dart-throwing candidates per ``r_min`` squared of the blue noise around the pieces.
    """

    def __init__(self, shade, tile_size: int, per_area: int):
        self.shade = shade
        self.tile_size = tile_size
        self.per_area = per_area
        self.sigma = tile_size / 32.0
        self.ref = None
        # Square window around a corner at (0, 0); the corner zone (largest barycentric
        # coordinate over 0.9) in it, and the part away from the window's sides.
        self.c_grid = self._grid(-CORNER_PAD, CORNER_WINDOW - CORNER_PAD,
                                 -CORNER_PAD, CORNER_WINDOW - CORNER_PAD)
        p = self.c_grid.reshape(-1, 2)
        self.c_zone = ((p[:, 0] + p[:, 1] / np.sqrt(3.0) < CORNER_ZONE) & (p[:, 1] >= 0.0)
                       & (p[:, 0] - p[:, 1] / np.sqrt(3.0) >= 0.0))
        centre = CORNER_WINDOW / 2 - CORNER_PAD
        self.c_inner = np.all(np.abs(p - centre) < CORNER_WINDOW / 2 - 3.0 / 32.0, axis=1)
        # Window around a strip's edge (0, 0)-(1, 0); the zone the figure calls the edge, on
        # both sides (the two tiles of the edge).
        self.e_grid = self._grid(-STRIP_PAD, 1.0 + STRIP_PAD, -STRIP_PAD, STRIP_PAD)
        p = self.e_grid.reshape(-1, 2)
        y = np.abs(p[:, 1])
        self.e_zone = (y < EDGE_ZONE) & (p[:, 0] > y / np.sqrt(3.0)) & (
            p[:, 0] < 1.0 - y / np.sqrt(3.0))

    def _grid(self, x0, x1, y0, y1):
        xs = np.arange(x0, x1, 1.0 / self.tile_size) + 0.5 / self.tile_size
        ys = np.arange(y0, y1, 1.0 / self.tile_size) + 0.5 / self.tile_size
        return np.stack(np.meshgrid(xs, ys, indexing="xy"), axis=-1)

    def _means(self, grid, zone, seeds, r_min, rng):
        """Mean figures over ``zone`` of ``seeds`` surrounded by fresh blue noise."""
        pts = grid.reshape(-1, 2)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        n = int(self.per_area * np.prod(hi - lo) / r_min**2)
        cand = rng.uniform(lo, hi, (n, 2))
        ok = dart_throw(cand, seeds.xy, r_min)
        feats = Features.concat([seeds, Features(cand[ok], rng.random(int(ok.sum())))])
        grey = self.shade(feats, pts, r_min * 1.2) @ GREY
        maps = local_stats(grey.reshape(grid.shape[:2]), self.sigma)
        return np.array([m.ravel()[zone].mean() for m in maps])

    def _departure(self, grid, zone, seeds, r_min, rng) -> float:
        if self.ref is None:  # the texture's own figures, far from anything shared
            self.ref = np.mean([self._means(self.c_grid, self.c_inner, Features.empty(),
                                            r_min, rng) for _ in range(CORNER_REFERENCE)],
                               axis=0)
        here = self._means(grid, zone, seeds, r_min, rng)
        return float(np.max(np.abs(here / self.ref - 1.0)))

    def corner(self, corner: Features, r_min: float, rng) -> float:
        """Departure next to a corner configuration (relative to the corner)."""
        return self._departure(self.c_grid, self.c_zone, corner, r_min, rng)

    def strip(self, strip: Features, ends, r_min: float, rng) -> float:
        """Departure along a strip (strip frame) between corner configurations ``ends``."""
        seeds = Features.concat([strip, ends[0], ends[1].transformed(np.eye(2), [1.0, 0.0])])
        return self._departure(self.e_grid, self.e_zone, seeds, r_min, rng)


def _covering_signatures(conditions, count: int) -> np.ndarray:
    """Up to ``count`` signatures (c, 3) int, greedily covering every label (then in order)."""
    sigs = conditions.signatures()
    chosen, seen = [], set()
    for _ in range(min(count, len(sigs))):
        gain = [len(set(s.tolist()) - seen) if i not in chosen else -1
                for i, s in enumerate(sigs)]
        i = int(np.argmax(gain))
        chosen.append(i)
        seen |= set(sigs[i].tolist())
    return sigs[sorted(chosen)]


def _key(signature) -> tuple:
    return tuple(int(x) for x in signature)


def _smoothstep(a: float, b: float, x) -> np.ndarray:
    t = np.clip((x - a) / max(b - a, 1e-12), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)
