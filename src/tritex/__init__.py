"""tritex: seamless, non-periodic pattern-based texturing of arbitrary triangle meshes.

The public API (shared/DESIGN.md, section 7)::

    mesh = tritex.load_mesh("bunny.obj")
    tm = tritex.texture_mesh(mesh, scale=0.03)
    tiling = tritex.tile_surface(mesh, tm)
    tiled = tritex.tiled_surface(mesh, scale=0.03)  # both, drawn again where a draw fails
    result = tritex.texture("bunny.obj", "cells", scale=0.03)   # the whole job
    result.save("bunny.glb"); result.render("bunny.png"); result.report
    baked = tritex.bake("spot.obj", "cells", size=1024)        # into the mesh's own UVs
    baked.save("spot-baked.glb")
"""

from ._version import __version__
from .bake import BakeOptions, BakeResult, bake
from .errors import MeshError, ParameterError, TileSetError, TilingError, TritexError
from .mesh import Mesh, SurfacePoint, load_mesh, mesh_from_arrays
from .options import Options
from .pipeline import Result, texture
from .surface import TextureMesh, Tiling, texture_mesh, tile_surface
from .surface.cut.options import CutOptions, GeodesicOptions
from .surface.texture_mesh.options import TextureMeshOptions
from .surface.tiling.draws import TiledSurface, tiled_surface
from .surface.tiling.options import SurfaceOptions, TilingOptions
from .surface.uv.options import MipsOptions, UVOptions
from .tiles import (
    Assignment,
    ConditionSet,
    TileSet,
    assign,
    generate_tileset,
    load_tileset,
    save_tileset,
)

__all__ = [
    "__version__",
    "Assignment",
    "BakeOptions",
    "BakeResult",
    "ConditionSet",
    "CutOptions",
    "GeodesicOptions",
    "MipsOptions",
    "Options",
    "SurfaceOptions",
    "TextureMeshOptions",
    "TilingOptions",
    "UVOptions",
    "TileSet",
    "assign",
    "bake",
    "generate_tileset",
    "load_tileset",
    "save_tileset",
    "Mesh",
    "MeshError",
    "Result",
    "ParameterError",
    "SurfacePoint",
    "TextureMesh",
    "TileSetError",
    "TiledSurface",
    "Tiling",
    "TilingError",
    "TritexError",
    "load_mesh",
    "mesh_from_arrays",
    "texture",
    "texture_mesh",
    "tile_surface",
    "tiled_surface",
]
