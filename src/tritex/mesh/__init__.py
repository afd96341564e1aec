"""Loading, validation and repair of input meshes, and points on them."""

from .load import load_mesh
from .mesh import Mesh
from .repair import mesh_from_arrays
from .surface_point import SurfacePoint

__all__ = ["Mesh", "SurfacePoint", "load_mesh", "mesh_from_arrays"]
