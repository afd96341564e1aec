"""The Blender add-on from a script: install it, texture spot both ways, render the result.

    .venv/bin/python examples/02_blender_addon.py [OUT.png]

Runs Blender as a Python module (``bpy`` from PyPI, headless, with its user folders in a
temporary directory): installs the zip ``tritex blender-addon`` writes, imports spot, calls
``bpy.ops.tritex.texture(mode='CUT')`` (a textured copy beside the original) and, when this
tritex has ``tritex bake``, ``mode='BAKE'`` (the texture on spot's own UVs), then renders the
three with Cycles on the CPU (default ``docs/images/blender-addon.png``). Headless Blender
draws no user interface, so the picture shows what the panel's buttons make, not the panel.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="tritex-blender-"))

import bpy  # noqa: E402 - after the user folders are set

from tritex.blender import ADDON_MODULE, write_addon  # noqa: E402

REPO = Path(__file__).resolve().parents[1]


def install(folder: Path) -> None:
    """Install and enable the add-on, pointing it at this environment's tritex."""
    addon = write_addon(folder / "tritex_blender.zip")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.preferences.addon_install(filepath=str(addon))
    bpy.ops.preferences.addon_enable(module=ADDON_MODULE)
    prefs = bpy.context.preferences.addons[ADDON_MODULE].preferences
    prefs.executable = str(Path(sys.executable).with_name("tritex"))


def textured_spots() -> list:
    """Spot as imported, its CUT copy, and (if tritex bakes) a baked duplicate, in a row."""
    # the shared spot has UVs to bake into (data/spot.obj has none)
    bpy.ops.wm.obj_import(filepath=str(REPO.parent / "shared" / "data" / "meshes" / "spot.obj"))
    spot = bpy.context.view_layer.objects.active
    bpy.ops.tritex.texture(mode="CUT", scale=0.03, tiles="cells", seed=0)
    row = [spot, bpy.data.objects[f"{spot.name}.tritex"]]
    if _offers_bake():
        baked = spot.copy()
        baked.data = spot.data.copy()
        baked.name = "spot baked"
        bpy.context.collection.objects.link(baked)
        for obj in bpy.context.view_layer.objects:
            obj.select_set(obj == baked)
        bpy.context.view_layer.objects.active = baked
        bpy.ops.tritex.texture(mode="BAKE", scale=0.03, tiles="cells", seed=0, size=1024)
        row.append(baked)
    for i, obj in enumerate(row):
        obj.location = (1.25 * (i - (len(row) - 1) / 2), 0.0, 0.0)
        obj.rotation_euler.z = 2.5  # three-quarters, head towards the camera
        obj.data.shade_smooth()  # for the picture only, after tritex has read the mesh
    return row


def _offers_bake() -> bool:
    module = sys.modules[f"{ADDON_MODULE}.props"]
    return module.can_bake(bpy.context)


def render(out: Path, count: int) -> None:
    """Cycles on the CPU, a camera in front of the row, a sun and a grey world."""
    scene = bpy.context.scene
    cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(cam)
    cam.location = (0.0, -8.5, 0.9)
    cam.rotation_euler = (1.49, 0.0, 0.0)
    cam.data.lens = 50
    scene.camera = cam
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 3.0
    sun.rotation_euler = (0.7, 0.3, -0.5)
    scene.collection.objects.link(sun)
    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.6, 0.6, 0.62, 1)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.6
    scene.world = world
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 32
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 300 * count, 360
    scene.render.filepath = str(out)
    bpy.ops.render.render(write_still=True)


def main(argv) -> None:
    out = Path(argv[0]) if argv else REPO / "docs" / "images" / "blender-addon.png"
    with tempfile.TemporaryDirectory() as tmp:
        install(Path(tmp))
        row = textured_spots()
        render(out.resolve(), len(row))
    print(f"wrote {out}: {', '.join(o.name for o in row)}")


if __name__ == "__main__":
    main(sys.argv[1:])
