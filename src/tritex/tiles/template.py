"""Hand-painted tile sets (paper section 4.1): a paintable atlas and its guide, then a check of
the painting that reports, and optionally repairs, every edge pair that disagrees.

A template is an ordinary tile-set folder (``tileset.json`` + ``atlas.png``, shared/DESIGN.md
section 3) whose atlas is pre-filled (from a photo tile set, or neutral grey), plus
``guide.png``: a transparent overlay colouring each edge's *band* (the pixels, gutter
included, that must equal the same strip in every tile on that edge; hue per edge type, light
for ``E``, dark for ``Ē``) and outlining the tiles.

Checking a painting compares, for every pair of tile edges that may meet, the painted band of
one with the painted band of the other laid over it (as ``shared/tools/check_tileset.py``
does). Repairing it computes each edge type's *shared strip*, the mean of what the painter put
inside every tile on that strip (a symmetric type also averages each copy turned 180 degrees),
pulls every strip's ends to one corner colour with the additive bumps of
:mod:`tritex.tiles.exemplar`, and writes it into every band, blending back to the painting over
``TemplateOptions.blend_px`` inside the tile. Gutter pixels outside every band continue the
tile's own painting.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import TileSetError
from .atlas import gutter_pixels, layout_atlas
from .conditions import ConditionSet
from .exemplar import band_slope, exemplar_tiles, in_band
from .frames import CORNERS, EDGE_NORMAL, distance_to_tile, strip_transform
from .limits import check_tile_params
from .options import TileOptions
from .sheets import bilinear
from .tileset import TileSet


def make_template(conditions=2, *, tile_size: int = 256, gutter: int | None = None,
                  photo=None, variants: int = 1, seed: int = 0,
                  options: TileOptions | None = None):
    """A paintable tile set and its guide overlay.

    Parameters
    ----------
    conditions : int or ConditionSet
    tile_size, gutter, variants, seed
        As for :func:`tritex.tiles.exemplar.exemplar_tiles`.
    photo : str, Path or array, optional
        Pre-fill from this photo's tile set; default neutral grey.
    options : TileOptions, optional
        Default ``TileOptions()``.

    Returns
    -------
    tileset : TileSet
        ``generator["kind"] == "template"``.
    guide : (h, w, 4) uint8
        RGBA overlay of the atlas.
    """
    options = TileOptions() if options is None else options
    if photo is not None:
        ts = exemplar_tiles(photo, conditions=conditions, variants=variants,
                            tile_size=tile_size, gutter=gutter, seed=seed,
                            options=options).tileset
        filled = ts.generator["photo"]
    else:
        gutter = check_tile_params(tile_size, gutter, variants, seed, options.band)
        cs = conditions if isinstance(conditions, ConditionSet) else ConditionSet.from_count(
            conditions)
        sigs = np.repeat(cs.signatures(), variants, axis=0)
        layout = layout_atlas(len(sigs), tile_size, gutter)
        atlas = np.full((*layout.shape, 3), options.template.grey, dtype=np.uint8)
        mats = np.stack([cs.corner_materials(s) for s in sigs])
        ts = TileSet(cs, atlas, layout.corners_px, sigs, mats, tile_size, gutter)
        filled = "grey"
    ts = replace(ts, generator={"kind": "template", "filled_from": filled,
                                "variants": variants, "seed": seed})
    return ts, guide_overlay(ts, options)


def guide_overlay(ts: TileSet, options: TileOptions | None = None) -> np.ndarray:
    """(h, w, 4) uint8: each band (its shape from ``options``, default ``TileOptions()``) in
    its edge type's hue (light ``E``, dark ``Ē``), tile outlines black, everything else
    transparent."""
    options = TileOptions() if options is None else options
    import colorsys

    h, w = ts.atlas.shape[:2]
    out = np.zeros((h, w, 4), dtype=np.uint8)
    cs = ts.conditions
    n_types = len(cs.edge_types)
    for k in range(len(ts)):
        rows, cols, pts = gutter_pixels(ts.corners_px[k], ts.tile_size_px, ts.gutter_px, (h, w))
        for i, label in enumerate(ts.signatures[k]):
            band = in_band(pts, i, ts.tile_size_px, ts.gutter_px, options)
            hue = cs.label_type[label] / max(n_types, 1)
            value = 0.55 if cs.flipped[label] else 1.0
            rgb = np.array(colorsys.hsv_to_rgb(hue, 0.9, value)) * 255
            out[rows[band], cols[band]] = [*rgb.astype(np.uint8), 150]
        edge = _on_outline(pts, ts.tile_size_px)
        out[rows[edge], cols[edge]] = [0, 0, 0, 255]
    return out


def _on_outline(pts, tile_size: int) -> np.ndarray:
    d = np.min([np.abs((pts - CORNERS[i]) @ EDGE_NORMAL[i]) for i in range(3)], axis=0)
    return (d * tile_size < 0.6) & (distance_to_tile(pts) == 0)


@dataclass(frozen=True)
class PaintingReport:
    """How far a painting's strips disagree.

    Attributes
    ----------
    pairs : list of dict
        Per edge pair that may meet: ``tile_a, edge_a, tile_b, edge_b, mean, max`` (0-255).
    ok : bool
        Every pair within ``TemplateOptions.mean_error`` (mean) and ``max_error`` (max).
    """

    pairs: list
    ok: bool

    def worst(self, count: int = 5) -> list:
        """The ``count`` pairs with the largest maximum error."""
        return sorted(self.pairs, key=lambda p: -p["max"])[:count]


def check_painting(ts: TileSet, painted, options: TileOptions | None = None) -> PaintingReport:
    """Compare the painted bands of every pair of tile edges that may meet.

    Parameters
    ----------
    ts : TileSet
        The template (its layout and signatures).
    painted : (h, w, 3) uint8
        The painted atlas.
    options : TileOptions, optional
        The band's shape and ``template``'s limits (default ``TileOptions()``).

    Returns
    -------
    PaintingReport
    """
    options = TileOptions() if options is None else options
    img = np.asarray(painted, dtype=np.float64)
    q = _band_raster(ts.tile_size_px, ts.gutter_px, options)
    cs = ts.conditions
    reads = {}
    for k, sig in enumerate(ts.signatures):
        for i, label in enumerate(sig):
            a, b = strip_transform(i, bool(cs.flipped[label]))
            reads[k, i] = bilinear(img, ts.tile_px(k, q @ a.T + b))
    pairs = []
    for (ka, ia), va in reads.items():
        la = ts.signatures[ka][ia]
        for (kb, ib), vb in reads.items():
            if (kb, ib) < (ka, ia) or cs.complement[la] != ts.signatures[kb][ib]:
                continue
            err = np.abs(va - vb)
            pairs.append({"tile_a": ka, "edge_a": ia, "tile_b": kb, "edge_b": ib,
                          "mean": round(float(err.mean()), 3),
                          "max": round(float(err.max()), 3)})
    limits = options.template
    ok = all(p["mean"] <= limits.mean_error and p["max"] <= limits.max_error for p in pairs)
    return PaintingReport(pairs, ok)


def _band_raster(tile_size: int, gutter: int, options: TileOptions) -> np.ndarray:
    """(m, 2) strip-frame points of the band, one per pixel, within ``template.check_px`` of
    the edge and ``template.check_t`` of its ends (what the outside checker reads), where
    bilinear lookups stay in the band."""
    reach = min(options.template.check_px, gutter - 1)
    xs = (np.arange(tile_size) + 0.5) / tile_size
    check_t = options.template.check_t
    xs = xs[(xs >= check_t) & (xs <= 1.0 - check_t)]
    ys = np.arange(-reach, reach + 1) / tile_size
    g = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    # Bilinear lookups read pixels up to 1.5 px away: keep that far inside the band.
    d = np.minimum(g[:, 0], 1.0 - g[:, 0]) * tile_size
    return g[np.abs(g[:, 1]) * tile_size + 1.5 <= _band_width(d, gutter, tile_size, options)]


def _band_width(d, gutter: int, tile_size: int, options: TileOptions) -> np.ndarray:
    """(n,) float64 half-width (pixels) of the band at distances ``d`` (n,) (pixels) from the
    nearer end of its edge."""
    return np.minimum(gutter + options.band.extra_px, band_slope(tile_size, options) * d)


def fix_painting(ts: TileSet, painted, options: TileOptions | None = None) -> TileSet:
    """Make every band the shared strip of its edge type (module docstring), with the band's
    shape and the blends of ``options`` (default ``TileOptions()``).

    Returns
    -------
    TileSet
        The template's layout with the repaired atlas.
    """
    options = TileOptions() if options is None else options
    img = np.asarray(painted, dtype=np.float64)
    t, g = ts.tile_size_px, ts.gutter_px
    cs = ts.conditions
    shared = _shared_strips(ts, img, options)
    out = img.copy()
    h, w = img.shape[:2]
    for k, sig in enumerate(ts.signatures):
        rows, cols, pts = gutter_pixels(ts.corners_px[k], t, g, (h, w))
        inside = distance_to_tile(pts) == 0
        value = img[rows, cols].copy()
        # Outside every band the gutter continues the tile's own painting.
        near = _clamp_inside(pts, 1.0 / t)
        value[~inside] = bilinear(img, ts.tile_px(k, near[~inside]))
        for i, label in enumerate(sig):
            a, b = strip_transform(i, bool(cs.flipped[label]))
            q = (pts - b) @ a
            weight = _band_weight(q, t, g, options)
            sel = weight > 0
            strip = shared[cs.label_type[label]](q[sel])
            value[sel] += weight[sel, None] * (strip - value[sel])
        out[rows, cols] = value
    generator = dict(ts.generator, fixed=True)
    return replace(ts, atlas=np.clip(np.round(out), 0, 255).astype(np.uint8),
                   generator=generator)


def _band_weight(q, tile_size: int, gutter: int, options: TileOptions) -> np.ndarray:
    """(n,) float64: 1 in the band (strip frame points q), down to 0 over
    ``template.blend_px`` beyond it on the tile's side."""
    d = np.minimum(q[:, 0], 1.0 - q[:, 0]) * tile_size
    width = _band_width(d, gutter, tile_size, options)
    y = np.abs(q[:, 1]) * tile_size
    w = np.clip(1.0 - (y - width) / options.template.blend_px, 0.0, 1.0)
    return np.where(d > 0, w, 0.0)


