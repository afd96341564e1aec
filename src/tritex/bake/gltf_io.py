"""Read the user's glTF 2.0 (.glb or .gltf) as it is, and write it back with the baked image
as base colour: every node, mesh, accessor, skin, morph target and animation kept, the binary
data copied byte for byte (a .gltf's buffers and images are gathered into the .glb's one
buffer, each bufferView's bytes unchanged)."""

from __future__ import annotations

import base64
import copy
import json
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import MeshError

_GLB_MAGIC, _JSON, _BIN = 0x46546C67, 0x4E4F534A, 0x004E4942
_COMPONENTS = {5120: "<i1", 5121: "<u1", 5122: "<i2", 5123: "<u2", 5125: "<u4", 5126: "<f4"}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
_NORM = {5120: 127.0, 5121: 255.0, 5122: 32767.0, 5123: 65535.0}
_LINEAR, _LINEAR_MIPMAP_LINEAR = 9729, 9987
# Extensions whose vertex data this reader cannot decode.
_COMPRESSED = ("KHR_draco_mesh_compression", "EXT_meshopt_compression")


@dataclass(frozen=True, eq=False)
class GltfDocument:
    """A glTF asset in memory.

    Attributes
    ----------
    json : dict
        The glTF JSON, with a single buffer 0 that is :attr:`blob`.
    blob : bytes
        The binary buffer.
    """

    json: dict
    blob: bytes


@dataclass(frozen=True, eq=False)
class GltfSurface:
    """The triangles of a glTF asset, in world space, one copy per primitive.

    Attributes
    ----------
    positions : (n, 3) float64
        Every baked primitive's vertices, transformed by its first node's world matrix.
    normals : (n, 3) float64 or None
    uv : (n, 2) float64 or None
        TEXCOORD_0 (glTF convention, v down); None unless every primitive has it.
    triangles : (m, 3) int64
    primitives : list of (int, int, int, int)
        ``(mesh, primitive, first vertex, vertex count)`` of each baked primitive.
    """

    positions: np.ndarray
    normals: np.ndarray | None
    uv: np.ndarray | None
    triangles: np.ndarray
    primitives: list


def read_gltf(path) -> tuple[GltfDocument, GltfSurface]:
    """The document and its triangle surface (triangle strips and fans turned to triangles;
    points and lines left out).

    Raises
    ------
    MeshError
        Unreadable file, compressed geometry, or no triangles.
    """
    p = Path(path)
    try:
        doc = _load(p)
    except MeshError:
        raise
    except Exception as exc:
        raise MeshError(
            f"{p}: the glTF could not be read ({type(exc).__name__}: {exc}); it is truncated or "
            "not a valid glTF 2.0 file."
        ) from None
    used = set(doc.json.get("extensionsUsed", [])) & set(_COMPRESSED)
    if used:
        raise MeshError(
            f"{p}: the geometry is compressed with {', '.join(sorted(used))}, which tritex "
            "cannot decode; export it uncompressed."
        )
    return doc, _surface(doc, p)


def _load(p: Path) -> GltfDocument:
    raw = p.read_bytes()
    if raw[:4] == b"glTF":
        magic, version, length = struct.unpack_from("<III", raw, 0)
        if version != 2:
            raise MeshError(f"{p}: glTF version {version}; tritex reads glTF 2.0.")
        js, blob, at = None, b"", 12
        while at + 8 <= min(length, len(raw)):
            size, kind = struct.unpack_from("<II", raw, at)
            chunk = raw[at + 8:at + 8 + size]
            if len(chunk) != size:
                raise MeshError(f"{p}: the file is truncated; export it again.")
            if kind == _JSON:
                js = json.loads(chunk.decode("utf-8"))
            elif kind == _BIN and not blob:
                blob = chunk
            at += 8 + size
        if js is None:
            raise MeshError(f"{p}: the .glb has no JSON chunk; export it again.")
        buffers = [blob if "uri" not in b else _uri_bytes(b["uri"], p)
                   for b in js.get("buffers", [])]
    else:
        js = json.loads(raw.decode("utf-8"))
        buffers = [_uri_bytes(b.get("uri", ""), p) for b in js.get("buffers", [])]
    return _single_buffer(js, buffers, p)


