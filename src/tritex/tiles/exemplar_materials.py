r"""Tile sets from one photo per material (issue 8: paper section 2.3 with section 4.1;
shared/DESIGN.md sections 2-3).

The condition set is :meth:`ConditionSet.with_materials`, and every tile is composed exactly
as a single-photo tile (:mod:`tritex.tiles.exemplar`: edge strips forced in their bands,
graph-cut interiors, corner cores), with sources drawn from the photo of the material they
stand for:

* **Edges.** An edge type between two nodes of material ``m`` takes its strip from photo
  ``m``, placed and (if symmetric) seamed as in a single-photo set. An edge type from material
  ``a`` to ``b`` joins a strip of photo ``a`` (its start) and a strip of photo ``b`` (its end)
  along a seam across the strip, ``x = g(y)`` within ``MaterialOptions.transition_window`` of
  the midpoint: the minimum-error cut (dynamic programming, as the symmetric seam) between the two.
  It is computed once per edge type, in the strip frame, so both tiles on the edge show the
  same strip::

          y ^         photo a   |   photo b
            |  corner a ________)________ corner b      the seam g crosses the band
            |                   (                       near x = 1/2, where a and b
            +---------------------------------> x       differ least

* **Corners.** Every source showing a corner of material ``m`` is pulled to photo ``m``'s
  corner colour there (strip ends by their bumps, all sources by the corner core), so each
  vertex glues at any valence whatever tiles meet there.
* **Interiors.** Each tile has a centre source from the photo of its majority corner material
  and one free source per material among its corners (a transition tile draws from both
  photos). Within ``MaterialOptions.corner_disk`` of a corner only sources from that corner's
  photo may show; elsewhere the graph cut puts the seams between the photos where they agree.

See docs/tiles.md ("Photo tiles with materials").
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from .atlas import apron_px, layout_atlas, render_atlas, tile_to_px
from .conditions import ConditionSet, EdgeType
from .exemplar import (
    PHOTO_END_BUMP,
    Cutter,
    Photo,
    Source,
    _scale,
    as_photo_image,
    corner_cost,
    corner_pull,
    interior_source,
    place_strips,
    prepare_photo,
    read_photo,
    seam_blend,
)
from .frames import CORNERS
from .limits import check_tile_params
from .options import MaterialOptions, PhotoOptions, TileOptions
from .tileset import TileSet


@dataclass(frozen=True)
class MaterialPhoto:
    """One material's photo, prepared for sampling, with its corner search.

    Attributes
    ----------
    photo : Photo
    cost : Typical
        Where the photo is typical (:func:`corner_cost`).
    corner : (c,) float64
        The material's corner colour.
    scale : float
        Photo pixels per tile pixel.
    """

    photo: Photo
    cost: np.ndarray
    corner: np.ndarray
    scale: float


@dataclass(frozen=True)
class PhotoSource:
    """A :class:`Source` on the photo of material ``material``."""

    source: Source
    material: int

    def laid(self, edge: int, flipped: bool) -> PhotoSource:
        """This strip laid on tile edge ``edge`` (turned 180 degrees for a ``Ē`` label)."""
        return replace(self, source=self.source.laid(edge, flipped))

    def colour(self, photos, points) -> np.ndarray:
        """(n, c) float64 colours at tile-space points (n, 2); ``photos`` per material."""
        return self.source.colour(photos[self.material].photo, points, PHOTO_END_BUMP)

    def materials(self, points) -> np.ndarray:
        """(n,) int64 material shown at tile-space points (n, 2)."""
        return np.full(len(points), self.material, dtype=np.int64)


@dataclass(frozen=True)
class JoinedStrip:
    """An edge strip from one material to another: ``parts[0]`` where ``x < g(y)`` in the
    strip frame, ``parts[1]`` beyond.

    Attributes
    ----------
    parts : tuple of PhotoSource
        The start material's strip and the end material's, laid alike.
    seam : (s, 2) float64
        The polyline ``(y, x = g(y))``, y increasing, in the strip frame; constant beyond it.
    feather : float
        Half-width (frame units) of the blend across the seam (:func:`seam_blend`).
    """

    parts: tuple
    seam: np.ndarray
    feather: float

    def laid(self, edge: int, flipped: bool) -> JoinedStrip:
        """This strip laid on tile edge ``edge`` (turned 180 degrees for a ``Ē`` label)."""
        return replace(self, parts=tuple(p.laid(edge, flipped) for p in self.parts))

    def beyond(self, points) -> np.ndarray:
        """(n,) float64 signed distance (frame units, along the edge) of tile-space points
        (n, 2) past the seam, towards the end material."""
        a, b = self.parts[0].source.frame
        q = (np.asarray(points, dtype=np.float64) - b) @ a  # A is orthonormal
        return q[:, 0] - np.interp(q[:, 1], self.seam[:, 0], self.seam[:, 1])

    def colour(self, photos, points) -> np.ndarray:
        """(n, c) float64 colours at tile-space points (n, 2); ``photos`` per material."""
        points = np.asarray(points, dtype=np.float64)
        end = seam_blend(self.beyond(points), self.feather)
        out = np.zeros((len(points), photos[0].corner.shape[0]))
        for part, w in zip(self.parts, (1.0 - end, end), strict=True):
            sel = w > 0
            if sel.any():
                out[sel] += w[sel, None] * part.colour(photos, points[sel])
        return out

    def materials(self, points) -> np.ndarray:
        """(n,) int64 material shown at tile-space points (n, 2) (the nearer side's)."""
        side = (self.beyond(points) >= 0).astype(np.int64)
        return np.array([p.material for p in self.parts], dtype=np.int64)[side]


@dataclass(frozen=True)
class MaterialResult:
    """A photo tile set with materials and what its figures need.

    Attributes
    ----------
    tileset : TileSet
    labels : (h, w) int64
        Per atlas pixel, the source it shows (0-2 edges, 3+ interiors; -1 outside).
    tile_index : (h, w) int64
        Per atlas pixel, its tile (-1 outside).
    material : (h, w) int64
        Per atlas pixel, the material whose photo it shows (-1 outside).
    photos : tuple of MaterialPhoto
        Per material.
    """

    tileset: TileSet
    labels: np.ndarray
    tile_index: np.ndarray
    material: np.ndarray
    photos: tuple


def tileset_from_images(photos, **kwargs) -> TileSet:
    """A complete tile set with node materials, one photo per material; see
    :func:`material_tiles` for the parameters.

    Examples
    --------
    >>> ts = tileset_from_images({"forest": "grass.png", "ground": "gravel.png"},
    ...                          conditions=1, seed=0)                    # doctest: +SKIP
    >>> len(ts)                                                           # doctest: +SKIP
    4
    """
    return material_tiles(photos, **kwargs).tileset


def material_tiles(photos, *, conditions: int = 1, variants: int = 1, tile_size: int = 256,
                   gutter: int | None = None, seed: int = 0,
                   options: TileOptions | None = None) -> MaterialResult:
    """Build every consistent signature's tiles from one photo per material (module docstring).

    Parameters
    ----------
    photos : dict of str to (str, Path or (h, w[, 3]) float array in [0, 1])
        Material name to its photo (at least ``limits.PHOTO_MIN_PX`` on each side), in material
        order. Grey photos are used as colour where another photo is colour.
    conditions : int
        Labels per single-material edge (:meth:`ConditionSet.with_materials`); 1 with two
        materials is the paper's forest-and-ground set of 4 tiles.
    variants : int
        Tiles per signature, 1 to ``limits.TILE_MAX_VARIANTS``.
    tile_size : int
        Tile edge in atlas pixels.
    gutter : int, optional
        Default 8, narrowed for small tiles.
    seed : int
    options : TileOptions, optional
        Reads ``band``, ``photo`` and ``materials`` (default ``TileOptions()``).

    Returns
    -------
    MaterialResult

    Raises
    ------
    ParameterError
        A parameter out of range, or ``photos`` not a mapping.
    TileSetError
        An unreadable or too small photo.
    """
    options = TileOptions() if options is None else options
    gutter = check_tile_params(tile_size, gutter, variants, seed, options.band)
    if not isinstance(photos, dict) or not photos:
        raise ParameterError(f"parameter 'photos' - value '{photos!r}' must map each material "
                             "name to its photo, e.g. {'forest': 'grass.png'}")
    cs = ConditionSet.with_materials(list(photos), conditions)
    margin = gutter + options.band.extra_px + 2.0  # tile px round the rhombus the sources cover
    mats, channels = _material_photos(photos, tile_size, margin, options.photo)
    strips = material_strips(mats, cs, tile_size, margin, seed, options)

    sigs = np.repeat(cs.signatures(), variants, axis=0)
    corner_mats = np.stack([cs.corner_materials(s) for s in sigs])
    outer = apron_px(tile_size, gutter)
    layout = layout_atlas(len(sigs), tile_size, outer)
    cut = Cutter(tile_size, gutter, options)
    tiles = [_material_tile(mats, cs, sig, corner_mats[k], strips, cut, margin,
                            np.random.default_rng([seed, 1, k]), options)
             for k, sig in enumerate(sigs)]

    labels = np.full(layout.shape, -1, dtype=np.int64)
    owner = np.full(layout.shape, -1, dtype=np.int64)
    shown = np.full(layout.shape, -1, dtype=np.int64)

    def shade(k, pts):
        sources, raster = tiles[k]
        lab = cut.lookup(raster, pts)
        out = np.zeros((len(pts), channels))
        mat = np.zeros(len(pts), dtype=np.int64)
        for lbl in np.unique(lab):
            sel = lab == lbl
            out[sel] = sources[lbl].colour(mats, pts[sel])
            mat[sel] = sources[lbl].materials(pts[sel])
        corner, _ = corner_field(pts, mats, corner_mats[k], options.materials.corner_disk)
        out = corner_pull(out, pts, corner, tile_size, options.photo)
        px = np.floor(tile_to_px(layout.corners_px[k], pts)).astype(np.int64)
        labels[px[:, 1], px[:, 0]] = lab
        owner[px[:, 1], px[:, 0]] = k
        shown[px[:, 1], px[:, 0]] = mat
        return np.repeat(out, 3 // channels, axis=1)

    atlas = render_atlas(layout, tile_size, outer, shade)
    ts = TileSet(cs, atlas, layout.corners_px, sigs, corner_mats, tile_size, gutter,
                 _generator(cs, mats, variants, seed))
    return MaterialResult(ts, labels, owner, shown, tuple(mats))


def _generator(cs: ConditionSet, mats, variants: int, seed: int) -> dict:
    """The tile set's ``generator`` record: the photos, their scales and corner colours."""
    return {
        "kind": "photo-materials",
        "photos": {n: m.photo.name for n, m in zip(cs.materials, mats, strict=True)},
        "scales": [round(float(m.scale), 6) for m in mats],
        "corner_colours": [np.round(m.corner, 6).tolist() for m in mats],
        "variants": variants,
        "seed": seed,
    }


def _material_photos(photos: dict, tile_size: int, margin: float,
                     options: PhotoOptions) -> tuple[list, int]:
    """Each material's prepared photo (:class:`MaterialPhoto`), all with the largest channel
    count among them, and that count."""
    images = [read_photo(p) if isinstance(p, (str, Path)) else as_photo_image(p, name)
              for name, p in photos.items()]
    channels = max(img.shape[2] for img in images)
    mats = []
    for name, img in zip(photos, images, strict=True):
        img = np.repeat(img, channels // img.shape[2], axis=2)
        scale = _scale(img, tile_size, margin)
        corner, cost = corner_cost(img, scale, tile_size, options)
        mats.append(MaterialPhoto(prepare_photo(img, scale, name, options), cost, corner, scale))
    return mats, channels


def _material_tile(mats, cs: ConditionSet, sig, corner_mats, strips, cut: Cutter,
                   margin: float, rng, options: TileOptions) -> tuple:
    """The sources of the tile with signature ``sig`` (3,) and corner materials ``corner_mats``
    (3,): its edges' strips, then an interior source of its main material and of each of its
    materials; and its label raster (:meth:`Cutter.compose`)."""
    edges = [strips[cs.label_type[s]].laid(i, bool(cs.flipped[s])) for i, s in enumerate(sig)]
    order = [int(np.bincount(corner_mats).argmax()), *np.unique(corner_mats)]
    interiors = [PhotoSource(interior_source(mats[m].photo, mats[m].cost, mats[m].corner,
                                             mats[m].scale, cut.t, margin, rng,
                                             options.photo), int(m))
                 for m in order]
    sources = edges + interiors
    corner, need = corner_field(cut.points, mats, corner_mats, options.materials.corner_disk)
    keep = np.stack([(need < 0) | (s.materials(cut.points) == need) for s in sources])
    colours = [s.colour(mats, cut.points) for s in sources]
    return sources, cut.compose(colours, corner, keep)


def material_strips(mats, cs: ConditionSet, tile_size: int, margin: float, seed: int,
                    options: TileOptions) -> list:
    """One strip per edge type of ``cs``, in its strip frame: a :class:`PhotoSource` between
    nodes of one material, a :class:`JoinedStrip` between two (``options``: ``photo`` places
    them, ``materials`` joins them).

    Each photo places the strips of every type touching its material in one search
    (:func:`place_strips`, so they avoid each other there).
    """
    placed = {}
    for m, mp in enumerate(mats):
        idx = [k for k, t in enumerate(cs.edge_types) if m in t.ends]
        if not idx:
            continue
        # A subsequence of cs's types keeps oriented types first: place_strips keeps its order.
        sub = ConditionSet([EdgeType(cs.edge_types[k].symmetric) for k in idx])
        rng = np.random.default_rng([seed, 0, m])
        found = place_strips(mp.photo, sub, mp.cost, mp.corner, mp.scale, tile_size, margin, rng,
                             options.photo)
        placed.update({(k, m): PhotoSource(s, m) for k, s in zip(idx, found, strict=True)})
    strips = []
    for k, t in enumerate(cs.edge_types):
        a, b = (int(e) for e in t.ends)
        if a == b:
            strips.append(placed[k, a])
        else:
            parts = (placed[k, a], placed[k, b])
            seam = transition_seam(mats, parts, tile_size, options.materials)
            strips.append(JoinedStrip(parts, seam, options.photo.seam_feather_px / tile_size))
    return strips


def transition_seam(mats, parts, tile_size: int, options: MaterialOptions) -> np.ndarray:
    """The seam ``x = g(y)`` between the two parts of a strip: the path through the rows
    ``|y| <= options.transition_reach`` (one pixel each, steps of at most one pixel), within
    ``options.transition_window`` of the midpoint, where the parts differ least in total.

    Returns
    -------
    (s, 2) float64
        ``(y, x)`` per row, in the strip frame.
    """
    rows = int(round(options.transition_reach * tile_size))
    half = int(round(options.transition_window * tile_size))
    ys = np.arange(-rows, rows + 1) / tile_size
    xs = 0.5 + np.arange(-half, half + 1) / tile_size
    q = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)  # row by row
    diff = np.linalg.norm(parts[0].colour(mats, q) - parts[1].colour(mats, q), axis=1)
    acc = diff.reshape(len(ys), len(xs))
    back = np.zeros(acc.shape, dtype=np.int64)
    for i in range(1, len(ys)):
        prev = np.stack([np.roll(acc[i - 1], 1), acc[i - 1], np.roll(acc[i - 1], -1)])
        prev[0, 0] = prev[2, -1] = np.inf
        back[i] = np.argmin(prev, axis=0) - 1
        acc[i] = acc[i] + prev.min(axis=0)
    path = np.zeros(len(ys), dtype=np.int64)
    path[-1] = np.argmin(acc[-1])
    for i in range(len(ys) - 1, 0, -1):
        path[i - 1] = path[i] + back[i, path[i]]
    return np.column_stack([ys, xs[path]])


def corner_field(points, mats, corner_materials, disk: float):
    """Per tile-space point (n, 2): the corner colour of its nearest corner's material, and
    the material required there (within ``disk``, :attr:`MaterialOptions.corner_disk
    <tritex.tiles.options.MaterialOptions>`, of a corner, else -1).

    Returns
    -------
    colour : (n, c) float64
    need : (n,) int64
    """
    dist = np.linalg.norm(np.asarray(points)[:, None, :] - CORNERS[None], axis=2)  # (n, 3)
    nearest = np.argmin(dist, axis=1)
    cm = np.asarray(corner_materials, dtype=np.int64)
    colour = np.stack([mats[m].corner for m in cm])[nearest]
    need = np.where(dist.min(axis=1) <= disk, cm[nearest], -1)
    return colour, need
