"""Objects out to tritex and results back into the scene.

Each object goes out alone as a .glb with its modifiers applied; a result comes back as a new
object (CUT) or as an image on the object's own UVs (BAKE). Whatever an import adds is removed
again if a later step fails, so a failure leaves the scene as it was.
"""

from __future__ import annotations

import contextlib
import os

import bpy

BAKE_MATERIAL = "tritex bake"


@contextlib.contextmanager
def only_selected(context, obj):
    """Select ``obj`` alone (and make it active) for the block, then restore the selection."""
    layer = context.view_layer
    selected = [o for o in layer.objects if o.select_get()]
    active = layer.objects.active
    try:
        for o in selected:
            o.select_set(False)
        obj.select_set(True)
        layer.objects.active = obj
        yield
    finally:
        for o in layer.objects:
            o.select_set(o in selected)
        layer.objects.active = active


def export_object(context, obj, path: str, uvs: bool) -> None:
    """Write ``obj`` (modifiers applied, world space) as a .glb at ``path``; with ``uvs`` its
    active UV map goes too (BAKE), else positions only, so no vertex is split at a seam."""
    with only_selected(context, obj):
        bpy.ops.export_scene.gltf(
            filepath=path, export_format="GLB", use_selection=True, export_apply=True,
            export_texcoords=uvs, export_normals=False, export_materials="NONE",
            export_vertex_color="NONE", export_animations=False, export_morph=False,
            export_skins=False, export_cameras=False, export_lights=False, export_extras=False,
        )
    if not os.path.isfile(path):
        raise RuntimeError(f"Blender did not export '{obj.name}'")


class Added:
    """The datablocks that appear inside the block (objects, meshes, materials, images), so a
    failed step can remove them and leave the file as it was."""

    KINDS = ("objects", "meshes", "materials", "images", "textures", "node_groups")

    def __enter__(self):
        self._before = {k: set(getattr(bpy.data, k)) for k in self.KINDS}
        return self

    def __exit__(self, *exc):
        self.done()
        return False

    def done(self) -> None:
        """Record what was added so far (the block's end does it too)."""
        self.new = {k: [d for d in getattr(bpy.data, k) if d not in self._before[k]]
                    for k in self.KINDS}

    def remove(self) -> None:
        """Delete what was added."""
        for kind in self.KINDS:
            for block in getattr(self, "new", {}).get(kind, []):
                with contextlib.suppress(ReferenceError):
                    getattr(bpy.data, kind).remove(block)


def import_result(context, path: str):
    """Import a .glb, keeping the selection as it was; the :class:`Added` record of what came
    in."""
    layer = context.view_layer
    selected = [o for o in layer.objects if o.select_get()]
    active = layer.objects.active
    with Added() as added:
        try:
            bpy.ops.import_scene.gltf(filepath=path)
        except Exception:
            pass  # judged below by what was imported
    for o in layer.objects:
        o.select_set(o in selected)
    layer.objects.active = active
    if not any(o.type == "MESH" for o in added.new["objects"]):
        added.remove()
        raise RuntimeError(f"Blender could not import tritex's result '{path}'")
    for image in added.new["images"]:
        if image.packed_file is None:  # the temporary folder goes away: keep the pixels
            image.pack()
    return added


def place_copy(added: Added, source) -> list:
    """Name the imported objects after ``source`` and give them its transform (the result is
    in world space); the new mesh objects."""
    out = []
    inverse = source.matrix_world.inverted_safe()
    for obj in added.new["objects"]:
        if obj.type != "MESH":
            continue
        obj.data.transform(inverse @ obj.matrix_world)
        obj.parent = None
        obj.rotation_mode = source.rotation_mode  # glTF import sets quaternions
        obj.matrix_world = source.matrix_world.copy()
        obj.name = obj.data.name = f"{source.name}.tritex"
        out.append(obj)
    for image in added.new["images"]:
        image.name = f"{source.name}.tritex"
    for obj in added.new["objects"]:
        if obj.type != "MESH":
            bpy.data.objects.remove(obj)
    return out


def load_image(path: str, name: str):
    """The image file at ``path`` as a packed image named ``name`` (the file goes away)."""
    try:
        image = bpy.data.images.load(path)
        image.pack()
    except (RuntimeError, OSError):
        raise RuntimeError(f"Blender could not read tritex's image '{path}'") from None
    image.name = name
    return image


def attach_image(obj, image) -> None:
    """Show ``image`` on ``obj`` through a Principled BSDF's Base Color, read with the active
    UV map. The material goes into every slot of the object, linked to the object, so the
    mesh keeps its vertices, UVs and own materials (a mesh with no slot gets an empty one)."""
    mat = bpy.data.materials.new(f"{BAKE_MATERIAL} {obj.name}")
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = next(n for n in nodes if n.type == "BSDF_PRINCIPLED")
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image
    tex.location = (bsdf.location.x - 400, bsdf.location.y)
    uv = nodes.new("ShaderNodeUVMap")
    layers = obj.data.uv_layers
    uv.uv_map = layers.active.name if layers.active else ""
    uv.location = (tex.location.x - 250, tex.location.y - 100)
    links.new(uv.outputs["UV"], tex.inputs["Vector"])
    links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
    if not obj.material_slots:
        obj.data.materials.append(None)
    for slot in obj.material_slots:
        slot.link = "OBJECT"
        slot.material = mat