def _uri_bytes(uri: str, p: Path) -> bytes:
    if uri.startswith("data:"):
        return base64.b64decode(uri.split(",", 1)[1])
    from urllib.parse import unquote

    f = p.parent / unquote(uri)
    if not f.is_file():
        raise MeshError(f"{p}: the file '{uri}' it refers to is missing; put it beside the glTF.")
    return f.read_bytes()


def _single_buffer(js: dict, buffers: list, p: Path) -> GltfDocument:
    """Gather every buffer and every URI image into buffer 0 (bufferView bytes unchanged)."""
    js = copy.deepcopy(js)
    blob, starts = bytearray(), []
    for data in buffers:
        starts.append(len(blob))
        blob += data
        blob += b"\0" * (-len(blob) % 16)
    for view in js.get("bufferViews", []):
        if starts[view["buffer"]]:
            view["byteOffset"] = view.get("byteOffset", 0) + starts[view["buffer"]]
        view["buffer"] = 0
    for image in js.get("images", []):
        if "uri" in image:
            data = _uri_bytes(image.pop("uri"), p)
            js.setdefault("bufferViews", []).append(
                {"buffer": 0, "byteOffset": len(blob), "byteLength": len(data)})
            image["bufferView"] = len(js["bufferViews"]) - 1
            image.setdefault("mimeType", "image/png" if data[:4] == b"\x89PNG" else "image/jpeg")
            blob += data
            blob += b"\0" * (-len(blob) % 4)
    js["buffers"] = [{"byteLength": len(blob)}] if blob or buffers else []
    return GltfDocument(js, bytes(blob))


def read_accessor(doc: GltfDocument, index: int) -> np.ndarray:
    """(count, width) float64 (or int64 for integer types) values of accessor ``index``,
    normalised integers scaled to [0, 1] / [-1, 1], sparse substitutions applied."""
    acc = doc.json["accessors"][index]
    dtype = np.dtype(_COMPONENTS[acc["componentType"]])
    width = _WIDTH[acc["type"]]
    count = acc["count"]
    if "bufferView" in acc:
        view = doc.json["bufferViews"][acc["bufferView"]]
        start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        stride = view.get("byteStride", dtype.itemsize * width)
        raw = np.frombuffer(doc.blob, np.uint8, count=max(0, (count - 1) * stride +
                                                             dtype.itemsize * width),
                            offset=start)
        rows = np.lib.stride_tricks.as_strided(raw, (count, dtype.itemsize * width),
                                               (stride, 1))
        values = rows.copy().view(dtype).reshape(count, width)
    else:
        values = np.zeros((count, width), dtype)
    sparse = acc.get("sparse")
    if sparse:
        values = values.copy()
        idx = sparse["indices"]
        iv = doc.json["bufferViews"][idx["bufferView"]]
        where = np.frombuffer(doc.blob, _COMPONENTS[idx["componentType"]], sparse["count"],
                              iv.get("byteOffset", 0) + idx.get("byteOffset", 0))
        sv = sparse["values"]
        vv = doc.json["bufferViews"][sv["bufferView"]]
        values[where.astype(np.int64)] = np.frombuffer(
            doc.blob, dtype, sparse["count"] * width,
            vv.get("byteOffset", 0) + sv.get("byteOffset", 0)).reshape(-1, width)
    if dtype.kind == "f":
        return values.astype(np.float64)
    if acc.get("normalized"):
        return np.maximum(values.astype(np.float64) / _NORM[acc["componentType"]], -1.0)
    return values.astype(np.int64)


def _node_matrices(js: dict) -> dict:
    """World matrix (4, 4) of every node reachable from the scene (or of every root)."""
    nodes = js.get("nodes", [])
    scenes = js.get("scenes", [])
    if scenes:
        roots = scenes[js.get("scene", 0)].get("nodes", [])
    else:
        children = {c for n in nodes for c in n.get("children", [])}
        roots = [i for i in range(len(nodes)) if i not in children]
    out, stack = {}, [(r, np.eye(4)) for r in roots]
    while stack:
        i, parent = stack.pop()
        if i in out:
            continue
        out[i] = parent @ _local_matrix(nodes[i])
        stack.extend((c, out[i]) for c in nodes[i].get("children", []))
    return out


