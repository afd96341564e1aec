"""The knobs of tile synthesis, one frozen dataclass per stage, grouped in :class:`TileOptions`.

Every public generator takes ``options: TileOptions | None`` (None: the defaults) and hands each
step the piece it reads. Limits of the public parameters (tile size, gutter, conditions) are not
knobs: they live in :mod:`tritex.tiles.limits`. What the defaults were measured against is in
``docs/decisions.md`` (tiles).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..options_fields import CheckedOptions, knob, stage


@dataclass(frozen=True)
class BandOptions(CheckedOptions):
    """Each edge's band: the pixels that must match exactly in every tile on that edge."""

    # Pixels beyond the gutter the band covers: the reach of bilinear lookups and the prefilter.
    extra_px: float = knob(3.0, 2.0, 8.0)
    # Band half-width near the corners (pixels): what lookups 2 px either side of an edge read;
    # beyond it corner gutters hold the tile's own continuation.
    corner_px: float = knob(5.0, 2.0, 12.0)
    # Length (tile units) from each corner along which the band is narrowed to corner_px, so
    # that corner configurations, which repeat every 60 degrees, stay small.
    taper: float = knob(0.3, 0.1, 0.45)
    # The band (gutter + extra_px) is at most this fraction of the tile edge; it bounds the gutter.
    max_band: float = knob(0.15, 0.05, 0.2)


@dataclass(frozen=True)
class PrefilterOptions(CheckedOptions):
    """The prefilter of procedural atlases (:mod:`tritex.tiles.atlas`): sharp features alias
    differently in differently turned tiles, so every field is filtered alike."""

    # Radius (pixels) of the hexagon of the 7-tap filter: centre and six taps.
    radius_px: float = knob(1.0, 0.25, 2.0)
    # Weight of the centre tap.
    centre: float = knob(0.25, 0.0, 1.0)
    # Next to the edges a Gaussian of this sigma (pixels) on two hexagonal rings (reach 2 px) ...
    edge_sigma_px: float = knob(1.0, 0.25, 2.0)
    # ... within this distance of an edge (pixels, either side) ...
    edge_full_px: float = knob(1.5, 0.0, 4.0)
    # ... fading back to the 7 taps over this many more pixels.
    edge_fade_px: float = knob(1.5, 0.0, 4.0)


@dataclass(frozen=True)
class WorleyOptions(CheckedOptions):
    """Worley cells (:mod:`tritex.tiles.worley`): a Poisson-disk process of seeds per tile."""

    # Poisson-disk distance r = sqrt(packing * area / n) for n cells per tile.
    packing: float = knob(0.7, 0.1, 0.9)
    # Dart-throwing candidates per r^2 of area.
    candidates_per_area: int = knob(20, 1, 1000)
    # Strips reach this many r beyond the band.
    strip_reach: float = knob(1.0, 0.5, 3.0)
    # Cell borders fade over at least this many pixels (sharper ones alias).
    min_soft_px: float = knob(4.5, 1.0, 16.0)
    # Band sample spacing of the keep-out checks, as a fraction of r.
    band_sample_rel: float = knob(0.06, 0.01, 0.25)


@dataclass(frozen=True)
class PerlinOptions(CheckedOptions):
    """Perlin-type noise on the triangular lattice (:mod:`tritex.tiles.perlin`)."""

    # Kernel radius over the lattice triangle's height: above 2/3 every point feels a node;
    # below 1 the coarse octaves' nodes next to a corner stay free (no star there).
    kernel: float = knob(0.8, 0.67, 1.0)
    # Octaves with a lattice finer than this (pixels) are dropped: they would only alias.
    min_spacing_px: float = knob(6.0, 1.0, 64.0)
    # Brings one octave's standard deviation to about 1.
    scale: float = knob(21.5, 1.0, 100.0)
    # Ridge modes take |x| as sqrt(x^2 + s^2) - s: no crease.
    abs_softness: float = knob(0.08, 0.001, 0.5)
    # Ridge modes follow this level of the sum, not its zeros.
    ridge_level: float = knob(0.3, -1.0, 1.0)


@dataclass(frozen=True)
class MaterialOptions(CheckedOptions):
    """Tiles whose corners carry different materials (procedural blends, photo transitions)."""

    # Procedural blend: each corner weighs (1 - (d / R)^2)^2 within R of it; R exceeds the
    # centroid's distance 1/sqrt(3) and stays below sqrt(3)/2 - band.max_band.
    blend_radius: float = knob(0.7, 0.58, 0.86)
    # Photo strips between two materials change photo along a minimum-error seam within this
    # half-width (tile units) of the strip's midpoint ...
    transition_window: float = knob(0.15, 0.0, 0.3)
    # ... over rows within this distance of the edge (beyond, the seam keeps its last column).
    transition_reach: float = knob(0.3, 0.05, 0.5)
    # Within this radius (tile units) of a corner only sources of that corner's photo show.
    corner_disk: float = knob(0.3, 0.05, 0.45)


