"""Worley (cellular) fields on triangular tiles that meet their boundary conditions exactly
(paper section 4.2).

Feature points come in three kinds. A **corner configuration** per material: a point on the
corner and six *anchors*, one on each of the six edges that may leave a vertex, all at the same
distance from it: invariant under turns by 60 degrees, so it glues at any valence, and as
small as a configuration can be while it fixes the nearest and second-nearest points around
the corner. Anchor positions are shared, but an anchor's value (a cell's shade) comes from the
strip of the edge it lies on, so the cells around a vertex do not repeat each other. A
**strip** per edge type, in its own frame (shared/DESIGN.md section 2): blue noise straddling
the edge, turned 180 degrees on a ``Ē`` side (a symmetric type's strip is invariant under that
turn). Each tile's **interior**: blue noise over the rest of the triangle.

The field at a point depends only on its ``order`` nearest points, so a point ``p`` of an
edge's band (within ``band`` of the edge, gutters included) shows the same value in every tile
on that edge as long as no point outside the band's *shared* set (the strip and the two corner
configurations) comes closer to ``p`` than the ``order``-th nearest shared point. Instead of a
worst-case influence radius (which would need huge corner regions), this is enforced exactly
on the points drawn: strip points are removed while they intrude on the band of any edge that
may meet them at a corner (every label, either side, until nothing changes), and interior
points that intrude on their tile's three bands are dropped. The band is checked on a grid of
samples with a margin covering the gaps between them.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .._numba import njit
from ..tolerances import (
    TILE_BAND_SAMPLE_REL,
    TILE_BAND_TAPER,
    WORLEY_ANCHOR_DISTANCE,
    WORLEY_BISECTOR,
    WORLEY_CANDIDATES_PER_AREA,
    WORLEY_MIN_SOFT_PX,
    WORLEY_NEIGHBOUR_SPACING,
    WORLEY_PACKING,
    WORLEY_STRIP_REACH,
)
from .frames import (
    CORNERS,
    TILE_AREA,
    band_samples,
    rotation,
    segment_transform,
    strip_transform,
)
from .points import Features, dart_throw, images, keep_out, kth_distance


@dataclass(frozen=True)
class WorleyLayout:
    """The shared feature points of one Worley tile set.

    Attributes
    ----------
    corners : tuple of Features
        Per material, the configuration around a corner, relative to it: the corner point,
        then the anchors on the rays at 0, 60, ..., 300 degrees.
    strips : tuple of Features
        Per edge type, its strip in the strip frame.
    anchor_values : (types, 2) float64
        Per edge type, the value of the anchors at its start and end.
    r_min : float
        Poisson-disk distance between feature points, in tile units.
    order : int
        How many nearest points the field uses (1 or 2).
    band : float
        Half-width of each edge's band, in tile units.
    corner_band : float
        Narrower half-width of the band within ``TILE_BAND_TAPER`` of the corners: only
        there may the gutter differ from the neighbour's pixels, beyond this distance.
    """

    corners: tuple
    strips: tuple
    anchor_values: np.ndarray
    r_min: float
    order: int
    band: float
    corner_band: float

    def band_points(self) -> tuple:
        """Samples of the band in the strip frame (k, 2) and the margin covering their gaps."""
        spacing = TILE_BAND_SAMPLE_REL * self.r_min
        pts = band_samples(self.band, spacing, self.corner_band, TILE_BAND_TAPER)
        return pts, np.sqrt(2.0) * spacing

    @property
    def spacing(self) -> float:
        """Typical distance between neighbouring cells, in tile units."""
        return self.r_min * 1.2


def worley_layout(conditions, *, density: float, order: int, band: float,
                  corner_band: float, seed: int):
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
    seed : int

    Returns
    -------
    WorleyLayout
    """
    rng = np.random.default_rng(seed)
    r_min = float(np.sqrt(WORLEY_PACKING * TILE_AREA / density))
    corners = tuple(_corner(rng, r_min) for _ in conditions.materials)
    anchor_values = rng.random((len(conditions.edge_types), 2))
    for k, t in enumerate(conditions.edge_types):
        if t.symmetric:  # its anchors are each other's turned copies
            anchor_values[k, 1] = anchor_values[k, 0]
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
        seeds = np.vstack(seeds)
        # Neighbours that may or may not be there are held to a looser spacing.
        seed_r = np.full(len(seeds), WORLEY_NEIGHBOUR_SPACING * r_min)
        seed_r[:n_fixed] = r_min
        s, partner = _strip(rng, r_min, band, seeds, seed_r, copies, t.symmetric)
        strips.append(s)
        partners.append(partner)
    layout = WorleyLayout(corners, tuple(strips), anchor_values, r_min, order, band,
                          corner_band)
    return _settle_strips(layout, conditions, partners)


