"""Surface stages: the texture mesh, the cut along geodesic edges, per-patch UVs, and the tiling
loop that joins them."""

from .texture_mesh import TextureMesh, texture_mesh
from .tiling import Tiling, tile_surface

__all__ = ["TextureMesh", "Tiling", "texture_mesh", "tile_surface"]
