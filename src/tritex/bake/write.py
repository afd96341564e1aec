"""Encode a bake's output files, then write them: nothing is written unless every one of
them could be made."""

from __future__ import annotations

from pathlib import Path

from ..errors import ParameterError

SUFFIXES = (".glb", ".obj", ".png")


def encode_outputs(result, path: Path) -> list[tuple[Path, bytes]]:
    """``(file, bytes)`` for each file that ``result.save(path)`` writes."""
    from . import gltf_io, obj_io
    from .png import png_bytes

    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise ParameterError(
            f"parameter 'path' - value '{path}' has extension '{suffix}'; use .glb, .obj or .png"
        )
    png = png_bytes(result.image)
    if suffix == ".png":
        return [(path, png)]
    user = result.mesh
    gltf = isinstance(user.source, gltf_io.GltfDocument)
    if suffix == ".glb":
        if gltf:
            doc, slot = user.source, 0
            if user.unwrap is not None:
                doc, slot = gltf_io.with_layout(doc, user.primitives, user.unwrap)
            return [(path, gltf_io.with_base_color(doc, user.primitives, png, slot))]
        doc = gltf_io.arrays_document(user.positions, user.normals, user.uv, user.triangles,
                                      Path(user.name).stem or "tritex")
        return [(path, gltf_io.with_base_color(doc, [(0, 0)], png))]
    if not isinstance(user.source, obj_io.ObjSurface):
        raise ParameterError(
            f"parameter 'path' - value '{path}': an .obj is written for an OBJ input only; "
            "write a .glb (it keeps the glTF's rig and attributes)"
        )
    mtl, image = path.with_suffix(".mtl"), path.with_suffix(".png")
    if user.unwrap is None:
        text = obj_io.textured_obj(user.source, mtl.name)
    else:
        corner = user.source.corner_position[user.unwrap.vertex]
        text = obj_io.unwrapped_obj(user.source, user.uv, user.triangles, corner, mtl.name)
    return [(image, png), (mtl, obj_io.mtl_text(image.name).encode()), (path, text.encode())]


def write_all(files) -> list[Path]:
    """Write each ``(path, bytes)`` atomically; returns the paths."""
    from ..io_atomic import atomic_path

    for path, data in files:
        with atomic_path(path) as tmp:
            tmp.write_bytes(data)
    return [p for p, _ in files]
