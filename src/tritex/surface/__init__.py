"""Surface stages: the texture mesh, geodesic edges, the overlay cut, patches and their UVs."""

from .texture_mesh import TextureMesh, texture_mesh

__all__ = ["TextureMesh", "texture_mesh"]
