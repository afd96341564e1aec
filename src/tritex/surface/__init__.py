"""Surface stages: the texture mesh, geodesic edges, the overlay cut, patches and their UVs."""

from .texture_mesh import TextureMesh, texture_mesh
from .tiling import Tiling, tile_surface

__all__ = ["TextureMesh", "Tiling", "texture_mesh", "tile_surface"]
