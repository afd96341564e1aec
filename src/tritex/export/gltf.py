"""glTF 2.0 binary (.glb) of a textured mesh: one primitive, the atlas embedded as PNG, a
mipmapped sampler, and the patch id of every vertex as the custom attribute ``_PATCH_ID``.

Written by hand (a few hundred bytes of JSON and aligned buffers) rather than through trimesh so
that the file is byte-identical for the same inputs, carries the custom attribute, and passes
the Khronos validator with no warnings.
"""

from __future__ import annotations

import json
import struct

import numpy as np

# glTF enums (spec section 5).
_FLOAT, _UINT = 5126, 5125
_ARRAY_BUFFER, _ELEMENT_ARRAY_BUFFER = 34962, 34963
_LINEAR, _LINEAR_MIPMAP_LINEAR, _CLAMP_TO_EDGE = 9729, 9987, 33071


def glb_bytes(
    positions: np.ndarray,
    normals: np.ndarray,
    uv: np.ndarray,
    patch_id: np.ndarray,
    triangles: np.ndarray,
    png: bytes,
    *,
    name: str = "tritex",
) -> bytes:
    """A complete .glb file.

    Parameters
    ----------
    positions : (n, 3) float
    normals : (n, 3) float
        Unit vertex normals.
    uv : (n, 2) float
        Atlas coordinates in [0, 1], v down from the top of the image (glTF convention).
    patch_id : (n,) int
        Patch of each vertex, stored as a float attribute ``_PATCH_ID`` (exact below 2^24).
    triangles : (m, 3) int
        Counter-clockwise vertex indices.
    png : bytes
        The atlas image, PNG-encoded.
    name : str
        Mesh and node name.

    Returns
    -------
    bytes
    """
    pos = np.ascontiguousarray(positions, dtype="<f4")
    arrays = [
        (pos, _ARRAY_BUFFER),
        (np.ascontiguousarray(normals, dtype="<f4"), _ARRAY_BUFFER),
        (np.ascontiguousarray(uv, dtype="<f4"), _ARRAY_BUFFER),
        (np.ascontiguousarray(patch_id, dtype="<f4"), _ARRAY_BUFFER),
        (np.ascontiguousarray(triangles, dtype="<u4").ravel(), _ELEMENT_ARRAY_BUFFER),
    ]
    blob, views = _buffer(arrays, png)
    js = json.dumps(_document(name, pos, len(triangles), views, len(blob)),
                    separators=(",", ":")).encode("utf-8")
    js += b" " * (-len(js) % 4)
    total = 12 + 8 + len(js) + 8 + len(blob)
    return b"".join([
        struct.pack("<III", 0x46546C67, 2, total),
        struct.pack("<II", len(js), 0x4E4F534A), js,
        struct.pack("<II", len(blob), 0x004E4942), bytes(blob),
    ])


def _buffer(arrays, png: bytes) -> tuple[bytearray, list]:
    """The binary chunk (each array, then the PNG, 4-byte aligned) and its buffer views."""
    blob, views = bytearray(), []
    for data, target in arrays:
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": data.nbytes,
                      "target": target})
        blob += data.tobytes()
        blob += b"\0" * (-len(blob) % 4)
    views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(png)})
    blob += png
    blob += b"\0" * (-len(blob) % 4)
    return blob, views


def _document(name: str, pos: np.ndarray, m: int, views: list, byte_length: int) -> dict:
    """The glTF JSON: one node, one primitive of ``m`` triangles over ``pos``, the atlas."""
    n = len(pos)
    accessors = [
        {"bufferView": 0, "componentType": _FLOAT, "count": n, "type": "VEC3",
         "min": pos.min(axis=0).tolist(), "max": pos.max(axis=0).tolist()},
        {"bufferView": 1, "componentType": _FLOAT, "count": n, "type": "VEC3"},
        {"bufferView": 2, "componentType": _FLOAT, "count": n, "type": "VEC2"},
        {"bufferView": 3, "componentType": _FLOAT, "count": n, "type": "SCALAR"},
        {"bufferView": 4, "componentType": _UINT, "count": 3 * m, "type": "SCALAR"},
    ]
    return {
        "asset": {"version": "2.0", "generator": "tritex"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": name}],
        "meshes": [{"name": name, "primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "_PATCH_ID": 3},
            "indices": 4, "material": 0, "mode": 4}]}],
        "materials": [{"name": "tritex-atlas", "pbrMetallicRoughness": {
            "baseColorTexture": {"index": 0}, "metallicFactor": 0.0, "roughnessFactor": 1.0}}],
        "textures": [{"sampler": 0, "source": 0}],
        "samplers": [{"magFilter": _LINEAR, "minFilter": _LINEAR_MIPMAP_LINEAR,
                      "wrapS": _CLAMP_TO_EDGE, "wrapT": _CLAMP_TO_EDGE}],
        "images": [{"bufferView": 5, "mimeType": "image/png"}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": byte_length}],
    }


def write_glb(tm, path, name: str = "tritex"):
    """Write a :class:`~tritex.export.textured_mesh.TexturedMesh` as a .glb file, atomically.

    Returns the path written.
    """
    from pathlib import Path

    from ..io_atomic import atomic_path
    from .textured_mesh import png_bytes

    data = glb_bytes(tm.positions, tm.normals, tm.uv, tm.patch_id, tm.triangles,
                     png_bytes(tm.atlas), name=name)
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)