def _local_matrix(node: dict) -> np.ndarray:
    if "matrix" in node:
        return np.asarray(node["matrix"], np.float64).reshape(4, 4).T  # column-major
    x, y, z, w = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3] = r * np.asarray(node.get("scale", [1.0, 1.0, 1.0]))[None, :]
    m[:3, 3] = node.get("translation", [0.0, 0.0, 0.0])
    return m


def primitive_triangles(doc: GltfDocument, prim: dict, n_vertices: int) -> np.ndarray | None:
    """(t, 3) int64 triangles of a primitive (strips and fans converted), None for points and
    lines."""
    mode = prim.get("mode", 4)
    idx = (read_accessor(doc, prim["indices"]).ravel() if "indices" in prim
           else np.arange(n_vertices, dtype=np.int64))
    if mode == 4:
        return idx[: len(idx) // 3 * 3].reshape(-1, 3)
    if mode == 5 and len(idx) >= 3:
        k = np.arange(len(idx) - 2)
        odd = k % 2 == 1
        a, b, c = idx[k], idx[k + 1], idx[k + 2]
        return np.stack([a, np.where(odd, c, b), np.where(odd, b, c)], axis=1)
    if mode == 6 and len(idx) >= 3:
        k = np.arange(1, len(idx) - 1)
        return np.stack([np.full(len(k), idx[0]), idx[k], idx[k + 1]], axis=1)
    return None


def _surface(doc: GltfDocument, p: Path) -> GltfSurface:
    js = doc.json
    world = _node_matrices(js)
    placed = {}
    for i in sorted(world):
        node = js["nodes"][i]
        if "mesh" in node and node["mesh"] not in placed:
            placed[node["mesh"]] = world[i]
    pos, nrm, uvs, tris, prims, offset = [], [], [], [], [], 0
    for mi in sorted(placed):
        m = placed[mi]
        for pi, prim in enumerate(js["meshes"][mi].get("primitives", [])):
            attrs = prim.get("attributes", {})
            if "POSITION" not in attrs:
                continue
            v = read_accessor(doc, attrs["POSITION"])
            t = primitive_triangles(doc, prim, len(v))
            if t is None or len(t) == 0:
                continue
            pos.append(v @ m[:3, :3].T + m[:3, 3])
            if "NORMAL" in attrs:
                n = read_accessor(doc, attrs["NORMAL"]) @ np.linalg.inv(m[:3, :3])
                nrm.append(n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300))
            uvs.append(read_accessor(doc, attrs["TEXCOORD_0"]) if "TEXCOORD_0" in attrs
                       else None)
            tris.append(t + offset)
            prims.append((mi, pi, offset, len(v)))
            offset += len(v)
    if not tris:
        raise MeshError(
            f"{p}: the glTF holds no triangles (points, lines or an empty scene); give a "
            "surface mesh."
        )
    return GltfSurface(
        positions=np.concatenate(pos),
        normals=np.concatenate(nrm) if len(nrm) == len(pos) else None,
        uv=np.concatenate(uvs) if all(u is not None for u in uvs) else None,
        triangles=np.concatenate(tris).astype(np.int64),
        primitives=prims,
    )


