"""tritex.bake end to end: spot's own UVs, a rigged and animated glTF built here, a mesh with
no UVs (xatlas), and the refusals. Small images (256-512 texels) and coarse tilings."""

import json
import struct

import numpy as np
import pytest

import tritex
import tritex.cli
from tests.conftest import shared_mesh_path
from tests.gltf_check import validate_gltf
from tests.outside_checkers import check_glb
from tritex.bake.gltf_io import read_accessor, read_gltf


@pytest.fixture(scope="module")
def spot_bake():
    return tritex.bake(shared_mesh_path("spot"), size=512, scale=0.08, seed=1)


def _validated(path):
    summary = validate_gltf(path)
    assert summary["errors"] == 0 and summary["warnings"] == 0, summary["messages"]


def test_spot_keeps_its_mesh_and_uvs(spot_bake, tmp_path):
    r = spot_bake
    assert r.uv_mode == "existing"
    b = r.report["bake"]
    assert b["faces_in"] == b["faces_out"] == 5856
    assert b["unwritten_texels"] == 0 and b["unmatched_faces"] == 0
    assert b["texels"] > 0.4 * 512 * 512
    out = tmp_path / "spot.glb"
    r.save(out)
    _validated(out)
    doc, surface = read_gltf(out)
    assert len(surface.triangles) == 5856
    seams = check_glb(out)
    # The figure (<= 1.0 / 8 at 2048): seam erasure makes the two sides read alike;
    # 0.56 / 2.6 measured here (docs/decisions.md, bake).
    assert seams["seam_error_mean"] <= 1.0 and seams["seam_error_p99"] <= 8.0, seams
    assert b["seam_edges"] == seams["seam_edges"] == 288


def test_spot_as_obj_keeps_the_file_lines(spot_bake, tmp_path):
    out = tmp_path / "spot.obj"
    files = spot_bake.save(out)
    assert sorted(p.name for p in files) == ["spot.mtl", "spot.obj", "spot.png"]
    src = [ln for ln in shared_mesh_path("spot").read_text().splitlines()
           if ln.split()[:1] in (["v"], ["vt"], ["vn"], ["f"])]
    got = [ln for ln in out.read_text().splitlines()
           if ln.split()[:1] in (["v"], ["vt"], ["vn"], ["f"])]
    assert got == src
    assert "map_Kd spot.png" in (tmp_path / "spot.mtl").read_text()


def test_bake_looks_like_the_cut_result(spot_bake):
    from tritex.render.contact_sheet import render_views

    views = ("front", "left")
    a = render_views(spot_bake.textured(), size=256, views=views)
    b = render_views(spot_bake.tiled.textured, size=256, views=views)
    for x, y in zip(a, b, strict=True):
        both = (x < 250).any(axis=2) & (y < 250).any(axis=2)
        diff = np.abs(x.astype(float) - y.astype(float))[both].mean()
        assert diff <= 8.0, diff  # 6/255 at 2048 texels; 512 blurs the cells more