def tile_features(layout: WorleyLayout, conditions, signature, rng) -> Features:
    """Every feature point of one tile, in tile space: corners, strips and a fresh interior.

    Parameters
    ----------
    layout : WorleyLayout
    conditions : ConditionSet
    signature : (3,) int
        Labels of edges 0, 1, 2.
    rng : numpy.random.Generator
        Draws the interior.

    Returns
    -------
    Features
    """
    sig = conditions.check_signature(signature)
    shared = [_band_shared(layout, conditions, i, sig[i]) for i in range(3)]
    placed = Features.concat(
        [_placed_corner(layout, conditions, sig, i) for i in range(3)]
        + [_placed_strip(layout, conditions, i, sig[i]) for i in range(3)]
    )
    n_cand = int(WORLEY_CANDIDATES_PER_AREA * TILE_AREA / layout.r_min**2)
    cand = _in_triangle(rng, n_cand)
    ok = dart_throw(cand, placed.xy, layout.r_min)
    interior = Features(cand[ok], rng.random(int(ok.sum())))
    band0, margin = layout.band_points()
    intrude = np.zeros(len(interior), dtype=bool)
    for i in range(3):
        a, b = strip_transform(i, False)
        band = band0 @ a.T + b
        reach = kth_distance(shared[i].xy, band, layout.order)
        intrude |= keep_out(interior.xy, band, reach, margin)
    return Features.concat([placed, interior.subset(~intrude)])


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


def _corner(rng, r_min: float) -> Features:
    """The corner point and six anchors at one distance on the rays every 60 degrees.

    The anchors tie at the corner, so every tile there agrees on the second-nearest distance
    whichever strips meet; they keep every band near the corner determined by these seven
    points and its own strip.
    """
    radius = r_min * rng.uniform(*WORLEY_ANCHOR_DISTANCE)
    angles = np.arange(6) * np.pi / 3
    ring = radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    fill = WORLEY_BISECTOR * radius * np.stack([np.cos(angles + np.pi / 6),
                                                 np.sin(angles + np.pi / 6)], axis=1)
    return Features(np.vstack([[0.0, 0.0], ring, fill]), np.repeat(rng.random(3), [1, 6, 6]))


def _placed_corner(layout, conditions, sig, corner: int) -> Features:
    """Corner ``corner``'s configuration in tile space, its two anchors on the tile's own
    edges taking their values from those edges' strips."""
    c = layout.corners[conditions.start_material[sig[corner]]]
    value = c.value.copy()
    out_label, in_label = sig[corner], sig[(corner + 2) % 3]
    # Edge `corner` leaves along the ray at 120 * corner degrees: anchor 1 + 2 * corner; it
    # starts there unless the strip is turned. The previous edge arrives along the next ray.
    value[1 + 2 * corner] = layout.anchor_values[conditions.label_type[out_label],
                                                 int(conditions.flipped[out_label])]
    value[2 + 2 * corner] = layout.anchor_values[conditions.label_type[in_label],
                                                 1 - int(conditions.flipped[in_label])]
    return Features(c.xy + CORNERS[corner], value)


def _strip(rng, r_min, band, seeds, seed_r, copies, symmetric):
    """Blue noise over ``0 <= x <= 1``, ``|y| <= reach``, clear of ``seeds`` and of its own
    ``copies`` ((c, 2, 3) affine maps; the first is the 180-degree turn when ``symmetric``).

    Returns the strip and, per point, the index of its turned copy (itself when not symmetric).
    """
    reach = band + WORLEY_STRIP_REACH * r_min
    n_cand = int(WORLEY_CANDIDATES_PER_AREA * 2.0 * reach / r_min**2)
    cand = np.stack([rng.random(n_cand), rng.uniform(-reach, reach, n_cand)], axis=1)
    copy_r = WORLEY_NEIGHBOUR_SPACING * r_min
    if symmetric:  # the turned copy is always there: hold it to the full spacing
        ok = dart_throw(cand, seeds, r_min, copies[:1], seed_radius=seed_r)
        ok[ok] = dart_throw(cand[ok], seeds, r_min, copies, seed_radius=seed_r,
                            copy_radius=copy_r)
    else:
        ok = dart_throw(cand, seeds, r_min, copies, seed_radius=seed_r, copy_radius=copy_r)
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

    Parameters
    ----------
    conditions : ConditionSet
    style : WorleyStyle
    band : (float, float)
        Band half-width in tile units (gutter plus filter reach), and near the corners.
    seed : int
    tile_size : int
        Tile edge in pixels: borders never fade over less than ``WORLEY_MIN_SOFT_PX`` (they
        would alias, differently in differently turned tiles).
    """

    def __init__(self, conditions, style: WorleyStyle, band, seed: int, tile_size: int):
        self.conditions = conditions
        self.style = style
        self.min_soft = WORLEY_MIN_SOFT_PX / tile_size
        self.layout = worley_layout(conditions, density=style.density, order=style.order,
                                    band=band[0], corner_band=band[1], seed=seed)

    def shader(self, signature, rng):
        """A function mapping tile-space points (k, 2) to colours (k, 3) for one new tile."""
        feats = tile_features(self.layout, self.conditions, signature, rng)
        st, s = self.style, self.layout.spacing

        def shade(points):
            f1, f2, value = worley_distances(feats, points, st.order)
            q = (f1 / s) ** 2  # the rim darkening saturates smoothly (a clamp would crease)
            colour = st.ramp(value) * (1.0 - st.dome * q / (0.5 + q))[:, None]
            if st.order == 1:
                return colour
            # F2 - F1 grows about twice as fast as the distance across a border.
            soft = max(st.edge_soft * s, 2.0 * self.min_soft)
            t = _smoothstep(st.edge_width * s, st.edge_width * s + soft, f2 - f1)
            return np.asarray(st.edge_colour) + (colour - np.asarray(st.edge_colour)) * t[:, None]

        return shade


def _smoothstep(a: float, b: float, x) -> np.ndarray:
    t = np.clip((x - a) / max(b - a, 1e-12), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)
