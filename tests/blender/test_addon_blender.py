"""The add-on in Blender (``bpy`` from PyPI, headless): installed from the zip both ways,
``bpy.ops.tritex.texture`` on spot in CUT and BAKE modes, and failures that leave the scene
as it was. One Blender session for the module; the operator's synchronous path (execute) is
what runs headless, the modal one needs a window."""

import numpy as np
import pytest

from tests.blender.conftest import ADDON, fake_tritex, tritex_executable
from tests.conftest import shared_mesh_path
from tritex.blender import write_addon

KINDS = ("objects", "meshes", "materials", "images")
FAST = {"scale": 0.08, "size": 64}  # spot at a coarse scale, small tiles: a few seconds


@pytest.fixture(scope="module")
def bpy(tmp_path_factory):
    import bpy

    addon_zip = write_addon(tmp_path_factory.mktemp("addon") / "tritex_blender.zip")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    assert bpy.ops.preferences.addon_install(filepath=str(addon_zip)) == {"FINISHED"}
    assert bpy.ops.preferences.addon_enable(module=ADDON) == {"FINISHED"}
    bpy.addon_zip = addon_zip
    yield bpy
    bpy.ops.preferences.addon_disable(module=ADDON)


@pytest.fixture
def prefs(bpy):
    prefs = bpy.context.preferences.addons[ADDON].preferences
    prefs.executable = str(tritex_executable())
    return prefs


@pytest.fixture
def spot(bpy, prefs):
    """An empty file with spot alone, selected and active, moved off the origin."""
    for kind in KINDS:
        collection = getattr(bpy.data, kind)
        for block in list(collection):
            collection.remove(block)
    bpy.ops.wm.obj_import(filepath=str(shared_mesh_path("spot")))
    obj = bpy.context.view_layer.objects.active
    obj.location = (1.0, 2.0, 3.0)
    obj.rotation_euler = (0.3, 0.0, 1.0)
    bpy.context.view_layer.update()
    return obj


def contents(bpy):
    return {kind: sorted(b.name for b in getattr(bpy.data, kind)) for kind in KINDS}


def mesh_arrays(mesh):
    co = np.zeros(3 * len(mesh.vertices))
    mesh.vertices.foreach_get("co", co)
    uv = np.zeros(2 * len(mesh.loops))
    if mesh.uv_layers:
        mesh.uv_layers.active.data.foreach_get("uv", uv)
    return co, uv, [m.name if m else None for m in mesh.materials]


def base_color_image(material):
    """The image feeding the material's Principled BSDF Base Color."""
    bsdf = next(n for n in material.node_tree.nodes if n.type == "BSDF_PRINCIPLED")
    (link,) = bsdf.inputs["Base Color"].links
    assert link.from_node.type == "TEX_IMAGE"
    return link.from_node.image


def world_box(obj):
    from mathutils import Vector

    points = np.array([tuple(obj.matrix_world @ Vector(c)) for c in obj.bound_box])
    return points.min(0), points.max(0)


def test_cut_adds_a_textured_copy_in_place(bpy, spot):
    source = mesh_arrays(spot.data)
    assert bpy.ops.tritex.texture(mode="CUT", **FAST) == {"FINISHED"}
    copy = bpy.data.objects["spot.tritex"]
    assert len(copy.data.polygons) > len(spot.data.polygons)
    (material,) = copy.data.materials
    image = base_color_image(material)
    assert image.packed_file is not None and min(image.size) > 64
    pixels = np.array(image.pixels[:]).reshape(-1, 4)
    assert pixels[:, :3].std() > 0.02  # a texture, not a flat colour
    lo, hi = world_box(spot)
    lo2, hi2 = world_box(copy)
    tol = 1e-3 * np.linalg.norm(hi - lo)  # the cut keeps every point on the surface
    assert np.allclose(lo, lo2, atol=tol) and np.allclose(hi, hi2, atol=tol)
    assert np.allclose(np.array(copy.matrix_world), np.array(spot.matrix_world), atol=1e-6)
    assert copy.rotation_mode == spot.rotation_mode
    assert np.allclose(copy.rotation_euler, spot.rotation_euler, atol=1e-6)
    after = mesh_arrays(spot.data)
    assert all(np.array_equal(a, b) for a, b in zip(source[:2], after[:2], strict=True))
    assert source[2] == after[2]
    assert bpy.context.view_layer.objects.active == spot and spot.select_get()
    assert not copy.select_get()


