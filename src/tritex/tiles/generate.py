"""Procedural tile sets: every signature a condition set needs, several variants each, shaded
into one atlas with gutters (paper sections 4.2 and 4.3)."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import ParameterError, check_range
from .atlas import EdgePrefilter, apron_px, hexagonal_taps, layout_atlas, render_atlas
from .conditions import ConditionSet
from .frames import CORNERS
from .limits import (
    PERLIN_FREQUENCY_RANGE,
    PERLIN_OCTAVES_RANGE,
    WORLEY_DENSITY_RANGE,
    check_tile_params,
)
from .options import BandOptions, PrefilterOptions, TileOptions
from .presets import DEFAULT_PRESET, get_preset, preset_kind
from .ramps import Ramp
from .tileset import TileSet
from .worley import WorleyStyle, WorleyTexture


def generate_tileset(
    kind: str | None = None,
    preset: str | None = None,
    *,
    conditions=2,
    materials=None,
    variants: int = 1,
    tile_size: int = 256,
    gutter: int | None = None,
    seed: int = 0,
    options: TileOptions | None = None,
    **style,
) -> TileSet:
    """Generate a complete procedural tile set.

    Parameters
    ----------
    kind : {"worley", "perlin"}, optional
        The field; taken from ``preset`` when omitted (default ``"worley"``).
    preset : str, optional
        A name from :data:`tritex.tiles.presets.PRESETS` (default ``cells`` for Worley, ``fbm``
        for Perlin).
    conditions : int or ConditionSet
        Number of labels ``n`` (``n // 2`` oriented edge types, one symmetric if odd), per
        material when there are several; or a ready condition set.
    materials : None, int, sequence of str, or mapping of str to str
        Node materials: a count (the preset with its ramp's hue turned per material), names
        (likewise), or ``{name: preset}``. Tiles whose corners differ blend between the
        materials' fields inside the tile while every edge band and corner stays exact.
    variants : int
        Tiles per signature, 1 to ``limits.TILE_MAX_VARIANTS`` (the assignment picks among
        them).
    tile_size : int
        Tile edge length in pixels.
    gutter : int, optional
        Pixels around each tile holding the continuation of its content (default 8, fewer
        for tiles too small to leave room for 8).
    seed : int
    options : TileOptions, optional
        The knobs of every stage (default ``TileOptions()``).
    **style
        Overrides of the preset, each optional: ``density`` (float, Worley cells per tile),
        ``octaves`` (int, Perlin octaves), ``frequency`` (int, Perlin lattice subdivisions per
        tile edge at the first octave), ``ramp`` (Ramp, or a string as for
        :meth:`Ramp.parse`).

    Returns
    -------
    TileSet

    Raises
    ------
    ParameterError
        A parameter out of range; the message names it, its value and the range.
    """
    options = TileOptions() if options is None else options
    gutter = check_tile_params(tile_size, gutter, variants, seed, options.band)
    if kind is not None and kind not in DEFAULT_PRESET:
        raise ParameterError(f"parameter 'kind' - value '{kind}' is not one of worley, perlin")
    base = preset or DEFAULT_PRESET[kind or "worley"]
    overrides = _overrides(**style)
    cs, styles = _materials(conditions, materials, base, kind, overrides)
    bands = _bands(gutter, tile_size, options.band)
    outer = apron_px(tile_size, gutter)
    # The field must be defined over the apron and the filter's reach beyond it.
    reach = (outer + options.band.extra_px) / tile_size
    textures = [_texture(cs, st, bands, seed + 1000003 * (m + 1), tile_size, reach, options)
                for m, st in enumerate(styles)]
    sigs = np.repeat(cs.signatures(), variants, axis=0)
    mats = np.stack([cs.corner_materials(s) for s in sigs])
    shaders = [_tile_shader(textures, sig, mats[k], np.random.default_rng([seed, k]),
                            options.materials.blend_radius)
               for k, sig in enumerate(sigs)]
    atlas, layout = _render(shaders, tile_size, outer, options.prefilter)
    preset_names = base if materials is None else {
        name: _style_name(st) for name, st in zip(cs.materials, styles, strict=True)}
    generator = {"kind": kind or preset_kind(styles[0]), "preset": preset_names,
                 "variants": variants, "seed": seed, "styles": [_describe(st) for st in styles]}
    return TileSet(cs, atlas, layout.corners_px, sigs, mats, tile_size, gutter, generator)


def _bands(gutter: int, tile_size: int, band: BandOptions) -> tuple:
    """Band half-widths (tile units) along the middle of each edge and near its ends (the
    gutter is checked against ``band.max_band`` by :func:`check_tile_params`)."""
    return (gutter + band.extra_px) / tile_size, band.corner_px / tile_size


def _render(shaders, tile_size: int, outer: int, prefilter: PrefilterOptions):
    """The atlas (h, w, 3) uint8 of every tile shaded out to ``outer`` pixels, and its layout."""
    layout = layout_atlas(len(shaders), tile_size, outer)
    # Sharp features (cell borders, veins) alias differently in differently turned tiles:
    # prefilter every field alike, and more widely next to the edges, where bilinear lookups
    # on the two tiles' pixel grids must agree.
    taps = hexagonal_taps(prefilter.radius_px, prefilter.centre)
    edge = EdgePrefilter.gaussian(prefilter.radius_px, prefilter.edge_sigma_px,
                                  prefilter.edge_full_px, prefilter.edge_fade_px)
    atlas = render_atlas(layout, tile_size, outer, lambda k, pts: shaders[k](pts), taps, edge)
    return atlas, layout


def _overrides(density=None, octaves=None, frequency=None, ramp=None) -> dict:
    """The preset overrides given (not None), checked."""
    out = {}
    if density is not None:
        out["density"] = float(check_range("density", density, *WORLEY_DENSITY_RANGE))
    if octaves is not None:
        out["octaves"] = check_range("octaves", octaves, *PERLIN_OCTAVES_RANGE, integer=True)
    if frequency is not None:
        out["frequency"] = check_range("frequency", frequency, *PERLIN_FREQUENCY_RANGE,
                                       integer=True)
    if ramp is not None:
        out["ramp"] = ramp if isinstance(ramp, Ramp) else Ramp.parse(ramp)
    return out


def _apply(style, overrides: dict):
    fields = {f.name for f in dataclasses.fields(style)}
    bad = sorted(set(overrides) - fields - {"ramp"})
    if bad:
        raise ParameterError(
            f"parameter '{bad[0]}' does not apply to {preset_kind(style)} tiles"
        )
    return dataclasses.replace(style, **overrides)


def _materials(conditions, materials, base, kind, overrides):
    """The condition set and one style per material."""
    if isinstance(conditions, ConditionSet):
        if materials is not None:
            raise ParameterError(
                "parameter 'materials' - give materials through the ConditionSet, not both"
            )
        cs = conditions
        names = [base] * len(cs.materials)
    elif materials is None:
        cs = ConditionSet.from_count(conditions)
        names = [base]
    else:
        if isinstance(materials, dict):
            mat_names, names = list(materials), [materials[m] or base for m in materials]
        elif isinstance(materials, int) and not isinstance(materials, bool):
            mat_names, names = [f"m{i}" for i in range(materials)], [base] * materials
        else:
            mat_names = [str(m) for m in materials]
            names = [base] * len(mat_names)
        cs = ConditionSet.with_materials(mat_names, check_range(
            "conditions", conditions, 1, None, integer=True))
    styles = [_apply(get_preset(n, kind if not isinstance(materials, dict) else None),
                     overrides) for n in names]
    # Materials drawn with the same preset differ by the hue of their ramps.
    for m in range(len(styles)):
        if names.count(names[m]) > 1 and "ramp" not in overrides:
            turn = names[:m].count(names[m]) / names.count(names[m])
            styles[m] = dataclasses.replace(styles[m], ramp=styles[m].ramp.hue_shifted(turn))
    return cs, styles


def _texture(cs, style, band, seed, tile_size, reach, options: TileOptions):
    if isinstance(style, WorleyStyle):
        return WorleyTexture(cs, style, band, seed, tile_size, options)
    from .perlin import PerlinTexture

    return PerlinTexture(cs, style, band, seed, tile_size, reach, options)


def _tile_shader(textures, signature, corner_materials, rng, blend_radius: float):
    """One tile's shader: its material's, or a blend where its corners' materials differ."""
    present = sorted(set(corner_materials.tolist()))
    shaders = {m: textures[m].shader(signature, rng) for m in present}
    if len(present) == 1:
        return shaders[present[0]]

    def shade(points):
        w = material_weights(points, corner_materials, len(textures), blend_radius)
        out = np.zeros((len(points), 3))
        for m in present:
            out += w[:, m:m + 1] * shaders[m](points)
        return out

    return shade


def material_weights(points, corner_materials, n_materials: int,
                     blend_radius: float) -> np.ndarray:
    """Blend weights of each material at tile-space points.

    Each corner weighs ``(1 - (d / R)^2)^2`` at distance ``d < R`` from it, with ``R`` below
    the distance from any band point to the opposite corner: in an edge's band only the two
    corners of that edge count, so both tiles on the edge blend alike, and at a corner only its
    own material shows.

    Parameters
    ----------
    points : (k, 2) float
    corner_materials : (3,) int
    n_materials : int
    blend_radius : float
        ``R``, :attr:`MaterialOptions.blend_radius <tritex.tiles.options.MaterialOptions>`.

    Returns
    -------
    (k, n_materials) float64
        Rows sum to 1.
    """
    d = np.linalg.norm(np.asarray(points)[:, None, :] - CORNERS[None], axis=2)
    w = np.clip(1.0 - (d / blend_radius) ** 2, 0.0, None) ** 2
    out = np.zeros((len(d), n_materials))
    for c in range(3):
        out[:, corner_materials[c]] += w[:, c]
    return out / np.maximum(out.sum(axis=1, keepdims=True), 1e-300)


def _style_name(style) -> str:
    from .presets import PRESETS

    for name, st in PRESETS.items():
        if type(st) is type(style) and dataclasses.replace(st, ramp=style.ramp) == style:
            return name
    return preset_kind(style)


def _describe(style) -> dict:
    out = {"kind": preset_kind(style)}
    for f in dataclasses.fields(style):
        v = getattr(style, f.name)
        out[f.name] = [[p, list(c)] for p, c in v.stops] if isinstance(v, Ramp) else v
    return out