def _rigged_glb(path):
    """A 2 x 1 strip of 8 triangles with normals, UVs, two joints, weights and an animation."""
    nx, ny = 5, 2
    xs, ys = np.meshgrid(np.linspace(0, 2, nx), np.linspace(0, 1, ny))
    pos = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1).astype("<f4")
    nrm = np.tile([0, 0, 1], (len(pos), 1)).astype("<f4")
    uv = np.stack([xs.ravel() / 2, 1 - ys.ravel()], axis=1).astype("<f4") * 0.9 + 0.05
    q = [(j * nx + i, j * nx + i + 1, (j + 1) * nx + i + 1, (j + 1) * nx + i)
         for j in range(ny - 1) for i in range(nx - 1)]
    idx = np.array([[a, b, c] for a, b, c, _ in q] + [[a, c, d] for a, _, c, d in q], "<u2")
    joints = np.zeros((len(pos), 4), "<u1")
    joints[:, 1] = 1
    w1 = (0.1 + 0.8 * pos[:, 0] / 2).astype("<f4")  # no joint listed with zero weight
    weights = np.stack([1 - w1, w1, np.zeros_like(w1), np.zeros_like(w1)], axis=1)
    ibm = np.stack([np.eye(4), np.eye(4)]).astype("<f4")
    ibm[1, 3, 0] = -1.0  # joint 1 sits at x = 1 (column-major translation)
    times = np.array([0.0, 1.0], "<f4")
    rot = np.array([[0, 0, 0, 1], [0, 0, 0.3826834, 0.9238795]], "<f4")
    arrays = [pos, nrm, uv, joints, weights, idx.ravel(), ibm, times, rot]
    blob, views = bytearray(), []
    for a in arrays:
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": a.nbytes})
        blob += a.tobytes()
        blob += b"\0" * (-len(blob) % 4)
    for k in range(5):
        views[k]["target"] = 34962
    views[5]["target"] = 34963
    acc = [
        {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3",
         "min": pos.min(0).tolist(), "max": pos.max(0).tolist()},
        {"bufferView": 1, "componentType": 5126, "count": len(pos), "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": len(pos), "type": "VEC2"},
        {"bufferView": 3, "componentType": 5121, "count": len(pos), "type": "VEC4"},
        {"bufferView": 4, "componentType": 5126, "count": len(pos), "type": "VEC4"},
        {"bufferView": 5, "componentType": 5123, "count": idx.size, "type": "SCALAR"},
        {"bufferView": 6, "componentType": 5126, "count": 2, "type": "MAT4"},
        {"bufferView": 7, "componentType": 5126, "count": 2, "type": "SCALAR",
         "min": [0.0], "max": [1.0]},
        {"bufferView": 8, "componentType": 5126, "count": 2, "type": "VEC4"},
    ]
    js = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "strip", "mesh": 0, "skin": 0},
                  {"name": "root", "children": [2]},
                  {"name": "tip", "translation": [1.0, 0.0, 0.0]}],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "JOINTS_0": 3, "WEIGHTS_0": 4},
            "indices": 5, "material": 0}]}],
        "materials": [{"name": "skin", "pbrMetallicRoughness": {"metallicFactor": 0.0}}],
        "skins": [{"joints": [1, 2], "inverseBindMatrices": 6, "skeleton": 1}],
        "animations": [{"channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}],
                        "samplers": [{"input": 7, "output": 8}]}],
        "accessors": acc, "bufferViews": views, "buffers": [{"byteLength": len(blob)}],
    }
    text = json.dumps(js).encode()
    text += b" " * (-len(text) % 4)
    path.write_bytes(struct.pack("<III", 0x46546C67, 2, 28 + len(text) + len(blob))
                     + struct.pack("<II", len(text), 0x4E4F534A) + text
                     + struct.pack("<II", len(blob), 0x004E4942) + bytes(blob))
    return path


def test_rigged_gltf_keeps_rig_and_arrays(tmp_path):
    src = _rigged_glb(tmp_path / "rig.glb")
    out = tmp_path / "rig-baked.glb"
    assert tritex.cli.main(["bake", str(src), "-o", str(out), "--size", "256", "--scale", "0.15",
                            "-q"]) == 0
    _validated(out)
    before, _ = read_gltf(src)
    after, _ = read_gltf(out)
    for key in ("nodes", "meshes", "skins", "animations", "accessors"):
        assert before.json[key] == after.json[key], key
    for k, view in enumerate(before.json["bufferViews"]):  # every array byte for byte
        a, b = view.get("byteOffset", 0), after.json["bufferViews"][k].get("byteOffset", 0)
        assert before.blob[a:a + view["byteLength"]] == after.blob[b:b + view["byteLength"]]
    pbr = after.json["materials"][0]["pbrMetallicRoughness"]
    assert after.json["textures"][pbr["baseColorTexture"]["index"]]["source"] == 0
    assert np.array_equal(read_accessor(after, 3), read_accessor(before, 3))