@dataclass(frozen=True)
class PhotoOptions(CheckedOptions):
    """Photo tiles (:mod:`tritex.tiles.exemplar`): strips and interiors cut from one photo."""

    # Gaussian sigma (tile pixels) the photo is smoothed by before it is sampled ...
    smooth_px: float = knob(0.6, 0.0, 4.0)
    # ... and within soft_core_px of every edge (blending back over soft_ramp_px): bilinear
    # lookups on the two tiles' turned pixel grids must agree, which pixel-scale detail breaks.
    band_smooth_px: float = knob(1.4, 0.0, 4.0)
    soft_core_px: float = knob(3.5, 0.0, 16.0)
    soft_ramp_px: float = knob(4.0, 0.5, 16.0)
    # Near a corner the band narrows linearly to nothing: band.corner_px wide at this distance
    # (tile units) from the corner ...
    corner_ramp: float = knob(0.1, 0.02, 0.3)
    # ... and never wider than a cone of this half-angle, so two bands meeting at 60 degrees
    # never overlap.
    corner_cone_deg: float = knob(25.0, 5.0, 29.0)
    # Within this radius (tile units) of a corner the third edge's source may not appear.
    corner_disk: float = knob(0.12, 0.0, 0.3)
    # The two edge sources ending at a corner stay within a cone of twice the band's angle, at
    # most this many degrees: the wedge between shows the interior (no pinwheel at vertices).
    corner_reach_max_deg: float = knob(28.0, 5.0, 30.0)
    # Radius (tile pixels) of the local mean and detail that score candidate strip ends.
    corner_smooth_px: float = knob(4.0, 0.5, 32.0)
    # Random placements scored per interior source.
    interior_candidates: int = knob(64, 1, 4096)
    # A tile's interior source is forced within this radius (tile units) of its centroid.
    centre_disk: float = knob(0.07, 0.0, 0.2)
    # Interior sources per tile (the centre one and free ones).
    interior_sources: int = knob(2, 1, 8)
    # Alpha-expansion passes of the graph cut.
    cut_cycles: int = knob(2, 0, 16)
    # Cost per cut pixel pair (colour units 0-1): shortens seams.
    seam_penalty: float = knob(0.002, 0.0, 1.0)
    # Every band keeps at least this many pixels either side of its edge up to the corner
    # (bilinear reach 1 px off the edge); where a corner's two bands overlap, the corner colour.
    corner_core_px: float = knob(2.5, 1.0, 8.0)
    # The corner colour's pull fades over this many pixels along the edge ...
    corner_fade_px: float = knob(7.0, 0.5, 32.0)
    # ... and this many away from the edge, into the tile.
    corner_side_px: float = knob(2.0, 0.5, 16.0)
    # Seams inside a strip (symmetric strips, strips between materials) blend over this
    # half-width (tile pixels): a hard step would read differently on the two turned grids.
    seam_feather_px: float = knob(4.0, 0.0, 16.0)


@dataclass(frozen=True)
class TemplateOptions(CheckedOptions):
    """Painted templates (:mod:`tritex.tiles.template`)."""

    # Bands are pre-filled this grey (0-255) without a photo.
    grey: int = knob(128, 0, 255)
    # A painting passes when every edge pair that may meet agrees within this mean ...
    mean_error: float = knob(0.5, 0.0, 255.0)
    # ... and this largest difference (0-255, the outside checker's limits).
    max_error: float = knob(3.0, 0.0, 255.0)
    # --fix blends the shared strip back into the painting over this many pixels past the band.
    blend_px: float = knob(4.0, 0.5, 32.0)
    # Pairs are compared this many pixels either side of the edge ...
    check_px: int = knob(2, 1, 16)
    # ... from this fraction of the edge to 1 minus it.
    check_t: float = knob(0.1, 0.0, 0.45)
    # --fix pulls each shared strip's ends to the corner colour by an additive bump of this
    # radius (tile units): the level moves, the painted detail stays.
    corner_bump: float = knob(0.06, 0.01, 0.3)


@dataclass(frozen=True)
class TileOptions(CheckedOptions):
    """Every knob of tile synthesis, by stage (``band.extra_px``, ``worley.packing``, ...).

    Raises
    ------
    ParameterError
        A knob out of its range, or knobs of two stages that do not fit together.
    """

    band: BandOptions = stage(BandOptions)
    prefilter: PrefilterOptions = stage(PrefilterOptions)
    worley: WorleyOptions = stage(WorleyOptions)
    perlin: PerlinOptions = stage(PerlinOptions)
    materials: MaterialOptions = stage(MaterialOptions)
    photo: PhotoOptions = stage(PhotoOptions)
    template: TemplateOptions = stage(TemplateOptions)

    def __post_init__(self):
        super().__post_init__()
        # The edge filter (reach 2 px) weighs only band pixels.
        reach = self.prefilter.edge_full_px + self.prefilter.edge_fade_px + 2.0
        if reach > self.band.corner_px:
            raise ParameterError(
                f"parameter 'PrefilterOptions.edge_full_px' - value "
                f"'{self.prefilter.edge_full_px}' with edge_fade_px "
                f"{self.prefilter.edge_fade_px} reaches {reach} px, beyond "
                f"BandOptions.corner_px {self.band.corner_px}")
        # In an edge's band only that edge's two corners may weigh in a material blend.
        top = float(np.sqrt(3.0) / 2.0) - self.band.max_band
        if not 1.0 / np.sqrt(3.0) < self.materials.blend_radius < top:
            raise ParameterError(
                f"parameter 'MaterialOptions.blend_radius' - value "
                f"'{self.materials.blend_radius}' is outside the range of "
                f"{1.0 / np.sqrt(3.0):.3f}-{top:.3f} (sqrt(3)/2 - BandOptions.max_band)")


__all__ = ["BandOptions", "MaterialOptions", "PerlinOptions", "PhotoOptions", "PrefilterOptions",
           "TemplateOptions", "TileOptions", "WorleyOptions"]
