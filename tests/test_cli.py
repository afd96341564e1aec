"""The ``tritex`` command line (tritex.cli, tritex.commands)."""

import json
import subprocess
import sys

import pytest

from tests.conftest import REPO
from tritex.cli import main

SPOT = REPO / "data" / "spot.obj"


def run_cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "tritex.cli", *map(str, args)], capture_output=True, text=True
    )


def test_texture_mesh_writes_mesh_and_report(tmp_path):
    out, report = tmp_path / "tm.ply", tmp_path / "r.json"
    assert main(["texture-mesh", str(SPOT), "--scale", "0.05", "-o", str(out),
                 "--report", str(report)]) == 0
    data = json.loads(report.read_text())
    assert set(data["input"]) >= {"vertices", "faces", "components", "boundary_loops"}
    assert set(data["texture_mesh"]) >= {
        "vertices", "triangles", "target_edge_length", "edge_length_cv", "min_angle_deg_p1",
        "frac_angle_below_30",
    }
    assert data["input"]["faces"] == 5856
    import trimesh

    tm = trimesh.load(out, process=False)
    assert len(tm.faces) == data["texture_mesh"]["triangles"]
    assert set(data["timings_s"]) >= {"load", "texture_mesh", "total"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json", "tm.ply"]  # no temp files


def test_texture_mesh_patches_render(tmp_path):
    out, png = tmp_path / "tm.ply", tmp_path / "patches.png"
    assert main(["texture-mesh", str(SPOT), "--scale", "0.05", "-o", str(out),
                 "--patches-render", str(png), "-q"]) == 0
    from PIL import Image

    assert Image.open(png).size[1] >= 800
    assert sorted(p.name for p in tmp_path.iterdir()) == ["patches.png", "tm.ply"]


def test_texture_mesh_patches_render_needs_png(tmp_path):
    proc = run_cli("texture-mesh", SPOT, "-o", tmp_path / "o.ply", "--patches-render",
                   tmp_path / "p.jpg")
    assert proc.returncode == 2 and "--patches-render" in proc.stderr
    assert "Traceback" not in proc.stderr and not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("content", "needle"),
    [("v 0 0 0\nv 1 0 0\n", "no triangles"), ("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "NaN")],
)
def test_bad_input_is_one_sentence_exit_2_and_no_output(tmp_path, content, needle):
    bad = tmp_path / "bad.obj"
    bad.write_text(content)
    out = tmp_path / "out.ply"
    proc = run_cli("texture-mesh", bad, "-o", out)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and str(bad) in lines[0]
    assert list(tmp_path.iterdir()) == [bad]


def test_bad_strip_index_is_one_sentence_exit_2(tmp_path):
    bad = tmp_path / "strips.ply"
    bad.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                   "property float y\nproperty float z\nelement tristrips 1\n"
                   "property list int int vertex_indices\nend_header\n"
                   "0 0 0\n1 0 0\n0 1 0\n4 0 1 2 3\n")
    proc = run_cli("texture-mesh", bad, "-o", tmp_path / "out.ply")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.strip().splitlines() == [
        f"tritex: {bad}: a triangle strip refers to vertex 3 but the file has 3 vertices "
        "(indices 0-2, -1 to restart); the file is corrupt, export it again."
    ]
    assert list(tmp_path.iterdir()) == [bad]


def test_bad_parameter_names_it(tmp_path):
    proc = run_cli("texture-mesh", SPOT, "--scale", "3", "-o", tmp_path / "o.ply")
    assert proc.returncode == 2
    assert "parameter 'scale' - value '3.0' is outside the range" in proc.stderr
    proc = run_cli("texture-mesh", SPOT, "-o", tmp_path / "o.txt")
    assert proc.returncode == 2 and "'--output'" in proc.stderr


def test_version():
    proc = run_cli("--version")
    assert proc.returncode == 0 and proc.stdout.startswith("tritex ")
