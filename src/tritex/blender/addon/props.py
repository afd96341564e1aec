"""The add-on's preferences (where ``tritex`` is) and the panel's settings (per scene)."""

import bpy

from . import runner

#: The modes the add-on offers: BAKE only when the executable has ``tritex bake``. Module-level
#: lists, as Blender needs the item strings of a dynamic enum to stay alive.
CUT_ITEMS = [("CUT", "Textured copy", "Add a textured copy of the object (tritex texture)")]
ALL_ITEMS = CUT_ITEMS + [
    ("BAKE", "Bake onto UVs", "Bake the texture onto the object's own UVs (tritex bake) and "
     "show it through a Principled BSDF; the mesh is not changed"),
]


class TritexPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    executable: bpy.props.StringProperty(
        name="tritex executable", subtype="FILE_PATH", default="",
        description="Path of the tritex command line; empty: the 'tritex' found on PATH",
    )

    def draw(self, context):
        layout = self.layout
        layout.prop(self, "executable")
        try:
            layout.label(text=f"Using {runner.find_executable(self.executable)}", icon="CHECKMARK")
        except runner.RunError as exc:
            layout.label(text=str(exc), icon="ERROR")


def preferences(context=None) -> TritexPreferences:
    return (context or bpy.context).preferences.addons[__package__].preferences


def executable(context=None) -> str:
    """The tritex executable the preferences name (or PATH's); raises runner.RunError."""
    return runner.find_executable(preferences(context).executable)


def can_bake(context=None) -> bool:
    """Whether the executable offers ``tritex bake``."""
    try:
        return runner.offers(executable(context), "bake")
    except runner.RunError:
        return False


def mode_items(self, context):
    return ALL_ITEMS if can_bake(context) else CUT_ITEMS


def _options(cls):
    """The texturing options, shared by the operator and the panel's settings."""
    cls.__annotations__.update(
        scale=bpy.props.FloatProperty(
            name="Scale", default=0.03, min=0.0, soft_min=0.005, soft_max=0.2, precision=3,
            description="Tile edge as a fraction of the bounding-box diagonal"),
        tiles=bpy.props.StringProperty(
            name="Tiles", default="cells",
            description="A preset (cells, scales, stone, cracks, fbm, turbulence, marble, lava,"
                        " worley, perlin) or a tile-set folder"),
        conditions=bpy.props.IntProperty(
            name="Conditions", default=2, min=1, max=12,
            description="Boundary-condition labels of generated tiles"),
        seed=bpy.props.IntProperty(name="Seed", default=0, min=0, description="Random seed"),
        size=bpy.props.IntProperty(
            name="Size", default=0, min=0, max=16384,
            description="Pixels: the tile edge for a copy, the baked image's edge for a bake "
                        "(0: tritex's default)"),
    )
    return cls


@_options
class TritexSettings(bpy.types.PropertyGroup):
    """The panel's values, kept with the scene."""

    __annotations__ = {}


OPTION_NAMES = ("scale", "tiles", "conditions", "seed", "size")
