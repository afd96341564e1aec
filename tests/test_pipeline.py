"""End to end: tritex.texture, its outputs and report (tritex.pipeline, tritex.export, render)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from tests.conftest import REPO
from tests.gltf_check import validate_gltf
from tests.outside_checkers import check_glb, outside_check, outside_tool
from tritex import ParameterError
from tritex.pipeline import texture

SPOT = REPO / "data" / "spot.obj"
SEAM_MEAN_MAX, SEAM_MAX_MAX = 1.0, 8.0  # of 255, issue 5 figures
REPORT_BLOCKS = {
    "input": {"vertices", "faces", "components", "boundary_loops"},
    "texture_mesh": {"vertices", "triangles", "target_edge_length", "edge_length_cv",
                     "min_angle_deg_p1", "frac_angle_below_30"},
    "output": {"vertices", "faces", "face_ratio"},
    "coverage": {"faces_without_patch", "patches_without_tile", "crossing_chords"},
    "seams": {"uv_mismatch_px_max", "color_error_mean", "color_error_max"},
    "distortion": {"conformal_p50", "conformal_p95", "area_ratio_p95", "scale_off_1_5x",
                   "scale_off_2x", "scale_p99", "flipped_faces"},
    "timings_s": {"load", "texture_mesh", "geodesics", "cut", "parameterize", "assign",
                  "tiles", "export", "total"},
}


@pytest.fixture(scope="module")
def spot_result():
    return texture(SPOT, "cells", scale=0.05, tile_size=128, seed=0)


def test_report_has_every_field_and_meets_the_figures(spot_result):
    r = spot_result.report
    for block, keys in REPORT_BLOCKS.items():
        assert keys <= set(r[block]), block
    assert r["peak_rss_mb"] > 0
    assert r["coverage"]["faces_without_patch"] == 0
    assert r["coverage"]["patches_without_tile"] == 0
    assert r["coverage"]["crossing_chords"] == 0
    assert r["texture_mesh"]["seed"] == 0 and r["texture_mesh"]["failed_draws"] == []
    assert spot_result.notes == ()
    assert r["seams"]["color_error_mean"] <= SEAM_MEAN_MAX
    assert r["seams"]["color_error_max"] <= SEAM_MAX_MAX
    assert r["seams"]["uv_mismatch_px_max"] <= 0.5
    assert r["distortion"]["flipped_faces"] == 0


def test_glb_passes_validator_checker_and_reloads(spot_result, tmp_path):
    import trimesh

    path = tmp_path / "spot.glb"
    spot_result.save(path)
    v = validate_gltf(path)
    assert v["errors"] == 0 and v["warnings"] == 0, v["messages"]
    check = check_glb(path)
    assert check["seam_error_mean"] <= SEAM_MEAN_MAX and check["seam_error_max"] <= SEAM_MAX_MAX
    assert check["flipped_faces"] == 0 and check["degenerate_faces"] == 0
    scale, ours = outside_check("check_scale.py", path), spot_result.report["distortion"]
    assert abs(scale["off_1.5x"] - ours["scale_off_1_5x"]) <= 1e-4  # the report's own figures
    assert abs(scale["off_2x"] - ours["scale_off_2x"]) <= 1e-4
    assert abs(scale["p99"] - ours["scale_p99"]) <= 2e-3
    loaded = trimesh.load(path, force="mesh", process=False)
    t = spot_result.textured
    assert len(loaded.faces) == len(t.triangles)
    assert np.allclose(loaded.vertices, t.positions, atol=1e-6 * spot_result.mesh.diagonal)


def test_obj_writes_three_files_that_reload(spot_result, tmp_path):
    import trimesh

    files = spot_result.save(tmp_path / "spot.obj")
    assert sorted(p.name for p in files) == ["spot.mtl", "spot.obj", "spot.png"]
    loaded = trimesh.load(tmp_path / "spot.obj", force="mesh", process=False)
    assert len(loaded.faces) == len(spot_result.textured.triangles)
    assert loaded.visual.uv is not None and loaded.visual.material.image is not None


def test_same_seed_same_bytes(spot_result, tmp_path):
    again = texture(SPOT, "cells", scale=0.05, tile_size=128, seed=0)
    spot_result.save(tmp_path / "a.glb")
    again.save(tmp_path / "b.glb")
    assert (tmp_path / "a.glb").read_bytes() == (tmp_path / "b.glb").read_bytes()
    other = texture(SPOT, "cells", scale=0.05, tile_size=128, seed=1)
    other.save(tmp_path / "c.glb")
    assert (tmp_path / "c.glb").read_bytes() != (tmp_path / "a.glb").read_bytes()


def test_render_contact_sheet_shows_a_textured_model(spot_result, tmp_path):
    from PIL import Image

    path = spot_result.render(tmp_path / "sheet.png", size=256)
    img = np.asarray(Image.open(path).convert("RGB"), dtype=np.float64)
    assert img.shape == (512, 1024, 3)  # four views, and the close-up beside them
    for quad in (img[:256, :256], img[:256, 256:], img[256:, :256], img[256:, 256:]):
        model = (quad < 250).any(axis=2)
        assert 0.1 < model.mean() < 0.9  # the model fills a sensible part of each view
        assert quad[model].std(axis=0).mean() > 10  # texture visible, not a flat colour
    close = img[:, 512:]
    assert (close < 250).any(axis=2).mean() > 0.97  # the surface fills the close-up
    assert close.std(axis=(0, 1)).mean() > 20  # cells and membranes, not a tint


def test_bad_tiles_parameter_names_it():
    with pytest.raises(ParameterError, match="parameter 'tiles' - value 'plaid'"):
        texture(SPOT, "plaid", scale=0.05)
    with pytest.raises(ParameterError, match="'conditions'"):
        texture(SPOT, "cells", scale=0.05, conditions=0)


def test_cli_texture_writes_outputs_and_refuses_bad_input(tmp_path):
    out = tmp_path / "spot.glb"
    cmd = [sys.executable, "-m", "tritex.cli", "texture", str(SPOT), "--scale", "0.05",
           "--tile-size", "64", "-o", str(out), "--report", str(tmp_path / "r.json"),
           "--render", str(tmp_path / "r.png")]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json", "r.png", "spot.glb"]
    assert json.loads((tmp_path / "r.json").read_text())["timings_s"]["export"] > 0
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\n")
    proc = subprocess.run([sys.executable, "-m", "tritex.cli", "texture", str(bad), "-o",
                           str(tmp_path / "bad.glb")], capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "bad.glb").exists()


def test_cli_batch_textures_each_mesh_and_reports_failures(tmp_path):
    import shutil

    src = tmp_path / "in"
    src.mkdir()
    shutil.copy(SPOT, src / "a.obj")
    shutil.copy(SPOT, src / "b.obj")
    (src / "bad.obj").write_text("v 0 0 0\n")
    outs = {}
    for jobs in ("1", "2"):
        out = tmp_path / f"out{jobs}"
        proc = subprocess.run([sys.executable, "-m", "tritex.cli", "texture", str(src),
                               "--scale", "0.06", "--tile-size", "64", "--jobs", jobs,
                               "-o", str(out)], capture_output=True, text=True)
        assert proc.returncode == 2 and "bad.obj: failed" in proc.stderr
        assert "1 of 3 meshes failed" in proc.stderr
        assert sorted(p.name for p in out.iterdir()) == ["a.glb", "b.glb"]
        outs[jobs] = (out / "a.glb").read_bytes()
    assert outs["1"] == outs["2"]  # the same output whatever the number of workers


def test_no_opengl_says_so_and_still_writes_the_rest(tmp_path, monkeypatch, capsys):
    from tritex.cli import main
    from tritex.render import contact_sheet

    def no_context():
        raise contact_sheet.RenderUnavailable("no OpenGL context could be made for the render")

    monkeypatch.setattr(contact_sheet, "_context", no_context)
    rc = main(["texture", str(SPOT), "--scale", "0.06", "--tile-size", "64",
               "-o", str(tmp_path / "s.glb"), "--render", str(tmp_path / "s.png"),
               "--report", str(tmp_path / "s.json")])
    assert rc == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.glb", "s.json"]
    err = capsys.readouterr().err.strip().splitlines()
    # Notes only (spot's ears are refined at this scale), one of them saying so.
    assert all(line.startswith("tritex: note:") for line in err)
    assert sum("no OpenGL context" in line for line in err) == 1


def test_a_written_glb_loads_back_as_input(spot_result, tmp_path):
    from tritex import load_mesh

    spot_result.save(tmp_path / "spot.glb")
    mesh = load_mesh(tmp_path / "spot.glb")
    # Vertices split per patch in the file weld back into one closed surface.
    assert mesh.n_components == 1 and mesh.boundary_loops == []
    assert mesh.area == pytest.approx(spot_result.mesh.area, rel=1e-5)


def test_no_visible_repetition_on_a_flat_square(tmp_path):
    """Issue 5: the outside checker's autocorrelation peak beyond lag 0.05 stays <= 0.25 (one
    image repeated with period 0.1 scores 0.83, an unrepeated image 0.07)."""
    tool = str(outside_tool("check_periodicity.py"))
    plane, out = tmp_path / "plane.obj", tmp_path / "plane.glb"
    subprocess.run([sys.executable, tool, "--make-plane", str(plane), "64"], check=True)
    texture(plane, edge_length=0.1).save(out)
    figures = outside_check("check_periodicity.py", out, 0.05)
    assert figures["uncovered"] == 0.0 and figures["peak"] <= 0.25


def test_cli_says_when_the_texture_mesh_was_drawn_again(tmp_path, capsys):
    from tests.conftest import shared_mesh_path
    from tritex.cli import main

    # The alligator at 0.12 with seed 1 does not tile; seed 2 does
    # (tests/surface/tiling/test_draws.py).
    rc = main(["texture", str(shared_mesh_path("alligator")), "--scale", "0.12", "--seed", "1",
               "--tile-size", "64", "-o", str(tmp_path / "a.glb"),
               "--report", str(tmp_path / "a.json")])
    assert rc == 0
    notes = [line for line in capsys.readouterr().err.splitlines() if "drawn 2 times" in line]
    assert len(notes) == 1 and "seed 2 instead of 1" in notes[0]
    tm = json.loads((tmp_path / "a.json").read_text())["texture_mesh"]
    assert tm["seed"] == 2 and tm["failed_draws"][0]["seed"] == 1
    v = validate_gltf(tmp_path / "a.glb")
    assert v["errors"] == 0 and v["warnings"] == 0, v["messages"]
