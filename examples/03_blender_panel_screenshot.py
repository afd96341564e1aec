"""A screenshot of the add-on's panel in Blender's 3D view (``docs/images/blender-panel.png``).

    xvfb-run -s "-screen 0 1400x900x24" blender --factory-startup --enable-event-simulate \\
        --python examples/03_blender_panel_screenshot.py -- [OUT.png]

``bpy`` from PyPI has no user interface, so this runs in a full Blender (3.4 from Debian,
``apt-get install blender xvfb``, draws through Mesa under Xvfb). It writes the add-on with
this checkout's tritex, installs it the legacy way (``bl_info``) into a temporary script
folder, points it at ``.venv/bin/tritex``, imports spot, closes the splash (a simulated Esc),
opens the sidebar on the *tritex* tab (3.4 has no ``active_panel_category``: simulated
Ctrl+wheel over the tabs), and after a few redraws saves a screenshot of the window, cropped
(Pillow, from ``.venv``) to the 3D view, at interface scale 1.3; then quits.
Needs ``.venv`` (``make``) and ``../shared/data/meshes/spot.obj``.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

import bpy

REPO = Path(__file__).resolve().parents[1]
VENV = REPO / ".venv" / "bin"
SPOT = REPO.parent / "shared" / "data" / "meshes" / "spot.obj"
MODULE = "tritex_blender"
TURNS = 3  # Ctrl+wheel steps from the Item tab to tritex (Item, Tool, View, tritex)
UI_SCALE = 1.3  # a larger interface, so the panel reads at README width
ARGS = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
OUT = Path(ARGS[0]) if ARGS else REPO / "docs" / "images" / "blender-panel.png"
WORK = Path(tempfile.mkdtemp(prefix="tritex-panel-"))


def install() -> None:
    """Write the add-on with this checkout's tritex, install and enable it."""
    addon = WORK / f"{MODULE}.zip"
    subprocess.run([str(VENV / "tritex"), "blender-addon", "-o", str(addon)], check=True)
    # Keep the installed copy out of the user's own Blender folders.
    bpy.context.preferences.filepaths.script_directory = str(WORK)
    bpy.context.preferences.view.ui_scale = UI_SCALE
    os.makedirs(WORK / "addons", exist_ok=True)
    bpy.ops.preferences.addon_install(filepath=str(addon), target="PREFS")
    bpy.ops.preferences.addon_enable(module=MODULE)
    bpy.context.preferences.addons[MODULE].preferences.executable = str(VENV / "tritex")


def scene() -> None:
    """Spot, selected and active, in place of the default cube."""
    for obj in list(bpy.data.objects):
        if obj.type == "MESH":
            bpy.data.objects.remove(obj)
    if hasattr(bpy.ops.wm, "obj_import"):
        bpy.ops.wm.obj_import(filepath=str(SPOT), forward_axis="NEGATIVE_Z", up_axis="Y")
    else:
        bpy.ops.import_scene.obj(filepath=str(SPOT))
    spot = bpy.context.selected_objects[0]
    bpy.context.view_layer.objects.active = spot
    spot.select_set(True)


def view3d():
    """The 3D view's area, space and sidebar region of the main window."""
    window = bpy.context.window_manager.windows[0]
    area = max((a for a in window.screen.areas if a.type == "VIEW_3D"),
               key=lambda a: a.width * a.height)
    region = next(r for r in area.regions if r.type == "UI")
    return window, area, area.spaces.active, region


def open_panel() -> None:
    window, area, space, region = view3d()
    space.show_region_ui = True
    if hasattr(space, "show_region_toolbar"):
        space.show_region_toolbar = True
    if hasattr(region, "active_panel_category"):
        region.active_panel_category = "tritex"
    main = next(r for r in area.regions if r.type == "WINDOW")
    with bpy.context.temp_override(window=window, area=area, region=main):
        bpy.ops.view3d.view_selected()
    area.tag_redraw()


STEPS = {"n": 0}


def simulate(window, kind: str, x: int, y: int, **keys) -> None:
    """An input event (needs ``--enable-event-simulate``): Blender 3.4's sidebar has no
    ``active_panel_category`` to set, so Ctrl+wheel over it turns the tabs, as a user would."""
    window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=x, y=y)
    window.event_simulate(type=kind, value="PRESS", x=x, y=y, **keys)


def step():
    """Called by a timer: close the splash, open the panel on its tab, wait some redraws,
    take the picture, quit."""
    STEPS["n"] += 1
    window, area, space, region = view3d()
    n = STEPS["n"]
    if n == 1:
        if not bpy.app.use_event_simulate:
            print("run Blender with --enable-event-simulate (see this script's docstring)")
            bpy.ops.wm.quit_blender()
            return None
        simulate(window, "ESC", window.width // 2, window.height // 2)
        open_panel()
        return 0.5
    if n == 2 and not hasattr(region, "active_panel_category"):
        # Over the tab strip near the bottom, clear of any button (Ctrl+wheel on a field
        # would change its value instead).
        x, y = region.x + region.width - 6, region.y + 40
        for _ in range(TURNS):
            simulate(window, "WHEELDOWNMOUSE", x, y, ctrl=True)
        return 0.5
    if n < 6:
        area.tag_redraw()
        return 0.5
    shot = WORK / "window.png"
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.screen.screenshot(filepath=str(shot))
    crop(shot, window, area)
    bpy.ops.wm.quit_blender()
    return None


def crop(shot: Path, window, area) -> None:
    """Cut the 3D view out of the window's picture (Blender's y runs up, the image's down)."""
    sys.path.extend(str(p) for p in (REPO / ".venv" / "lib").glob("python*/site-packages"))
    from PIL import Image

    image = Image.open(shot).convert("RGB")
    top = window.height - (area.y + area.height)
    box = (area.x, top, area.x + area.width, top + area.height)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    image.crop(box).save(OUT, optimize=True)
    print(f"tritex panel screenshot: {OUT} ({box})")


install()
scene()
bpy.app.timers.register(step, first_interval=1.0)
