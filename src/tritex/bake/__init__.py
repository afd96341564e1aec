"""Baking into the user's own UV layout (issue 26): tile an internal copy of the mesh, then
paint each texel of the user's UVs with the tiled texture at its surface point, the mesh and
its file otherwise untouched."""

from .bake import BakeResult, bake
from .look import Look
from .options import BakeOptions
from .user_mesh import UserMesh, arrays_user_mesh, read_user_mesh

__all__ = ["BakeOptions", "BakeResult", "Look", "UserMesh", "arrays_user_mesh", "bake",
           "read_user_mesh"]
