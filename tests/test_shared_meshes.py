"""Issue 5's figures on every shared mesh: textured end to end at scale 0.03, default tiles.

Coverage, seams and flips are the issue's limits, in the report and by the outside checker on
the .glb; distortion is held to what was measured, +0.03 (issue 5 asks conformal p95 <= 1.5,
reached on every shared mesh).
"""

import pytest

from tests.conftest import ALL_MESHES, shared_mesh_path
from tests.gltf_check import validate_gltf
from tests.outside_checkers import check_glb
from tritex import texture

CONFORMAL_P95_MEASURED = {  # at 0.03, harmonic UV, +0.03
    "spot": 1.35, "woody": 1.39, "alligator": 1.38, "fandisk": 1.33, "rocker-arm": 1.33,
    "stanford-bunny": 1.34, "armadillo": 1.46,
}


@pytest.mark.parametrize("name", ALL_MESHES)
def test_shared_mesh_textures_at_the_default_scale(name, tmp_path):
    result = texture(shared_mesh_path(name), "cells", scale=0.03, tile_size=128)
    r = result.report
    assert r["coverage"]["faces_without_patch"] == 0
    assert r["coverage"]["patches_without_tile"] == 0
    assert r["coverage"]["crossing_chords"] == 0
    assert r["seams"]["color_error_mean"] <= 1.0 and r["seams"]["color_error_max"] <= 8.0
    assert r["seams"]["uv_mismatch_px_max"] <= 0.5
    assert r["distortion"]["flipped_faces"] == 0
    assert r["distortion"]["conformal_p95"] <= CONFORMAL_P95_MEASURED[name]
    result.save(tmp_path / "out.glb")
    v = validate_gltf(tmp_path / "out.glb")
    assert v["errors"] == 0 and v["warnings"] == 0, v["messages"]
    check = check_glb(tmp_path / "out.glb")  # float32 UVs: a face flat in UV reads as flipped
    assert check["flipped_faces"] == 0 and check["seam_error_mean"] <= 1.0
