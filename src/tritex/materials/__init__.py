"""Node materials (paper section 2.3, Figure 5): where each texture appears on the surface.

Material probabilities per input vertex come from the mesh's vertex colours, an array file or
a rule over height, slope and curvature; the assignment samples each texture vertex's material
from them, and tiles whose corners differ make the transition.
"""

from .agreement import material_agreement
from .maps import MATERIAL_MODES, MaterialMap, material_probabilities, texture_vertex_materials
from .rule import MaterialRule, parse_material_rule

__all__ = [
    "MATERIAL_MODES",
    "MaterialMap",
    "MaterialRule",
    "material_agreement",
    "material_probabilities",
    "parse_material_rule",
    "texture_vertex_materials",
]
