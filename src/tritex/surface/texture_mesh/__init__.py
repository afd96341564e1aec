"""The texture mesh (shared/DESIGN.md section 1, step 2): build by remeshing, boundary loops
resampled and slid, density next to outlines, edge lengths evened, regularisation steps, and the
refinements the tiling asks for (thin parts, cut-off tips)."""

from .build import resolve_edge_length, texture_mesh
from .options import TextureMeshOptions
from .remesh import refine_cut_off_tips, refine_thin_parts_near
from .triangulation import TextureMesh, apart_from_vertices

__all__ = ["TextureMesh", "TextureMeshOptions", "apart_from_vertices", "refine_cut_off_tips",
           "refine_thin_parts_near", "resolve_edge_length", "texture_mesh"]