def test_mesh_without_uvs_is_unwrapped(tmp_path):
    import trimesh

    src = tmp_path / "ball.obj"
    trimesh.creation.icosphere(subdivisions=2).export(src)
    assert "vt " not in src.read_text()
    r = tritex.bake(src, size=256, scale=0.15)
    assert r.uv_mode == "auto" and r.report["bake"]["uv"] == "auto"
    assert r.report["bake"]["faces_out"] == 320 and r.report["bake"]["unwritten_texels"] == 0
    assert r.report["bake"]["overlapping_shells"] == 0
    out = tmp_path / "ball.glb"
    r.save(out)
    _validated(out)
    _, surface = read_gltf(out)
    assert len(surface.triangles) == 320 and surface.uv is not None
    r.save(tmp_path / "ball-out.obj")
    text = (tmp_path / "ball-out.obj").read_text()
    assert text.count("\nf ") == 320 and "\nvt " in text


def test_gltf_without_uvs_gets_a_layout_and_keeps_the_rig(tmp_path):
    src = _rigged_glb(tmp_path / "rig.glb")
    doc, _ = read_gltf(src)
    js = doc.json
    del js["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"]
    from tritex.bake.gltf_io import glb_bytes

    bare = tmp_path / "bare.glb"
    bare.write_bytes(glb_bytes(js, doc.blob))
    r = tritex.bake(bare, size=256, scale=0.15)
    assert r.uv_mode == "auto"
    out = tmp_path / "bare-baked.glb"
    r.save(out)
    _validated(out)
    after, surface = read_gltf(out)
    assert len(surface.triangles) == 8
    for key in ("nodes", "skins", "animations"):
        assert after.json[key] == js[key]


@pytest.mark.parametrize("content, says", [
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "point cloud"),
    ("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "zero area"),
])
def test_unbakeable_meshes_are_refused(tmp_path, capsys, content, says):
    src = tmp_path / "bad.obj"
    src.write_text(content)
    out = tmp_path / "out.glb"
    assert tritex.cli.main(["bake", str(src), "-o", str(out), "-q"]) == 2
    err = capsys.readouterr().err
    assert str(src) in err and err.count("\n") == 1 and "Traceback" not in err
    assert says.split()[0] in err or "no surface" in err or "no faces" in err
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["bad.obj"]


def test_look_reaches_the_tiling(tmp_path):
    import trimesh

    from tritex.bake import Look

    src = tmp_path / "ball.obj"
    trimesh.creation.icosphere(subdivisions=1).export(src)
    r = tritex.bake(src, size=64, seed=2, look=Look(edge_length=0.6, conditions=3, seed=1))
    assert r.report["bake"]["size"] == 64
    same = tritex.texture(src, edge_length=0.6, conditions=3, seed=2)  # seed=2 overrides
    assert np.array_equal(r.tiled.textured.atlas, same.textured.atlas)
    assert np.array_equal(r.tiled.texture_mesh.positions, same.texture_mesh.positions)
    with pytest.raises(tritex.ParameterError, match="'look'"):
        tritex.bake(src, look={"scale": 0.1})


@pytest.mark.parametrize("args, says", [
    (["--size", "8"], "'size' - value '8'"),
    (["--padding", "-1"], "'padding' - value '-1'"),
    (["--uv", "existing"], "no UVs"),
])
def test_bad_parameters_are_named(tmp_path, capsys, args, says):
    import trimesh

    src = tmp_path / "ball.obj"
    trimesh.creation.icosphere(subdivisions=1).export(src)
    assert tritex.cli.main(["bake", str(src), "-o", str(tmp_path / "o.glb"), "-q", *args]) == 2
    assert says in capsys.readouterr().err
    assert not (tmp_path / "o.glb").exists()