def test_defaults_are_tritex_defaults(bpy):
    from tritex.commands import library_default
    from tritex.pipeline import DEFAULT_SCALE, texture

    props = bpy.ops.tritex.texture.get_rna_type().properties
    assert props["scale"].default == pytest.approx(DEFAULT_SCALE)
    for name in ("tiles", "conditions", "seed"):
        assert props[name].default == library_default(texture, name)


def test_a_failure_reports_tritex_sentence_and_changes_nothing(bpy, spot, prefs):
    before = contents(bpy)
    with pytest.raises(RuntimeError) as err:
        bpy.ops.tritex.texture(mode="CUT", tiles="no-such-tiles", **FAST)
    message = str(err.value).strip()
    assert message.startswith("Error: spot: parameter 'tiles' - value 'no-such-tiles'")
    assert "\n" not in message and "Traceback" not in message
    prefs.executable = "/nonexistent/tritex"
    with pytest.raises(RuntimeError, match="does not exist or cannot be run"):
        bpy.ops.tritex.texture(mode="CUT")
    assert contents(bpy) == before
    assert bpy.context.view_layer.objects.active == spot and spot.select_get()


def test_bake_is_offered_only_by_a_tritex_that_bakes(bpy, prefs, tmp_path):
    import sys

    from tests.blender.conftest import load_runner

    def items():
        return [item[0] for item in sys.modules[f"{ADDON}.props"].mode_items(None, bpy.context)]

    if not load_runner().offers(prefs.executable, "bake"):
        assert items() == ["CUT"]
        with pytest.raises(TypeError, match="BAKE"):
            bpy.ops.tritex.texture(mode="BAKE")
    prefs.executable = str(fake_tritex(tmp_path))
    assert items() == ["CUT", "BAKE"]


def test_bake_attaches_the_image_and_leaves_the_mesh(bpy, spot, prefs, tmp_path):
    prefs.executable = str(fake_tritex(tmp_path))
    source = mesh_arrays(spot.data)
    before = contents(bpy)
    # INVOKE_DEFAULT, as the panel's button calls it: headless, it runs synchronously.
    assert bpy.ops.tritex.texture("INVOKE_DEFAULT", mode="BAKE", size=128) == {"FINISHED"}
    after = mesh_arrays(spot.data)
    # the points and the UVs are the same
    assert all(np.array_equal(a, b) for a, b in zip(source[:2], after[:2], strict=True))
    assert after[2] == (source[2] or [None])  # its materials (one empty slot if it had none)
    added = {k: sorted(set(v) - set(before[k])) for k, v in contents(bpy).items()}
    assert added == {"objects": [], "meshes": [], "materials": ["tritex bake spot"],
                     "images": ["spot.tritex"]}
    image = bpy.data.images["spot.tritex"]
    assert tuple(image.size) == (128, 128) and image.packed_file is not None
    for slot in spot.material_slots:
        assert slot.link == "OBJECT" and base_color_image(slot.material) == image
    uv_node = next(n for n in slot.material.node_tree.nodes if n.type == "UVMAP")
    assert uv_node.uv_map == spot.data.uv_layers.active.name


def test_bake_without_uvs_is_refused_in_one_sentence(bpy, spot, prefs, tmp_path):
    prefs.executable = str(fake_tritex(tmp_path))
    bpy.ops.mesh.primitive_cube_add(calc_uvs=False)
    before = contents(bpy)
    with pytest.raises(RuntimeError, match=r"^Error: Cube: the mesh has no UV map to bake into"):
        bpy.ops.tritex.texture(mode="BAKE")
    assert contents(bpy) == before


def test_bake_with_this_tritex_when_it_bakes(bpy, spot, prefs):
    from tests.blender.conftest import load_runner

    if not load_runner().offers(prefs.executable, "bake"):
        return  # `tritex bake` is not there yet: the add-on offers CUT only (tested above)
    # one boundary condition: a small tile set, quick to make
    assert bpy.ops.tritex.texture(mode="BAKE", scale=0.08, conditions=1, size=256) == \
        {"FINISHED"}
    image = bpy.data.images["spot.tritex"]
    assert tuple(image.size) == (256, 256)
    assert base_color_image(spot.material_slots[0].material) == image


