"""Tiles: boundary conditions, assignment, procedural tile sets, atlas and tile-set files.

    cs = ConditionSet.from_count(2)                 # E and Ē: 4 signatures
    ts = generate_tileset("worley", "cells", conditions=2, variants=2, seed=0)
    ts = generate_tileset("worley", options=TileOptions(worley=WorleyOptions(packing=0.6)))
    ts.save("cells/")                               # tileset.json + atlas.png
    ts = tileset_from_image("gravel.png", conditions=4, variants=2)   # from a photo
    ts = tileset_from_images({"forest": "grass.png", "ground": "gravel.png"}, conditions=1)
    a = assign(texture_mesh, ts, seed=0)            # tile and rotation per triangle
    uv = ts.atlas_uv(a.tile[f], a.rotation[f], corners_in_tile_space)
"""

from .assign import Assignment, assign, check_complete
from .conditions import ConditionSet, EdgeType, canonical
from .exemplar import tileset_from_image
from .exemplar_materials import tileset_from_images
from .generate import generate_tileset
from .options import TileOptions
from .presets import PRESETS
from .ramps import Ramp
from .tileset import TileSet
from .tileset_io import load_tileset, save_tileset

__all__ = [
    "Assignment",
    "ConditionSet",
    "EdgeType",
    "PRESETS",
    "Ramp",
    "TileOptions",
    "TileSet",
    "assign",
    "canonical",
    "check_complete",
    "generate_tileset",
    "load_tileset",
    "save_tileset",
    "tileset_from_image",
    "tileset_from_images",
]
