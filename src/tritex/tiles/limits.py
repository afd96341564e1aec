"""Limits of the public parameters of tile sets (not knobs: see :mod:`tritex.tiles.options`),
and the check every generator makes of them."""

from __future__ import annotations

from ..errors import ParameterError, check_range
from .options import BandOptions

TILE_SIZE_RANGE = (16, 4096)  # tile edge length in atlas pixels
TILE_GUTTER_RANGE = (2, 64)  # the outside checker samples 2 px past each edge
TILE_GUTTER_DEFAULT = 8  # keeps mip levels 1-2 seamless at 256 px tiles
TILE_MAX_CONDITIONS = 16  # labels in all; tiles needed grow as n^3 / 3 (176 at n = 8)
TILE_MAX_MATERIALS = 8
TILE_MAX_VARIANTS = 16
WORLEY_DENSITY_RANGE = (2, 400)  # cells per tile
PERLIN_OCTAVES_RANGE = (1, 8)
PERLIN_FREQUENCY_RANGE = (4, 64)
PHOTO_MIN_PX = 128  # shortest side of a usable photo


def check_tile_params(tile_size: int, gutter, variants: int, seed: int,
                      band: BandOptions) -> int:
    """Check the parameters every tile set has; return the gutter (its default narrowed to
    what ``band.max_band`` leaves room for in small tiles).

    Raises
    ------
    ParameterError
    """
    check_range("tile_size", tile_size, *TILE_SIZE_RANGE, integer=True)
    if gutter is None:
        room = int(band.max_band * tile_size - band.extra_px)
        gutter = max(TILE_GUTTER_RANGE[0], min(TILE_GUTTER_DEFAULT, room))
    check_range("gutter", gutter, *TILE_GUTTER_RANGE, integer=True)
    check_range("variants", variants, 1, TILE_MAX_VARIANTS, integer=True)
    check_range("seed", seed, 0, 2**63 - 1, integer=True)
    if (gutter + band.extra_px) / tile_size > band.max_band:
        top = max(int(band.max_band * tile_size - band.extra_px), 0)
        raise ParameterError(
            f"parameter 'gutter' - value '{gutter}' is outside the range of "
            f"{TILE_GUTTER_RANGE[0]}-{top} for {tile_size}-pixel tiles; use a larger tile size"
        )
    return gutter