def test_installs_as_an_extension_too(bpy):
    module = f"bl_ext.user_default.{ADDON}"
    bpy.ops.preferences.addon_disable(module=ADDON)
    try:
        assert bpy.ops.extensions.package_install_files(
            filepath=str(bpy.addon_zip), repo="user_default", enable_on_install=True,
        ) == {"FINISHED"}
        assert module in bpy.context.preferences.addons
        assert bpy.ops.tritex.texture.get_rna_type().properties["mode"] is not None
        assert bpy.context.preferences.addons[module].preferences.executable == ""
    finally:
        bpy.ops.preferences.addon_disable(module=module)
        bpy.ops.preferences.addon_enable(module=ADDON)


class _Recorder:
    """Stands in for the window manager, the workspace and a layout: records the calls."""

    def __init__(self):
        self.calls = []

    def __getattr__(self, name):
        return lambda *args, **kwargs: self.calls.append((name, args, kwargs))


def modal_run(bpy, **options):
    """The operator's modal path, driven as Blender's event loop would (headless Blender has
    no window, so invoke() itself runs synchronously): the operator's own methods on a stand-in
    instance, a context whose window manager and workspace record what they are asked."""
    import sys
    import types

    cls = sys.modules[f"{ADDON}.operators"].TRITEX_OT_texture
    options = {"mode": "CUT", "tiles": "cells", "conditions": 2, "seed": 0, **options}
    op = types.SimpleNamespace(**options, reports=[])
    op.report = lambda kind, message: op.reports.append((next(iter(kind)), message))
    for name in ("_prepare", "_start_next", "_finish_job", "_fail", "_end", "_show", "_stop",
                 "modal"):
        setattr(op, name, getattr(cls, name).__get__(op))

    class Context:
        window_manager, workspace = _Recorder(), _Recorder()

        def __getattr__(self, name):
            return getattr(bpy.context, name)

    context = Context()
    assert op._prepare(context) and op._start_next(context)
    op._timer = "timer"
    return op, context


def tick(bpy, op, context, event_type="TIMER"):
    import types

    return op.modal(context, types.SimpleNamespace(type=event_type, value="PRESS"))


def test_modal_path_shows_progress_and_finishes(bpy, spot, prefs, tmp_path):
    import sys
    import time

    ui = sys.modules[f"{ADDON}.ui"]
    prefs.executable = str(fake_tritex(tmp_path))  # a quick run: the path is what is tested
    op, context = modal_run(bpy, mode="BAKE", scale=0.08, size=32)
    fractions, bar = [], _Recorder()
    while (result := tick(bpy, op, context)) == {"RUNNING_MODAL"}:
        fractions.append(ui._PROGRESS["now"][0])
        ui.draw_status(type("Header", (), {"layout": bar})(), context)
        time.sleep(0.02)
    assert result == {"FINISHED"} and tuple(bpy.data.images["spot.tritex"].size) == (32, 32)
    assert fractions == sorted(fractions) and all(0 <= f < 1 for f in fractions)
    assert all(name == "progress" and kw["type"] == "BAR" for name, _, kw in bar.calls)
    texts = [args[0] for name, args, _ in context.workspace.calls]
    assert texts[0].startswith("tritex: spot (1/1): ") and texts[0].endswith("(Esc to cancel)")
    assert texts[-1] is None and ui._PROGRESS["now"] is None  # the status bar given back
    assert context.window_manager.calls == [("event_timer_remove", ("timer",), {})]
    assert ("INFO", "spot: baked a 32x32 image") in op.reports


def test_esc_kills_tritex_and_leaves_the_scene(bpy, spot):
    import time

    before = contents(bpy)
    op, context = modal_run(bpy, **FAST)
    run = op._job.run
    while run.progress.label == "starting":  # tritex has begun its first stage
        assert tick(bpy, op, context) == {"RUNNING_MODAL"}
        time.sleep(0.05)
    assert tick(bpy, op, context, "ESC") == {"CANCELLED"}
    assert run.returncode is not None and run.returncode < 0  # killed, not finished
    assert contents(bpy) == before
    assert op.reports == [("WARNING", "tritex: cancelled; the running object was left as it "
                                      "was")]