def _clamp_inside(pts, inset: float) -> np.ndarray:
    """Tile-space points moved onto the tile, ``inset`` inside its edges."""
    p = np.asarray(pts, dtype=np.float64).copy()
    for _ in range(2):  # corners need the second pass
        for i in range(3):
            s = (p - CORNERS[i]) @ EDGE_NORMAL[i] - inset
            p -= np.minimum(s, 0.0)[:, None] * EDGE_NORMAL[i]
    return p


def _shared_strips(ts: TileSet, img, options: TileOptions) -> list:
    """Per edge type, a function from strip-frame points (n, 2) to the shared strip (n, 3)."""
    from scipy.ndimage import gaussian_filter, map_coordinates

    t, g = ts.tile_size_px, ts.gutter_px
    cs = ts.conditions
    reach = int(np.ceil(g + options.band.extra_px + options.template.blend_px)) + 1
    xs = np.arange(-2, t + 3) / t
    ys = np.arange(-reach, reach + 1) / t
    grid = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    total = np.zeros((len(cs.edge_types), len(grid), 3))
    count = np.zeros((len(cs.edge_types), len(grid)))
    for k, sig in enumerate(ts.signatures):
        for i, label in enumerate(sig):
            typ = cs.label_type[label]
            sides = (False, True) if cs.edge_types[typ].symmetric else (bool(cs.flipped[label]),)
            for flipped in sides:
                a, b = strip_transform(i, flipped)
                p = grid @ a.T + b
                ok = distance_to_tile(p) == 0
                total[typ, ok] += bilinear(img, ts.tile_px(k, p[ok]))
                count[typ, ok] += 1
    strips = total / np.maximum(count, 1)[..., None]
    for typ in range(len(cs.edge_types)):  # rows no tile painted: the nearest painted row
        missing = count[typ] == 0
        if missing.any() and (~missing).any():
            from scipy.ndimage import distance_transform_edt

            m = missing.reshape(len(xs), len(ys))
            _, (ii, jj) = distance_transform_edt(m, return_indices=True)
            strips[typ] = strips[typ].reshape(len(xs), len(ys), 3)[ii, jj].reshape(-1, 3)
    # Smoothed like photo strips near edges: hard painted edges would alias differently on
    # the differently turned pixel grids of the tiles sharing the strip.
    smooth = options.photo.band_smooth_px
    strips = gaussian_filter(strips.reshape(len(cs.edge_types), len(xs), len(ys), 3),
                             (0, smooth, smooth, 0), mode="nearest")
    ends = np.array([[0.0, 0.0], [1.0, 0.0]])

    def lookup(typ, q):
        i = (q[:, 0] - xs[0]) * t
        j = (q[:, 1] - ys[0]) * t
        return np.stack([map_coordinates(strips[typ][..., c], [i, j], order=3, mode="nearest")
                         for c in range(3)], axis=1)

    corner = np.mean([lookup(typ, ends) for typ in range(len(cs.edge_types))], axis=(0, 1))
    bump = options.template.corner_bump

    def make(typ):
        deltas = corner - lookup(typ, ends)

        def strip(q):
            out = lookup(typ, q)
            for centre, delta in zip(ends, deltas, strict=True):
                r2 = ((q - centre) ** 2).sum(axis=1) / bump**2
                out += (np.clip(1.0 - r2, 0.0, None) ** 2)[:, None] * delta
            return out

        return strip

    return [make(typ) for typ in range(len(cs.edge_types))]


def read_painting(path, ts: TileSet) -> np.ndarray:
    """The painted atlas at ``path`` as (h, w, 3) uint8, the template's size.

    Raises
    ------
    TileSetError
        Unreadable, or not the size of the template's atlas.
    """
    from PIL import Image, UnidentifiedImageError

    path = Path(path)
    try:
        with Image.open(path) as im:
            img = np.asarray(im.convert("RGB"))
    except FileNotFoundError:
        raise TileSetError(f"the painted atlas '{path}' does not exist: give the PNG painted "
                           "over the template's atlas.png") from None
    except (UnidentifiedImageError, OSError) as exc:
        raise TileSetError(f"the painted atlas '{path}' cannot be read ({exc}): save it as "
                           "PNG") from None
    want = ts.atlas.shape[:2]
    if img.shape[:2] != want:
        raise TileSetError(f"the painted atlas '{path}' is {img.shape[1]}x{img.shape[0]} px but "
                           f"the manifest's atlas is {want[1]}x{want[0]}: paint over the "
                           "template's atlas.png without resizing it")
    return img