def with_base_color(doc: GltfDocument, primitives, png: bytes, texcoord: int = 0) -> bytes:
    """The .glb of ``doc`` with ``png`` as the base-colour texture of ``primitives``.

    Parameters
    ----------
    doc : GltfDocument
    primitives : list of (int, int, ...)
        ``(mesh, primitive, ...)`` entries to retexture.
    png : bytes
    texcoord : int
        The TEXCOORD_n set the image is laid out in.

    Returns
    -------
    bytes
        A complete .glb: the original binary buffer first, byte for byte, then the PNG; the
        JSON changed only in its materials, textures, images, samplers and buffer views (one
        view added).
    """
    js = copy.deepcopy(doc.json)
    blob = bytearray(doc.blob)
    blob += b"\0" * (-len(blob) % 4)
    js.setdefault("bufferViews", []).append(
        {"buffer": 0, "byteOffset": len(blob), "byteLength": len(png)})
    blob += png
    blob += b"\0" * (-len(blob) % 4)
    js["buffers"] = [{"byteLength": len(blob)}]
    js.setdefault("images", []).append(
        {"bufferView": len(js["bufferViews"]) - 1, "mimeType": "image/png", "name": "tritex-bake"})
    js.setdefault("samplers", []).append({"magFilter": _LINEAR, "minFilter": _LINEAR_MIPMAP_LINEAR})
    js.setdefault("textures", []).append(
        {"sampler": len(js["samplers"]) - 1, "source": len(js["images"]) - 1})
    info = {"index": len(js["textures"]) - 1}
    if texcoord:
        info["texCoord"] = texcoord
    materials = js.setdefault("materials", [])
    fresh = None
    for mi, pi, *_ in primitives:
        prim = js["meshes"][mi]["primitives"][pi]
        if "material" not in prim:
            if fresh is None:
                materials.append({"name": "tritex-bake", "pbrMetallicRoughness": {
                    "metallicFactor": 0.0, "roughnessFactor": 1.0}})
                fresh = len(materials) - 1
            prim["material"] = fresh
        pbr = materials[prim["material"]].setdefault("pbrMetallicRoughness", {})
        pbr["baseColorTexture"] = dict(info)
        pbr.pop("baseColorFactor", None)  # the bake is the colour; a tint would change it
    return glb_bytes(js, bytes(blob))


def glb_bytes(js: dict, blob: bytes) -> bytes:
    """A .glb container of ``js`` and its binary buffer ``blob``."""
    text = json.dumps(js, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 4)
    blob = blob + b"\0" * (-len(blob) % 4)
    chunks = [struct.pack("<II", len(text), _JSON), text]
    if blob:
        chunks += [struct.pack("<II", len(blob), _BIN), blob]
    total = 12 + sum(len(c) for c in chunks)
    return b"".join([struct.pack("<III", _GLB_MAGIC, 2, total), *chunks])


def arrays_document(positions, normals, uv, triangles, name: str) -> GltfDocument:
    """A one-primitive glTF of plain arrays (an OBJ written as .glb), no material yet.

    Parameters
    ----------
    positions : (n, 3) float
    normals : (n, 3) float or None
    uv : (n, 2) float
        glTF convention (v down).
    triangles : (m, 3) int
    name : str
    """
    arrays = [("POSITION", np.ascontiguousarray(positions, "<f4"), "VEC3")]
    if normals is not None:
        arrays.append(("NORMAL", np.ascontiguousarray(normals, "<f4"), "VEC3"))
    arrays.append(("TEXCOORD_0", np.ascontiguousarray(uv, "<f4"), "VEC2"))
    blob, views, accessors, attributes = bytearray(), [], [], {}
    for key, data, kind in arrays:
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": data.nbytes,
                      "target": 34962})
        acc = {"bufferView": len(views) - 1, "componentType": 5126, "count": len(data),
               "type": kind}
        if key == "POSITION":
            acc.update(min=data.min(axis=0).tolist(), max=data.max(axis=0).tolist())
        accessors.append(acc)
        attributes[key] = len(accessors) - 1
        blob += data.tobytes()
    index = np.ascontiguousarray(triangles, "<u4").ravel()
    views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": index.nbytes,
                  "target": 34963})
    accessors.append({"bufferView": len(views) - 1, "componentType": 5125,
                      "count": len(index), "type": "SCALAR"})
    blob += index.tobytes()
    js = {"asset": {"version": "2.0", "generator": "tritex bake"}, "scene": 0,
          "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "name": name}],
          "meshes": [{"name": name, "primitives": [{
              "attributes": attributes, "indices": len(accessors) - 1, "mode": 4}]}],
          "accessors": accessors, "bufferViews": views,
          "buffers": [{"byteLength": len(blob)}]}
    return GltfDocument(js, bytes(blob))


