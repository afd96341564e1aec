"""The tiling loop: geodesics, cut and UV of a texture mesh, repaired and relaxed until it tiles
(`loop`), and other draws of the texture mesh where one does not (`draws`)."""

from .draws import TiledSurface, tiled_surface
from .loop import Tiling, tile_surface

__all__ = ["TiledSurface", "Tiling", "tiled_surface", "tile_surface"]
