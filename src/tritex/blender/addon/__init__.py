"""tritex for Blender: texture the selected meshes with the tritex command line.

Installs as a Blender 4.2+ extension (``blender_manifest.toml``) or as a legacy add-on
(``bl_info``); module ``tritex_blender``. Written by ``tritex blender-addon -o FILE.zip``.
"""

import bpy

from . import operators, props, ui

bl_info = {
    "name": "tritex",
    "author": "tritex",
    "version": (0, 1, 0),
    "blender": (4, 2, 0),
    "location": "View3D > Sidebar > tritex",
    "description": "Seamless, non-periodic triangular tiles on any mesh (runs tritex)",
    "category": "Material",
}

CLASSES = (props.TritexPreferences, props.TritexSettings, *operators.CLASSES, *ui.CLASSES)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.tritex = bpy.props.PointerProperty(type=props.TritexSettings)
    ui.register()


def unregister():
    ui.unregister()
    del bpy.types.Scene.tritex
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
