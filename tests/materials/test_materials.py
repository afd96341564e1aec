"""Material maps, texture-vertex materials and the end-to-end agreement (tritex.materials)."""

import importlib.util

import numpy as np
import pytest

from tests.conftest import REPO
from tritex import ParameterError, load_mesh, texture, texture_mesh
from tritex.materials import material_probabilities, texture_vertex_materials

RULE = "ground: slope > 35 or height > 0.7; forest: else"


def load_example():
    spec = importlib.util.spec_from_file_location(
        "terrain", REPO / "examples" / "01_terrain_materials.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def terrain_file(tmp_path_factory):
    import trimesh

    v, f = load_example().fractal_terrain(n=48, seed=1)
    path = tmp_path_factory.mktemp("terrain") / "terrain.ply"
    colors = np.where(v[:, 1:2] > 0.15, [128, 128, 128, 255], [40, 160, 40, 255])
    trimesh.Trimesh(v, f, vertex_colors=colors.astype(np.uint8), process=False).export(path)
    return path


def test_npy_map_follows_file_vertices(terrain_file, tmp_path):
    mesh = load_mesh(terrain_file)
    import trimesh

    n_file = len(trimesh.load(terrain_file, process=False).vertices)
    w = np.zeros((n_file, 2))
    w[:, 1] = 1.0
    np.save(tmp_path / "w.npy", w)
    p = material_probabilities(mesh, tmp_path / "w.npy", ["a", "b"])
    assert p.shape == (len(mesh.vertices), 2) and np.allclose(p[:, 1], 1.0)
    np.save(tmp_path / "bad.npy", w[:5])
    with pytest.raises(ParameterError, match="one row per vertex"):
        material_probabilities(mesh, tmp_path / "bad.npy", ["a", "b"])


def test_colors_map_goes_to_the_nearest_key(terrain_file):
    mesh = load_mesh(terrain_file)
    keys = [[40, 160, 40], [128, 128, 128]]
    p = material_probabilities(mesh, "colors", ["forest", "ground"], key_colors=keys)
    high = mesh.vertices[:, 1] > 0.15
    assert (np.argmax(p, axis=1) == high).mean() > 0.99


def test_modes_at_texture_vertices(terrain_file):
    mesh = load_mesh(terrain_file)
    tm = texture_mesh(mesh, scale=0.1)
    p = material_probabilities(mesh, RULE, ["forest", "ground"])
    assert texture_vertex_materials(tm, p, "random") is None
    q = texture_vertex_materials(tm, p, "probability")
    assert q.shape == (len(tm.host_face), 2) and np.allclose(q.sum(axis=1), 1.0)
    assert (texture_vertex_materials(tm, p, "argmax") == np.argmax(q, axis=1)).all()
    with pytest.raises(ParameterError, match="material_mode"):
        texture_vertex_materials(tm, p, "vote")


def test_rule_must_name_the_tile_sets_materials(terrain_file):
    with pytest.raises(ParameterError, match="name each material once"):
        material_probabilities(load_mesh(terrain_file), "rock: else", ["forest", "ground"])


def test_terrain_end_to_end_agreement_and_seams(terrain_file):
    # Regions wide enough to judge at this coarse scale: ground above mid height.
    result = texture(terrain_file, scale=0.04, conditions=1, tile_size=96,
                     materials={"forest": "scales", "ground": "stone"},
                     material_map="ground: height > 0.5; forest: else")
    assert len(result.tileset) == 4  # 2 materials, one symmetric condition: the paper's 4
    m = result.report["materials"]
    assert m["agreement"] >= 0.90 and m["area_evaluated"] > 0.1
    assert result.report["seams"]["color_error_mean"] <= 1.0
    assert set(np.unique(result.assignment.vertex_material)) == {0, 1}


def test_terrain_with_one_photo_per_material(terrain_file):
    from tests.conftest import photo_path

    result = texture(terrain_file, scale=0.05, conditions=1, tile_size=96,
                     materials={"forest": str(photo_path("grass")),
                                "ground": str(photo_path("gravel"))},
                     material_map="ground: height > 0.5; forest: else")
    assert len(result.tileset) == 4
    assert result.report["materials"]["agreement"] >= 0.90
    assert result.report["seams"]["color_error_mean"] <= 1.0
