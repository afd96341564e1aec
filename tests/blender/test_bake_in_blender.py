"""A baked rig opens in Blender (``bpy`` from PyPI) as an artist would open it: the armature,
its skinning and animation, and the baked image on the material's Base Color."""

import numpy as np

import tritex.cli
from tests.bake.test_bake import _rigged_glb


def test_blender_imports_the_baked_rig_with_its_armature_and_image(tmp_path):
    import bpy

    src, out = _rigged_glb(tmp_path / "rig.glb"), tmp_path / "rig-baked.glb"
    assert tritex.cli.main(["bake", str(src), "-o", str(out), "--size", "256", "--scale", "0.15",
                            "-q"]) == 0
    bpy.ops.wm.read_factory_settings(use_empty=True)
    before = set(bpy.data.objects)
    assert bpy.ops.import_scene.gltf(filepath=str(out)) == {"FINISHED"}
    imported = set(bpy.data.objects) - before
    armatures = [o for o in imported if o.type == "ARMATURE"]
    # The importer adds an icosphere as the bones' display shape: the skinned mesh is the one.
    (mesh,) = [o for o in imported if o.type == "MESH" and o.name == "strip"]
    assert len(armatures) == 1 and len(armatures[0].data.bones) == 2
    assert any(m.type == "ARMATURE" and m.object == armatures[0] for m in mesh.modifiers)
    assert len(mesh.vertex_groups) == 2  # the two joints' weights
    assert len(bpy.data.actions) >= 1  # the animation
    bsdf = next(n for n in mesh.active_material.node_tree.nodes if n.type == "BSDF_PRINCIPLED")
    (link,) = bsdf.inputs["Base Color"].links
    image = link.from_node.image
    assert link.from_node.type == "TEX_IMAGE" and tuple(image.size) == (256, 256)
    pixels = np.array(image.pixels[:]).reshape(256, 256, 4)
    assert pixels[..., :3].std() > 0.02  # the bake itself, not a flat colour
