r"""Tile sets from one photo (paper section 4.1, done automatically; shared/DESIGN.md section 1
step 7).

**Edges.** Each edge type owns one region of the photo straddling its edge: the rhombus of two
equilateral triangles on the edge (its *strip*, in the strip frame of DESIGN.md section 2). A
tile with ``E_k`` on an edge shows the ``y > 0`` half inside and the ``y < 0`` half in its
gutter; ``Ē_k`` lays the same region turned 180 degrees, so the two tiles on an edge show one
continuous piece of photo across it. A symmetric type (its own complement) must equal its
180-degree turn: its strip is the region on one side of a seam through the edge's midpoint and
the turned region on the other, the seam chosen by a minimum-error boundary cut (dynamic
programming, as in image quilting). Regions are turned by multiples of 60 degrees only, so
structured photos keep their directions on the triangular lattice.

**Interiors.** Each tile is a composite of its three edge sources (each covers the whole
tile) and two interior sources (random photo regions; one is forced around the centroid, so
the ``--variants`` of one signature differ), joined by alpha-expansion graph cuts
(:mod:`tritex.tiles.graphcut`) that put the seams where the sources agree. Each edge source is
forced in its edge's *band*: the gutter plus the reach of bilinear lookups on both sides of the
edge, which is therefore exactly the strip in every tile on that edge.

**Corners.** Any number of tiles meets at a vertex, so whatever lies around a corner must
glue with copies of itself at any valence. Copying one patch around the vertex would be a
kaleidoscope star (a 60-degree-periodic pattern); flattening it to one colour, a blob. Here
instead the *seams* carry the corner::

        strip cone of edge i-1      interior wedge        strip cone of edge i
                       \   .   interior source   .   /
                        \    .                 .    /    cones: 5 px wide at 0.1 of the
                         \     .             .     /     edge; edge sources may reach twice
                          \       .       .       /      the cone's angle (dots), the rest
                           \         . .         /       is the tile's own interior
                            \________c________/          c: one colour for every source

1. A placement search puts every strip where both its ends fall on pixels of the photo's
   median colour ``c`` and median local detail (a calm end would show a flat disk at every
   vertex, a busy one a star of seams).
2. An additive bump of radius ``PHOTO_END_BUMP`` moves every source (strip ends; interior
   sources at all three tile corners) to exactly ``c`` at the corners it may show. It shifts
   the level only, by what the search left over, and keeps the photo's detail (no flat blob).
3. Near a corner each band narrows to a thin cone (``in_band``), so the bands of two edges
   never overlap; the two edge sources ending there may reach only twice as far from their
   edges, the third edge's source not at all (``PhotoOptions.corner_disk``), and the wedge
   between is
   the tile's own interior source. At a vertex of any valence the picture is ``v`` thin strip
   cones and ``v`` interior wedges (different in every tile), joined by graph-cut seams that all
   end at the vertex, where every source has the colour ``c``.

See docs/tiles.md ("Tiles from a photo") and docs/images/photo-corner.png.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cache
from pathlib import Path

import numpy as np

from ..errors import ParameterError, TileSetError
from .atlas import apron_px, layout_atlas, render_atlas, tile_to_px
from .conditions import ConditionSet
from .frames import CORNERS, EDGE_DIR, EDGE_NORMAL, SQRT3_2, distance_to_tile, strip_transform
from .graphcut import expand_labels
from .homogeneity import local_stats
from .limits import PHOTO_MIN_PX, check_tile_params
from .options import PhotoOptions, TileOptions
from .tileset import TileSet

# Photo regions turn by multiples of 60 degrees (the lattice's own directions).
ANGLES = np.arange(6) * (np.pi / 3.0)
# The rhombus of an edge in its strip frame: the two tiles sharing the edge.
RHOMBUS = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, SQRT3_2], [0.5, -SQRT3_2]])
CENTROID = CORNERS.mean(axis=0)
# Where a strip's statistics are scored: along its edge and either side, within the band the
# homogeneity of edges is judged over (strip frame).
EDGE_LINE = np.array([[x, y] for x in np.linspace(0.04, 0.96, 16) for y in (-0.03, 0.0, 0.03)])
# ... and an interior source's: a ring round the centroid, where interiors show (tile space).
INTERIOR_POINTS = CENTROID + 0.14 * np.array(
    [[np.cos(a), np.sin(a)] for a in np.arange(6) * np.pi / 3] + [[0.0, 0.0]])
# Where a strip's own contrast gain is judged (strip frame): along its edge, off its ends.
STRIP_MIDDLE = np.array([[0.3, 0.0], [0.5, 0.0], [0.7, 0.0]])
# Radius (tile units) of the additive bump that moves each source's level round a corner
# it may show to the corner colour: the corner region and the reach of statistics about it.
PHOTO_END_BUMP = 0.1
# Local contrast round a strip end or tile corner is judged over a Gaussian of this many
# times the scale of features: the corner region and the reach of statistics about it.
PHOTO_END_WINDOW = 1.5
# Contrast gains set round strip ends and tile corners blend into the source's own gain
# within this radius (tile units): the corner region and the reach of statistics about it.
PHOTO_END_GAIN_RADIUS = 0.22
# The soft band's detail is restored relative to the photo smoothed by this sigma (tile px):
# frequencies between it and PhotoOptions.band_smooth_px are amplified, at most by the gain
# below.
PHOTO_RESTORE_PX = 4.0
PHOTO_RESTORE_MAX_GAIN = 1.25
# ... and frequencies between PHOTO_RESTORE_PX and this sigma (tile px, the scale of features
# at 256 px tiles) make up the local contrast the finest ones lack, at most by this gain.
PHOTO_RESTORE_MID_PX = 8.0
PHOTO_RESTORE_MID_MAX_GAIN = 1.3
# Gradient weighting of graph-cut seams (colour units, 0-1; graphcut.expand_labels): seams
# through detail cost no more than through flat regions, so cuts do not favour flat ones.
PHOTO_SEAM_DETAIL = 0.05
# Bounds of the contrast gain that makes each source typical where it shows.
PHOTO_GAIN_RANGE = (0.8, 1.5)
# Weight of typical statistics along an edge (or over an interior) against typical corners.
PHOTO_TYPICAL_WEIGHT = 10.0
# Round each corner the detail is amplified so that local contrast over the scale of features
# sees no flat core: at most by this gain (a ring brighter than the texture would show) ...
PHOTO_CORNER_MAX_GAIN = 1.5
PHOTO_CORNER_GAIN_ROUNDS = 4  # ... found by this many fixed-point rounds (converged by then)


@dataclass(frozen=True)
class Photo:
    """A photo smoothed and prepared for cubic-spline sampling.

    Attributes
    ----------
    coeffs : (c, h, w) float64
        Spline coefficients per channel (c = 1 for a grey photo, else 3), smoothed by
        ``PhotoOptions.smooth_px``.
    soft : (c, h, w) float64
        The same, smoothed by ``PhotoOptions.band_smooth_px``: what edges show close to the
        edge.
    image : (h, w, c) float64
        The photo in [0, 1], unsmoothed.
    name : str
    """

    coeffs: np.ndarray
    soft: np.ndarray
    image: np.ndarray
    name: str = "photo"

    @property
    def size(self) -> np.ndarray:
        """(2,) float64 width and height in pixels."""
        return np.array([self.image.shape[1], self.image.shape[0]], dtype=np.float64)

    def sample(self, px, soft: bool = False) -> np.ndarray:
        """Colours at photo pixel positions (n, 2) (x right, y down, centres at +0.5), from the
        softer coefficients if ``soft``.

        Returns
        -------
        (n, c) float64
        """
        from scipy.ndimage import map_coordinates

        px = np.asarray(px, dtype=np.float64).reshape(-1, 2)
        coords = [px[:, 1] - 0.5, px[:, 0] - 0.5]
        return np.stack([map_coordinates(ch, coords, order=3, prefilter=False, mode="mirror")
                         for ch in (self.soft if soft else self.coeffs)], axis=1)


def read_photo(path) -> np.ndarray:
    """The photo at ``path`` as an (h, w, c) float64 image in [0, 1] (c = 1 if grey, else 3).

    Raises
    ------
    TileSetError
        The file is missing, unreadable, or smaller than ``PHOTO_MIN_PX`` on a side.
    """
    from PIL import Image, UnidentifiedImageError

    path = Path(path)
    try:
        with Image.open(path) as im:
            rgb = np.asarray(im.convert("RGB"), dtype=np.float64) / 255.0
    except FileNotFoundError:
        raise TileSetError(f"the photo '{path}' does not exist: give an image file") from None
    except (UnidentifiedImageError, OSError) as exc:
        raise TileSetError(f"the photo '{path}' cannot be read as an image ({exc}): give a "
                           "PNG or JPEG file") from None
    return as_photo_image(rgb, str(path))


def as_photo_image(image, name: str = "photo") -> np.ndarray:
    """Check an (h, w), (h, w, 1) or (h, w, 3) image in [0, 1]; return it as (h, w, c)."""
    img = np.asarray(image, dtype=np.float64)
    if img.ndim == 2:
        img = img[..., None]
    if img.ndim != 3 or img.shape[2] not in (1, 3) or not np.isfinite(img).all():
        raise TileSetError(f"the photo '{name}' has shape {img.shape}: give an (h, w) or "
                           "(h, w, 3) image of finite values")
    if min(img.shape[:2]) < PHOTO_MIN_PX:
        raise TileSetError(f"the photo '{name}' is {img.shape[1]}x{img.shape[0]} px: give one "
                           f"at least {PHOTO_MIN_PX} px on each side")
    if img.shape[2] == 3 and np.allclose(img, img[..., :1]):
        img = img[..., :1]
    return img


def prepare_photo(image, scale: float, name: str, options: PhotoOptions) -> Photo:
    """Smooth ``image`` by ``options.smooth_px`` and ``options.band_smooth_px`` tile pixels
    (``scale`` photo pixels per tile pixel) and compute cubic-spline coefficients of both.

    The softer image keeps the sharp one's detail energy: its band of frequencies between the
    soft scale and the scale of features is amplified (:func:`restored_soft`)."""
    from scipy.ndimage import gaussian_filter, spline_filter

    def smooth(sigma):
        return np.stack([gaussian_filter(image[..., c], sigma * scale, mode="mirror")
                         for c in range(image.shape[2])])

    def coeffs(img):
        return np.stack([spline_filter(ch, order=3, mode="mirror") for ch in img])

    sharp = smooth(options.smooth_px)
    soft = restored_soft(sharp, smooth(options.band_smooth_px), smooth(PHOTO_RESTORE_PX),
                         smooth(PHOTO_RESTORE_MID_PX), PHOTO_RESTORE_MID_PX * scale)
    return Photo(coeffs(sharp), coeffs(soft), image, name)


def restored_soft(sharp, soft, low, lower, sigma: float) -> np.ndarray:
    """The soft image with the sharp one's detail energy, (c, h, w) float64 (every argument
    (c, h, w), ``soft`` to ``lower`` smoothed ever more).

    ``lower + g2 (low - lower) + g1 (soft - low)``: ``g1`` gives it the mean squared gradient
    of ``sharp`` (the soft image's fine detail at full contrast, without the finest frequencies
    that bilinear lookups on turned grids disagree on), within ``PHOTO_RESTORE_MAX_GAIN``;
    ``g2`` then gives it the sharp image's local variance over ``sigma`` photo pixels (the
    scale of features), within ``PHOTO_RESTORE_MID_MAX_GAIN`` (coarser detail costs continuity
    little, as lookups interpolate it well).
    """
    from scipy.ndimage import gaussian_filter

    def grad2(a, b):
        ga, gb = np.gradient(a, axis=(1, 2)), np.gradient(b, axis=(1, 2))
        return sum(float((x * y).sum()) for x, y in zip(ga, gb, strict=True))

    def local_var(a, b):
        def g(x):
            return np.stack([gaussian_filter(ch, sigma, mode="mirror") for ch in x])
        return float((g(a * b) - g(a) * g(b)).sum())

    fine = soft - low
    out = low + _gain(grad2, low, fine, grad2(sharp, sharp), PHOTO_RESTORE_MAX_GAIN) * fine
    mid = low - lower
    return out + (_gain(local_var, out, mid, local_var(sharp, sharp),
                        PHOTO_RESTORE_MID_MAX_GAIN) - 1.0) * mid


def _gain(form, base, part, target: float, cap: float) -> float:
    """The ``g`` in [1, ``cap``] for which ``form(x, x) = target``, ``x = base + (g - 1)
    part`` (``form`` bilinear and positive, ``base`` including ``part`` once)."""
    rest = base - part
    a, b, c = form(part, part), form(rest, part), form(rest, rest) - target
    if a <= 0:
        return 1.0
    g = (-b + np.sqrt(max(b * b - a * c, 0.0))) / a  # a g^2 + 2 b g + c = 0
    return float(min(max(g, 1.0), cap))


@dataclass(frozen=True)
class Source:
    """One photo region over a tile: a frame, maps from it to the photo, and corner bumps.

    Attributes
    ----------
    maps : (j, 2, 3) float64
        Affine maps from frame points to photo pixels (``[M | o]``); j = 2 for a symmetric
        strip: ``maps[1]`` is ``maps[0]`` turned 180 degrees about the edge's midpoint.
    seam : (s, 2) float64 or None
        For j = 2: the polyline ``y = f(x)`` (frame coordinates, x increasing); points below it
        take ``maps[1]``, blended with ``maps[0]`` within ``feather`` of it (:func:`seam_blend`).
    bumps : (e, 2) float64
        Frame points whose colour is moved by ``deltas`` (strip ends).
    deltas : (e, c) float64
    frame : (2, 2) float64, (2,) float64
        ``A, b`` of :func:`tritex.tiles.frames.strip_transform`: tile point ``= A @ q + b``.
        The identity for interior sources.
    soft : (2,) float64 or None
        For strips: within ``|y| <= soft[0]`` of the edge the photo's soft coefficients are
        used, blending back to the sharp ones at ``|y| = soft[1]`` (frame units).
    feather : float
        Half-width (frame units, vertically) of the blend across ``seam``: the two tiles on an
        edge sample the strip on differently turned pixel grids, which a hard step would set
        apart.
    gain : float
        Contrast about ``centre`` (c,) float64 (the corner colour), so that the region the
        source shows has the photo's typical contrast (:meth:`Typical.gain`).
    gain_points : (e, 2) float64
        Frame points (strip ends, tile corners) round which the contrast is ``gains`` (e,)
        float64 instead, blending back to ``gain`` at ``PHOTO_END_GAIN_RADIUS``: every tile
        round a vertex shows these few photo spots, so they must be typical themselves.
    """

    maps: np.ndarray
    seam: np.ndarray | None = None
    bumps: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    deltas: np.ndarray = field(default_factory=lambda: np.zeros((0, 1)))
    frame: tuple = (np.eye(2), np.zeros(2))
    soft: np.ndarray | None = None
    feather: float = 0.0
    gain: float = 1.0
    centre: np.ndarray | None = None
    gain_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    gains: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def laid(self, edge: int, flipped: bool) -> Source:
        """This strip laid on tile edge ``edge`` (turned 180 degrees for a ``Ē`` label)."""
        return replace(self, frame=strip_transform(edge, flipped))

    def colour(self, photo: Photo, points, bump_radius: float) -> np.ndarray:
        """(n, c) float64 colours at tile-space points (n, 2)."""
        a, b = self.frame
        q = (np.asarray(points, dtype=np.float64) - b) @ a  # A is orthonormal
        parts = [np.ones(len(q))]
        if self.seam is not None:
            below = seam_blend(np.interp(q[:, 0], self.seam[:, 0], self.seam[:, 1]) - q[:, 1],
                               self.feather)
            parts = [1.0 - below, below]
        out = np.zeros((len(q), photo.coeffs.shape[0]))
        w = np.zeros(len(q))
        if self.soft is not None:
            w = np.clip((self.soft[1] - np.abs(q[:, 1])) / (self.soft[1] - self.soft[0]),
                        0.0, 1.0)
        for j, part in enumerate(parts):
            sel = part > 0
            if not sel.any():
                continue
            col = _apply(photo, self.maps[j], q[sel])
            near = w[sel] > 0
            if near.any():
                soft = _apply(photo, self.maps[j], q[sel][near], soft=True)
                col[near] += w[sel][near, None] * (soft - col[near])
            out[sel] += part[sel, None] * col
        if self.centre is not None:
            gain = np.full(len(q), self.gain)
            for centre, local in zip(self.gain_points, self.gains, strict=True):
                r2 = ((q - centre) ** 2).sum(axis=1) / PHOTO_END_GAIN_RADIUS**2
                gain += np.clip(1.0 - r2, 0.0, None) ** 2 * (local - self.gain)
            out = self.centre + gain[:, None] * (out - self.centre)
        for centre, delta in zip(self.bumps, self.deltas, strict=True):
            r2 = ((q - centre) ** 2).sum(axis=1) / bump_radius**2
            out += (np.clip(1.0 - r2, 0.0, None) ** 2)[:, None] * delta
        return out


def seam_blend(s, feather: float) -> np.ndarray:
    """(n,) float64 weight of the far side of a seam at signed distances ``s`` (n,) from it:
    0 below ``-feather``, 1 above ``feather``, smooth between, and ``w(-s) = 1 - w(s)`` (a
    symmetric strip stays its own turn). A hard step for ``feather = 0``."""
    s = np.asarray(s, dtype=np.float64)
    if feather <= 0:
        return (s > 0).astype(np.float64)
    u = np.clip(0.5 + 0.5 * s / feather, 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def _apply(photo: Photo, m, q, soft: bool = False) -> np.ndarray:
    return photo.sample(q @ m[:, :2].T + m[:, 2], soft)


@dataclass(frozen=True)
class ExemplarResult:
    """A photo tile set and what its figures need.

    Attributes
    ----------
    tileset : TileSet
    labels : (h, w) int64
        Per atlas pixel, the source it shows (0-2: edge sources of edges 0-2, 3+: interior
        sources; -1 outside every tile and gutter).
    tile_index : (h, w) int64
        Per atlas pixel, the tile it belongs to (-1 outside).
    photo : Photo
    """

    tileset: TileSet
    labels: np.ndarray
    tile_index: np.ndarray
    photo: Photo


def tileset_from_image(photo, **kwargs) -> TileSet:
    """A complete tile set from one photo; see :func:`exemplar_tiles` for the parameters.

    Examples
    --------
    >>> ts = tileset_from_image("gravel.png", conditions=2, variants=2, seed=0)  # doctest: +SKIP
    >>> ts.save("gravel/")                                                        # doctest: +SKIP
    """
    return exemplar_tiles(photo, **kwargs).tileset


def exemplar_tiles(photo, *, conditions=2, variants: int = 1, tile_size: int = 256,
                   gutter: int | None = None, seed: int = 0,
                   options: TileOptions | None = None) -> ExemplarResult:
    """Build every signature's tiles from one photo (see the module docstring).

    Parameters
    ----------
    photo : str, Path or (h, w[, 3]) float array in [0, 1]
        The exemplar, at least ``limits.PHOTO_MIN_PX`` pixels on each side, grey or colour.
    conditions : int or ConditionSet
        Number of labels ``n`` (``n // 2`` oriented edge types, one symmetric if odd), or a
        condition set with one material.
    variants : int
        Tiles per signature (different interiors, same edges), 1 to
        ``limits.TILE_MAX_VARIANTS``.
    tile_size : int
        Tile edge in atlas pixels. The photo is used at one photo pixel per tile pixel, or
        magnified where an edge's rhombus would not fit in it.
    gutter : int, optional
        Default 8, narrowed for small tiles as for procedural sets.
    seed : int
    options : TileOptions, optional
        Reads ``band`` and ``photo`` (default ``TileOptions()``).

    Returns
    -------
    ExemplarResult

    Raises
    ------
    ParameterError
        A parameter out of range.
    TileSetError
        An unreadable or too small photo.
    """
    options = TileOptions() if options is None else options
    opts = options.photo
    gutter = check_tile_params(tile_size, gutter, variants, seed, options.band)
    cs = _one_material(conditions)
    name, image = _named_image(photo)
    margin = gutter + options.band.extra_px + 2.0  # tile px round the rhombus the sources cover
    scale = _scale(image, tile_size, margin)
    prepared = prepare_photo(image, scale, name, opts)
    rng = np.random.default_rng([seed, 0])
    corner, cost = corner_cost(image, scale, tile_size, opts)
    strips = place_strips(prepared, cs, cost, corner, scale, tile_size, margin, rng, opts)

    sigs = np.repeat(cs.signatures(), variants, axis=0)
    outer = apron_px(tile_size, gutter)
    layout = layout_atlas(len(sigs), tile_size, outer)
    cut = Cutter(tile_size, gutter, options)
    tiles = [compose_tile(prepared, cs, sig, strips, cost, corner, scale, margin, cut,
                          np.random.default_rng([seed, 1, k]), opts)
             for k, sig in enumerate(sigs)]
    labels = np.full(layout.shape, -1, dtype=np.int64)
    owner = np.full(layout.shape, -1, dtype=np.int64)

    def shade(k, pts):
        sources, raster = tiles[k]
        lab = cut.lookup(raster, pts)
        out = np.zeros((len(pts), prepared.coeffs.shape[0]))
        for lbl in np.unique(lab):
            sel = lab == lbl
            out[sel] = sources[lbl].colour(prepared, pts[sel], PHOTO_END_BUMP)
        out = corner_pull(out, pts, corner, tile_size, opts)
        px = np.floor(tile_to_px(layout.corners_px[k], pts)).astype(np.int64)
        labels[px[:, 1], px[:, 0]] = lab
        owner[px[:, 1], px[:, 0]] = k
        return np.repeat(out, 3 // out.shape[1], axis=1)

    atlas = render_atlas(layout, tile_size, outer, shade)
    mats = np.zeros((len(sigs), 3), dtype=np.int64)
    generator = {"kind": "photo", "photo": name, "scale": round(float(scale), 6),
                 "variants": variants, "seed": seed,
                 "corner_colour": np.round(corner, 6).tolist()}
    ts = TileSet(cs, atlas, layout.corners_px, sigs, mats, tile_size, gutter, generator)
    return ExemplarResult(ts, labels, owner, prepared)


def _one_material(conditions) -> ConditionSet:
    """The condition set of ``conditions`` (a count or a set), refused with materials."""
    cs = conditions if isinstance(conditions, ConditionSet) else ConditionSet.from_count(
        conditions)
    if len(cs.materials) > 1:
        raise ParameterError("parameter 'conditions' - photo tile sets have one material; "
                             "give a condition set without materials")
    return cs


def _named_image(photo) -> tuple[str, np.ndarray]:
    """The name and the checked (h, w, c) image of a photo given as a path or an array."""
    if isinstance(photo, (str, Path)):
        return Path(photo).name, read_photo(photo)
    return "array", as_photo_image(photo)


def compose_tile(photo: Photo, cs, sig, strips, cost: Typical, corner, scale: float,
                 margin: float, cut: Cutter, rng, options: PhotoOptions) -> tuple:
    """The sources of the tile with signature ``sig`` (3,) (its edges' strips laid, then
    ``options.interior_sources`` interior sources) and its label raster
    (:meth:`Cutter.compose`).

    Returns
    -------
    sources : list of Source
    raster : (ny, nx) int64
    """
    edges = [strips[cs.label_type[s]].laid(i, bool(cs.flipped[s])) for i, s in enumerate(sig)]
    interiors = [interior_source(photo, cost, corner, scale, cut.t, margin, rng, options)
                 for _ in range(options.interior_sources)]
    sources = edges + interiors
    colours = [s.colour(photo, cut.points, PHOTO_END_BUMP) for s in sources]
    return sources, cut.compose(colours, corner)


def _scale(image, tile_size: int, margin: float) -> float:
    """Photo pixels per tile pixel: 1, or less where no turned rhombus fits with room to move."""
    size = np.array([image.shape[1], image.shape[0]], dtype=np.float64) - 4.0
    best = 0.0
    for theta in ANGLES:
        ext = np.ptp(RHOMBUS @ _turn(theta).T, axis=0) * tile_size + 2.0 * margin
        best = max(best, float((size / ext).min()))
    return min(1.0, 0.8 * best)


def _turn(theta: float) -> np.ndarray:
    """(2, 2) map from a frame (y up) to photo pixels (y down) turned by ``theta``."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]]) @ np.diag([1.0, -1.0])


@dataclass(frozen=True)
class Typical:
    """Where the photo is typical: what placements of strips and interior sources are scored by.

    Attributes
    ----------
    ends : (h, w) float64
        How bad a corner each photo pixel would be: the squared distance of its local mean
        to the corner colour (over the photo's variance) plus the squared relative distance of
        its local detail to the photo's root-mean-square detail.
    stats : (s, h, w) float64
        Local statistics at the feature scale (grey mean, contrast, edge density), each over
        its photo-wide mean: 1 where the photo is typical.
    contrast : float
        The photo's mean local contrast (grey standard deviation over ``PHOTO_END_WINDOW``
        times the scale of features): what every source is brought to where it shows.
    """

    ends: np.ndarray
    stats: np.ndarray
    contrast: float = 1.0

    def line_cost(self, origins, offsets) -> np.ndarray:
        """(...) float64 squared departure from 1 of the statistics averaged over photo pixel
        ``offsets`` (k, 2) int from each of ``origins`` (..., 2) int."""
        acc = np.zeros((len(self.stats),) + origins.shape[:-1])
        for d in offsets:
            acc += self.stats[:, origins[..., 1] + d[1], origins[..., 0] + d[0]]
        return (((acc / len(offsets)) - 1.0) ** 2).sum(axis=0)

    def gain(self, origin, offsets) -> float:
        """The contrast gain that makes the photo typical (contrast and edge density 1 on
        average) over pixel ``offsets`` (k, 2) int from ``origin`` (2,) int, within
        ``PHOTO_GAIN_RANGE``."""
        px = np.clip(np.asarray(origin) + offsets, 0, np.array(self.ends.shape[::-1]) - 1)
        level = self.stats[1:, px[:, 1], px[:, 0]].mean()
        return float(np.clip(1.0 / max(level, 1e-6), *PHOTO_GAIN_RANGE))


def corner_cost(image, scale: float, tile_size: int, options: PhotoOptions):
    """The common corner colour (the photo's mean) and where the photo is typical.

    A good strip end is *typical*: close to the corner colour and with the photo's
    root-mean-square local detail over ``options.corner_smooth_px`` (a calm end would show a
    flat disk at every vertex, a busy one a star of seams); a good strip or interior is typical
    at the scale of features (1/32 of the tile edge) along its edge or over the tile.

    Returns
    -------
    corner : (c,) float64
    typical : Typical
    """
    from scipy.ndimage import gaussian_filter

    r = options.corner_smooth_px * scale
    mean = np.stack([gaussian_filter(image[..., c], r, mode="mirror")
                     for c in range(image.shape[2])], axis=-1)
    sq = np.stack([gaussian_filter(image[..., c] ** 2, r, mode="mirror")
                   for c in range(image.shape[2])], axis=-1)
    detail = np.sqrt(np.clip(sq - mean**2, 0.0, None).sum(axis=-1))
    corner = image.reshape(-1, image.shape[2]).mean(axis=0)
    spread = image.reshape(-1, image.shape[2]).var(axis=0).sum() + 1e-12
    rms = np.sqrt((detail**2).mean()) + 1e-12
    ends = ((mean - corner) ** 2).sum(axis=-1) / spread + (detail / rms - 1.0) ** 2
    grey = image.mean(axis=-1)
    sigma = max(scale * tile_size / 32.0, 1.0)  # the scale of features
    m, contrast, edges = local_stats(grey, sigma, 0.8 * scale, mode="mirror")
    stats = np.stack([m, contrast, 8.0 * edges])  # unnormalised Sobel, as these were tuned
    stats /= stats.reshape(3, -1).mean(axis=1)[:, None, None] + 1e-12
    # A corner shows its surroundings at the scale of features too.
    ends = ends + PHOTO_TYPICAL_WEIGHT * ((stats - 1.0) ** 2).sum(axis=0)
    window = PHOTO_END_WINDOW * sigma
    level = gaussian_filter(grey, window, mode="mirror")
    seen = np.sqrt(np.clip(gaussian_filter(grey**2, window, mode="mirror") - level**2, 0, None))
    return corner, Typical(ends, stats, float(seen.mean()))


def place_strips(photo: Photo, cs, cost: Typical, corner, scale: float, tile_size: int,
                 margin: float, rng, options: PhotoOptions) -> list:
    """One strip :class:`Source` per edge type of ``cs``, in its strip frame.

    Each strip's rhombus (plus ``margin`` tile pixels) lies in the photo, turned by a multiple
    of 60 degrees, where the photo is typical along its edge and at its two ends (``cost``);
    strips placed earlier push later ones away (less visible repetition). Symmetric types get
    their seam (module docstring).
    """
    h, w = cost.ends.shape
    unit = scale * tile_size
    centres = []
    strips = []
    for t in cs.edge_types:
        best = None
        for theta in ANGLES:
            m = unit * _turn(theta)
            rel = RHOMBUS @ m.T
            lo = np.ceil(-rel.min(axis=0) + margin * scale + 2).astype(int)
            hi = np.floor(np.array([w, h]) - rel.max(axis=0) - margin * scale - 2).astype(int)
            if (hi <= lo).any():
                continue
            end = np.round(rel[1]).astype(int)
            ys, xs = np.mgrid[lo[1]:hi[1], lo[0]:hi[0]]
            origins = np.stack([xs, ys], axis=-1)
            total = (cost.ends[ys, xs] + cost.ends[ys + end[1], xs + end[0]]
                     + PHOTO_TYPICAL_WEIGHT * cost.line_cost(origins, _offsets(EDGE_LINE, m)))
            mid = origins + rel[1] / 2
            for c in centres:
                d2 = ((mid - c) ** 2).sum(axis=-1)
                total = total + np.median(total) * np.exp(-d2 / (2 * (0.3 * unit) ** 2))
            total = total + rng.random(total.shape) * 0.05 * np.median(total)
            j = np.unravel_index(np.argmin(total), total.shape)
            if best is None or total[j] < best[0]:
                best = (total[j], m, np.array([xs[j] + 0.5, ys[j] + 0.5]))
        _, m, o = best
        centres.append(o + m @ [0.5, 0.0])
        maps = np.hstack([m, o[:, None]])[None]
        seam = None
        if t.symmetric:
            turned = np.hstack([-m, (o + m @ [1.0, 0.0])[:, None]])
            maps = np.stack([maps[0], turned])
            seam = symmetric_seam(photo, maps, tile_size, margin)
        soft = np.array([options.soft_core_px, options.soft_core_px + options.soft_ramp_px])
        origin = np.floor(o).astype(np.int64)
        ends = np.array([[0.0, 0.0], [1.0, 0.0]])
        strip = Source(maps, seam, soft=soft / tile_size,
                       feather=options.seam_feather_px / tile_size, centre=corner,
                       gain=cost.gain(origin, _offsets(EDGE_LINE, m)))
        strip = with_end_gains(strip, photo, cost, ends, STRIP_MIDDLE, tile_size)
        deltas = corner - end_levels(strip, photo, ends, tile_size)
        strips.append(replace(strip, bumps=ends, deltas=deltas))
    return strips


def symmetric_seam(photo: Photo, maps, tile_size: int, margin: float) -> np.ndarray:
    """The seam ``y = f(x)`` of a symmetric strip, ``f(1 - x) = -f(x)``, by dynamic
    programming over x in [0, 1/2] (one pixel per column, steps of at most one pixel), ending
    at the midpoint, where the region and its turned copy differ least.

    Returns
    -------
    (s, 2) float64
        Polyline in the strip frame over x in [0, 1].
    """
    half = tile_size // 2
    reach = int(np.ceil(margin))
    xs = np.arange(half + 1) / tile_size
    ys = np.arange(-reach, reach + 1) / tile_size
    q = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    diff = np.linalg.norm(_apply(photo, maps[0], q) - _apply(photo, maps[1], q), axis=1)
    diff = diff.reshape(len(xs), len(ys))
    acc = diff.copy()
    back = np.zeros(acc.shape, dtype=np.int64)
    for i in range(1, len(xs)):
        prev = np.stack([np.roll(acc[i - 1], 1), acc[i - 1], np.roll(acc[i - 1], -1)])
        prev[0, 0] = prev[2, -1] = np.inf
        back[i] = np.argmin(prev, axis=0) - 1
        acc[i] += prev.min(axis=0)
    path = np.zeros(len(xs), dtype=np.int64)
    path[-1] = reach  # y = 0 at the midpoint
    for i in range(len(xs) - 1, 0, -1):
        path[i - 1] = path[i] + back[i, path[i]]
    f = ys[path]
    x = np.concatenate([xs, 1.0 - xs[-2::-1]])
    return np.column_stack([x, np.concatenate([f, -f[-2::-1]])])


def _offsets(points, m) -> np.ndarray:
    """(k, 2) int64 photo pixel offsets of frame points (k, 2) under the linear map ``m``."""
    return np.round(np.asarray(points) @ m.T).astype(np.int64)


def interior_source(photo: Photo, cost: Typical, corner, scale: float, tile_size: int,
                    margin: float, rng, options: PhotoOptions) -> Source:
    """A photo region over the whole tile, turned by a multiple of 60 degrees, pulled to the
    corner colour at the three tile corners.

    The best of ``options.interior_candidates`` random placements by ``cost`` at the corners.
    """
    reach = scale * (tile_size / np.sqrt(3.0) + margin) + 2.0
    n = options.interior_candidates
    turns = rng.integers(len(ANGLES), size=n)
    centres = reach + rng.random((n, 2)) * np.maximum(photo.size - 2 * reach, 0.0)
    best = None
    for theta, o in zip(ANGLES[turns], centres, strict=True):
        m = scale * tile_size * _turn(theta)
        px = np.floor((CORNERS - CENTROID) @ m.T + o).astype(np.int64)
        px = np.clip(px, 0, np.array(cost.ends.shape[::-1]) - 1)
        inner = np.clip(_offsets(INTERIOR_POINTS - CENTROID, m) + np.floor(o).astype(np.int64),
                        0, np.array(cost.ends.shape[::-1]) - 1)
        score = (cost.ends[px[:, 1], px[:, 0]].sum()
                 + PHOTO_TYPICAL_WEIGHT * cost.line_cost(np.zeros(2, np.int64), inner))
        if best is None or score < best[0]:
            best = (score, np.hstack([m, (o - m @ CENTROID)[:, None]])[None], inner)
    source = Source(best[1], gain=cost.gain(np.zeros(2, np.int64), best[2]), centre=corner)
    source = with_end_gains(source, photo, cost, CORNERS, CENTROID[None], tile_size)
    deltas = corner - end_levels(source, photo, CORNERS, tile_size)
    return replace(source, bumps=CORNERS.copy(), deltas=deltas)


def with_end_gains(source: Source, photo: Photo, cost: Typical, ends, middle,
                   tile_size: int) -> Source:
    """``source`` with the contrast gains that give its rendered detail (soft bands and
    smoothing included) the photo's typical local contrast ``cost.contrast``, within
    ``PHOTO_GAIN_RANGE``: its own gain judged at frame points ``middle`` (m, 2), and gains
    round its frame points ``ends`` (e, 2), which every tile round a vertex shows."""
    middle = np.asarray(middle, dtype=np.float64)
    seen = np.mean([_rendered_contrast(source, photo, q, tile_size) ** 2 for q in middle])
    gain = float(np.clip(source.gain * cost.contrast / np.sqrt(seen), *PHOTO_GAIN_RANGE))
    source = replace(source, gain=gain)
    gains = [np.clip(gain * cost.contrast / _rendered_contrast(source, photo, q, tile_size),
                     *PHOTO_GAIN_RANGE) for q in np.asarray(ends, dtype=np.float64)]
    return replace(source, gain_points=np.asarray(ends, dtype=np.float64).copy(),
                   gains=np.array(gains))


def _rendered_contrast(source: Source, photo: Photo, point, tile_size: int) -> float:
    """Grey standard deviation of ``source`` over :func:`_window` round frame point ``point``
    (2,)."""
    grid, weight = _window(tile_size)
    a, b = source.frame
    grey = source.colour(photo, (point + grid) @ a.T + b, PHOTO_END_BUMP).mean(axis=1)
    return float(np.sqrt(max(weight @ grey**2 - (weight @ grey) ** 2, 1e-12)))


def end_levels(source: Source, photo: Photo, ends, tile_size: int) -> np.ndarray:
    """(e, c) float64 local mean colour of ``source`` over :func:`_window` round each frame
    point of ``ends`` (e, 2): the level a corner bump moves to the corner colour (one pixel's
    value would shift a whole disk by the photo's pixel noise)."""
    grid, weight = _window(tile_size)
    a, b = source.frame
    return np.array([weight @ source.colour(photo, (end + grid) @ a.T + b, PHOTO_END_BUMP)
                     for end in np.asarray(ends, dtype=np.float64)])


def _window(tile_size: int):
    """A Gaussian window of ``PHOTO_END_WINDOW`` times the scale of features: (k, 2) float64
    tile-unit offsets (every other pixel) and (k,) float64 weights summing to 1."""
    sigma = tile_size / 32.0  # the scale of features
    u = np.arange(-3.0 * sigma, 3.0 * sigma + 1.0, 2.0)
    grid = np.stack(np.meshgrid(u, u), axis=-1).reshape(-1, 2)
    weight = np.exp(-(grid**2).sum(axis=1) / (2.0 * (PHOTO_END_WINDOW * sigma) ** 2))
    return grid / tile_size, weight / weight.sum()


def in_band(points, edge: int, tile_size: int, gutter: int,
            options: TileOptions) -> np.ndarray:
    """(n,) bool: tile-space points (n, 2) in edge ``edge``'s band, either side of the edge.

    The band is ``gutter + band.extra_px`` pixels wide, narrowed near the corners to a wedge
    from the corner: ``band.corner_px`` wide at ``photo.corner_ramp`` from it, and never wider
    than a cone of half-angle ``photo.corner_cone_deg``, but never narrower than
    ``photo.corner_core_px`` (what lookups next to the edge read; where the bands of a corner
    overlap, :func:`corner_core` makes every source the corner colour) (``options``' stages).
    """
    rel = np.asarray(points, dtype=np.float64) - CORNERS[edge]
    x, y = rel @ EDGE_DIR[edge], rel @ EDGE_NORMAL[edge]
    d = np.minimum(x, 1.0 - x) * tile_size
    width = np.maximum(np.minimum(gutter + options.band.extra_px,
                                  band_slope(tile_size, options) * d),
                       options.photo.corner_core_px)
    return (d > 0) & (np.abs(y) * tile_size <= width)


def corner_core(points, tile_size: int, options: PhotoOptions) -> np.ndarray:
    """(n,) float64 weight in [0, 1] of the corner colour at tile-space points (n, 2).

    For each edge ending at a corner ``V``, a point at ``x`` along the edge from ``V`` and
    ``y`` from its line weighs ``A(x sin 60 - y cos 60) * C(y)``: the first argument is its
    distance to the other edge line through ``V`` inside the tile, and to that line's mirror
    image across the edge outside it (as the neighbour on the edge sees it). ``A`` and ``C``
    are 1 up to ``options.corner_core_px`` (so points in both edges' bands show the corner
    colour) and fall smoothly to 0 over ``options.corner_fade_px`` and ``corner_side_px``
    (``A`` of ``max(x sin 60 - y cos 60, -x)``, so that it fades behind the vertex too);
    ``C`` is the steeper, so in an edge's band the largest weight is that edge's own ``A``,
    alike in both tiles on the edge, while the wedge between the bands keeps its detail.
    """
    p = np.asarray(points, dtype=np.float64)
    out = np.zeros(len(p))
    for c in range(3):
        rel = p - CORNERS[c]
        for direction in (EDGE_DIR[c], -EDGE_DIR[(c - 1) % 3]):
            x = rel @ direction * tile_size
            y = np.abs(rel @ np.array([-direction[1], direction[0]])) * tile_size
            # Behind the vertex (x < 0, the apron) the core fades with x: no flat line there.
            s = np.maximum(x * SQRT3_2 - 0.5 * y, -x)
            w = (_ramp(s, options.corner_core_px, options.corner_fade_px)
                 * _ramp(y, options.corner_core_px, options.corner_side_px))
            out = np.maximum(out, w)
    return out


def corner_pull(colour, points, corner, tile_size: int, options: PhotoOptions) -> np.ndarray:
    """(n, c) float64 ``colour`` (n, c) at tile-space points (n, 2) pulled to ``corner`` ((c,)
    or (n, c)) by :func:`corner_core`, its detail amplified round each corner by
    :func:`corner_gain` so that the flat core does not lower local contrast."""
    return corner + corner_keep(points, tile_size, options)[:, None] * (colour - corner)


def corner_keep(points, tile_size: int, options: PhotoOptions) -> np.ndarray:
    """(n,) float64 weight of a source's own detail at tile-space points (n, 2) in
    :func:`corner_pull` (0 at the corners)."""
    return (1.0 - corner_core(points, tile_size, options)) * corner_gain(points, tile_size,
                                                                         options)


def corner_gain(points, tile_size: int, options: PhotoOptions) -> np.ndarray:
    """(n,) float64 gain of detail at tile-space points (n, 2): a function of the distance to
    the nearest corner only (so alike in every tile round a vertex, and across each edge)."""
    r = np.min([np.linalg.norm(np.asarray(points, dtype=np.float64) - c, axis=1)
                for c in CORNERS], axis=0) * tile_size
    radii, gains = _corner_gain_profile(tile_size, options)
    return np.interp(r, radii, gains)


@cache
def _corner_gain_profile(tile_size: int, options: PhotoOptions):
    """(m,) radii (tile px) and gains ``k(r)`` that keep the detail energy seen over the scale
    of features, ``G * ((1 - w)^2 k^2)`` with ``w`` the corner core (averaged over the corner's
    angle), at 1 wherever ``1 - w`` is not small, ``k <= PHOTO_CORNER_MAX_GAIN``."""
    from scipy.ndimage import gaussian_filter

    sigma = tile_size / 32.0
    step = 0.5
    reach = options.corner_core_px + options.corner_fade_px + 4.0 * sigma
    radii = np.arange(0.0, reach, step)
    angles = np.radians(np.linspace(0.5, 59.5, 60))
    ray = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    pts = (radii[:, None, None] * ray[None]).reshape(-1, 2) / tile_size
    keep2 = ((1.0 - corner_core(pts, tile_size, options)) ** 2).reshape(len(radii), -1).mean(axis=1)
    n = len(radii)
    yy, xx = np.mgrid[-n + 1:n, -n + 1:n] * step
    rr = np.hypot(xx, yy)
    gains = np.ones(n)
    for _ in range(PHOTO_CORNER_GAIN_ROUNDS):
        field = np.interp(rr, radii, keep2 * gains**2, right=1.0)
        seen = gaussian_filter(field, sigma / step)[n - 1, n - 1:]
        gains = np.clip(gains / np.sqrt(np.maximum(seen, 1e-6)), 1.0, PHOTO_CORNER_MAX_GAIN)
    gains[-1] = 1.0  # beyond the profile, detail is kept as it is
    return radii, gains


def _ramp(s, core: float, width: float) -> np.ndarray:
    """1 for ``s <= core``, smoothly down to 0 at ``width`` more."""
    u = np.clip((s - core) / width, 0.0, 1.0)
    return 1.0 - u * u * (3.0 - 2.0 * u)


def band_slope(tile_size: int, options: TileOptions) -> float:
    """Half-width over distance from the corner of a band near its ends (``band.corner_px``
    at ``photo.corner_ramp``, within ``photo.corner_cone_deg``)."""
    return min(np.tan(np.radians(options.photo.corner_cone_deg)),
               options.band.corner_px / (options.photo.corner_ramp * tile_size))


def _cone(points, edge: int, slope: float) -> np.ndarray:
    """(n,) bool: points within the double cone ``|y| <= slope * d`` around edge ``edge``
    (``d`` the distance along it from its nearer end)."""
    rel = np.asarray(points, dtype=np.float64) - CORNERS[edge]
    x, y = rel @ EDGE_DIR[edge], rel @ EDGE_NORMAL[edge]
    return np.abs(y) <= slope * np.minimum(x, 1.0 - x)


class Cutter:
    """Composes tiles on a raster of tile space (one pixel per tile pixel) by graph cuts.

    Parameters
    ----------
    tile_size, gutter : int
    options : TileOptions
        The band's shape (``band``, ``photo``), the corner rules and the cut (``photo``).

    Attributes
    ----------
    points : (p, 2) float64
        Tile-space centres of the raster's pixels, row by row (``shape`` rows).
    """

    def __init__(self, tile_size: int, gutter: int, options: TileOptions):
        self.t, self.g = tile_size, gutter
        self.options = options
        opts = options.photo
        m = gutter + 2
        self.origin = np.array([-m, -m], dtype=np.float64) / tile_size
        nx, ny = tile_size + 2 * m, int(np.ceil(tile_size * SQRT3_2)) + 2 * m
        xs = self.origin[0] + (np.arange(nx) + 0.5) / tile_size
        ys = self.origin[1] + (np.arange(ny) + 0.5) / tile_size
        self.shape = (ny, nx)
        self.points = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
        inside = distance_to_tile(self.points) * tile_size <= gutter + 1.5
        self.inside = inside.reshape(self.shape)
        pts = self.points
        self.bands = np.stack([in_band(pts, i, tile_size, gutter, options) for i in range(3)])
        self.corner_disks = np.stack(
            [np.linalg.norm(pts - CORNERS[c], axis=1) <= opts.corner_disk for c in range(3)])
        reach = np.tan(min(2.0 * np.arctan(band_slope(tile_size, options)),
                           np.radians(opts.corner_reach_max_deg)))
        self.reach = np.stack([_cone(pts, i, reach) for i in range(3)])
        self.centre = np.linalg.norm(pts - CENTROID, axis=1) <= opts.centre_disk
        self.keep = corner_keep(pts, tile_size, opts)  # what corner_pull keeps of each source
        # Start from the nearest edge's source (it obeys every band and corner rule).
        dist = np.stack([np.abs((pts - CORNERS[i]) @ EDGE_NORMAL[i]) for i in range(3)])
        self.nearest = np.argmin(dist, axis=0)

    def compose(self, colours, corner, keep=None) -> np.ndarray:
        """(ny, nx) int64 label raster of one tile (sources 0-2 edges, 3 the centre one).

        Parameters
        ----------
        colours : sequence of (p, c) float64
            Each source's colour at ``points``.
        corner : (c,) or (p, c) float64
            The colour the corner cores pull every source to (per point where corners differ).
        keep : (n, p) bool, optional
            Where each source may go besides the band and corner rules (the bands and the
            centre disk are forced regardless).
        """
        n = len(colours)
        colours = np.stack([corner + self.keep[:, None] * (c - corner) for c in colours])
        colours = colours.reshape(n, *self.shape, -1)
        allowed = np.ones((n, len(self.points)), dtype=bool)
        for c in range(3):  # corner c: the third edge's source is not pulled to c there, and
            disk = self.corner_disks[c]  # the two others stay near their edges (no pinwheel)
            allowed[(c + 1) % 3, disk] = False
            for e in ((c - 1) % 3, c):
                allowed[e, disk & ~self.reach[e]] = False
        if keep is not None:
            allowed &= keep
        allowed[:, self.centre] = False
        allowed[3, self.centre] = True
        for i in range(3):
            allowed[:, self.bands[i]] = False
            allowed[i, self.bands[i]] = True
        allowed[:, ~self.inside.ravel()] = False
        # Elsewhere the first interior source allowed there (the centre one unless ``keep``).
        interior = 3 + np.argmax(allowed[3:], axis=0)
        start = np.where(self.centre | ~allowed[self.nearest, np.arange(len(self.nearest))],
                         interior, self.nearest)
        for i in range(3):
            start[self.bands[i]] = i
        labels, _ = expand_labels(colours, allowed.reshape(n, *self.shape),
                                  start.reshape(self.shape), cycles=self.options.photo.cut_cycles,
                                  penalty=self.options.photo.seam_penalty,
                                  detail=PHOTO_SEAM_DETAIL)
        return labels

    def lookup(self, raster, points) -> np.ndarray:
        """(n,) int64 labels at tile-space points: the raster's, bands exact."""
        ij = np.floor((points - self.origin) * self.t).astype(np.int64)
        j = np.clip(ij[:, 0], 0, self.shape[1] - 1)
        i = np.clip(ij[:, 1], 0, self.shape[0] - 1)
        lab = raster[i, j].copy()
        # Beyond the gutter (the apron) each edge's strip goes on: the neighbour's side of it.
        side = np.stack([(points - CORNERS[e]) @ EDGE_NORMAL[e] for e in range(3)])
        far = distance_to_tile(points) * self.t > self.g
        lab[far] = np.argmin(side[:, far], axis=0)
        for e in range(3):
            lab[in_band(points, e, self.t, self.g, self.options)] = e
        return lab