def with_layout(doc: GltfDocument, primitives, unwrap) -> tuple[GltfDocument, int]:
    """``doc`` with each baked primitive split along the seams of an automatic layout: every
    vertex attribute and morph target gathered through ``unwrap.vertex``, the layout added as
    the next free TEXCOORD_n, new indices. Accessors no longer used stay in the file.

    Parameters
    ----------
    doc : GltfDocument
    primitives : list of (int, int, int, int)
        ``(mesh, primitive, first vertex, vertex count)`` as in :class:`GltfSurface`, whose
        triangles, in order, are ``unwrap.triangles``.
    unwrap : Unwrap

    Returns
    -------
    GltfDocument
    int
        The TEXCOORD set holding the layout.
    """
    js = copy.deepcopy(doc.json)
    blob = bytearray(doc.blob)
    slot = 0
    for mi, pi, *_ in primitives:
        attrs = js["meshes"][mi]["primitives"][pi]["attributes"]
        while f"TEXCOORD_{slot}" in attrs:
            slot += 1
    tri_at = 0
    for mi, pi, first, _count in primitives:
        prim = js["meshes"][mi]["primitives"][pi]
        n_tri = len(primitive_triangles(doc, prim, doc.json["accessors"][
            prim["attributes"]["POSITION"]]["count"]))
        tris = unwrap.triangles[tri_at:tri_at + n_tri]
        tri_at += n_tri
        used, local = np.unique(tris, return_inverse=True)
        rows = unwrap.vertex[used] - first
        gather = {}  # one new accessor per old one, shared by attributes and targets
        for table in [prim["attributes"], *prim.get("targets", [])]:
            for key, index in table.items():
                if index not in gather:
                    gather[index] = _gathered(js, doc.blob, blob, index, rows)
                table[key] = gather[index]
        uv = np.ascontiguousarray(unwrap.uv[used], "<f4")
        prim["attributes"][f"TEXCOORD_{slot}"] = _append(js, blob, uv.tobytes(), {
            "componentType": 5126, "count": len(uv), "type": "VEC2"}, 34962)
        index = np.ascontiguousarray(local.reshape(-1), "<u4")
        prim["indices"] = _append(js, blob, index.tobytes(), {
            "componentType": 5125, "count": len(index), "type": "SCALAR"}, 34963)
        prim["mode"] = 4
    js["buffers"] = [{"byteLength": len(blob)}]
    return GltfDocument(js, bytes(blob)), slot


def _gathered(js: dict, source: bytes, blob: bytearray, index: int, rows) -> int:
    """A new accessor holding rows ``rows`` of accessor ``index`` (raw bytes kept)."""
    acc = js["accessors"][index]
    if acc.get("sparse") or "bufferView" not in acc:
        raise MeshError("the glTF has sparse or empty vertex accessors, which an automatic "
                        "layout cannot split; give it UVs (TEXCOORD_0) and bake with --uv "
                        "existing.")
    dtype = np.dtype(_COMPONENTS[acc["componentType"]])
    elem = dtype.itemsize * _WIDTH[acc["type"]]
    view = js["bufferViews"][acc["bufferView"]]
    stride = view.get("byteStride", elem)
    raw = np.frombuffer(source, np.uint8, count=(acc["count"] - 1) * stride + elem,
                        offset=view.get("byteOffset", 0) + acc.get("byteOffset", 0))
    table = np.lib.stride_tricks.as_strided(raw, (acc["count"], elem), (stride, 1))[rows]
    padded = -elem % 4  # vertex attributes start on 4-byte boundaries
    if padded:
        table = np.hstack([table, np.zeros((len(rows), padded), np.uint8)])
    new = {k: acc[k] for k in ("componentType", "type", "normalized", "name") if k in acc}
    new["count"] = len(rows)
    if "min" in acc or "max" in acc:
        values = table[:, :elem].copy().view(dtype).reshape(len(rows), -1)
        new["min"] = values.min(axis=0).tolist()
        new["max"] = values.max(axis=0).tolist()
    return _append(js, blob, np.ascontiguousarray(table).tobytes(), new, 34962,
                   stride=elem + padded if padded else None)


def _append(js: dict, blob: bytearray, data: bytes, accessor: dict, target: int,
            stride=None) -> int:
    """Append ``data`` as a new bufferView and ``accessor`` over it; the accessor's index."""
    blob += b"\0" * (-len(blob) % 4)
    view = {"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": target}
    if stride:
        view["byteStride"] = stride
    js.setdefault("bufferViews", []).append(view)
    blob += data
    js.setdefault("accessors", []).append({"bufferView": len(js["bufferViews"]) - 1,
                                           **accessor})
    return len(js["accessors"]) - 1
