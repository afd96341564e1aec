"""Photo tile sets with node materials (issue 8): one photo per material, transition strips
joined by a seam, counts, continuity (outside checker and whole edges), the look of each pure
tile, transitions showing both photos, parameter checks, the CLI."""

from __future__ import annotations

import json
from functools import cache

import numpy as np
import pytest

from tests.conftest import photo_path
from tests.outside_checkers import check_tileset
from tritex.cli import main
from tritex.errors import ParameterError, TileSetError
from tritex.metrics.photo_tiles import material_figures
from tritex.metrics.tile_continuity import edge_figures
from tritex.tiles import tileset_from_images
from tritex.tiles.exemplar_materials import JoinedStrip, material_tiles
from tritex.tiles.options import TileOptions


@cache
def forest_ground(tile_size: int = 256, gutter: int = 8):
    # 256 px tiles, as the photo look limits of issue 6 (one tile is a small sample at 128).
    return material_tiles({"forest": photo_path("grass"), "ground": photo_path("gravel")},
                          conditions=1, tile_size=tile_size, gutter=gutter, seed=0)


def test_counts_and_corner_materials():
    ts = forest_ground().tileset
    assert ts.conditions.materials == ("forest", "ground")
    assert len(ts) == 4  # the paper's forest-and-ground set (section 2.3, Figure 5)
    kinds = sorted(tuple(sorted(m)) for m in ts.corner_materials.tolist())
    assert kinds == [(0, 0, 0), (0, 0, 1), (0, 1, 1), (1, 1, 1)]
    for sig, mats in zip(ts.signatures, ts.corner_materials, strict=True):
        assert mats.tolist() == ts.conditions.corner_materials(sig).tolist()


def test_outside_checker_continuity(tmp_path):
    # The checker knows no materials (it reports the missing material-free signatures); its
    # continuity figures hold the limits.
    forest_ground().tileset.save(tmp_path)
    fig = check_tileset(tmp_path)
    assert fig["tiles"] == 4
    assert fig["edge_error_mean"] <= 0.5 and fig["band_error_mean"] <= 0.5
    assert fig["edge_error_max"] <= 3.0


def test_whole_edge_continuity():
    fig = edge_figures(forest_ground().tileset)
    assert fig["mean"] <= 0.5
    assert fig["max"] <= 3.5 and fig["corner_max"] <= 3.5


def test_pure_tiles_look_like_their_photo_and_transitions_show_both():
    figs = material_figures(forest_ground())
    pure = [f for f in figs if len(set(f["materials"])) == 1]
    mixed = [f for f in figs if len(set(f["materials"])) == 2]
    assert len(pure) == 2 and len(mixed) == 2
    for f in pure:  # issue 6 limits, per tile against its own material's photo
        assert f["share"][f["materials"][0]] == 1.0
        assert np.all(np.abs(np.array(f["mean_ratio"]) - 1.0) <= 0.05), f
        assert np.all(np.abs(np.array(f["std_ratio"]) - 1.0) <= 0.20), f
    for f in mixed:
        assert min(f["share"].values()) >= 0.15, f
        # The material of two corners covers more of the tile than the other's.
        majority = max(set(f["materials"]), key=f["materials"].count)
        assert f["share"][majority] > 0.5, f


def test_transition_strip_changes_photo_at_one_seam():
    result = forest_ground()
    ts = result.tileset
    from tritex.tiles.exemplar_materials import material_strips

    assert any(t.ends == (0, 1) for t in ts.conditions.edge_types)
    # Rebuilt from the same seed: the same strips (computed once per edge type).
    options = TileOptions()
    strips = material_strips(result.photos, ts.conditions, ts.tile_size_px,
                             ts.gutter_px + options.band.extra_px + 2.0, 0, options)
    joined = [s for s in strips if isinstance(s, JoinedStrip)]
    assert len(joined) == 1
    x = np.linspace(0.0, 1.0, 101)
    shown = joined[0].materials(np.column_stack([x, np.zeros_like(x)]))
    assert shown[0] == 0 and shown[-1] == 1 and np.count_nonzero(np.diff(shown)) == 1


def test_deterministic_and_array_input():
    from PIL import Image

    grass = np.asarray(Image.open(photo_path("grass")), dtype=np.float64) / 255.0
    gravel = np.asarray(Image.open(photo_path("gravel")), dtype=np.float64) / 255.0
    a = tileset_from_images({"forest": grass, "ground": gravel}, conditions=1, tile_size=64,
                            gutter=4, seed=3)
    b = tileset_from_images({"forest": grass, "ground": gravel}, conditions=1, tile_size=64,
                            gutter=4, seed=3)
    assert np.array_equal(a.atlas, b.atlas)
    c = tileset_from_images({"forest": grass, "ground": gravel}, conditions=2, variants=2,
                            tile_size=64, gutter=4, seed=3)
    assert len(c) == 2 * len(c.conditions.signatures())


def test_parameter_and_file_errors(tmp_path):
    with pytest.raises(ParameterError, match="'photos'"):
        material_tiles([photo_path("grass")], conditions=1)
    with pytest.raises(TileSetError, match="does not exist"):
        material_tiles({"forest": tmp_path / "missing.png"}, conditions=1)
    with pytest.raises(ParameterError, match="'variants'"):
        material_tiles({"forest": photo_path("grass")}, variants=0)


def test_cli_materials_from_photos(tmp_path, capsys):
    out = tmp_path / "fg"
    rc = main(["tiles", "--materials",
               f"forest={photo_path('grass')},ground={photo_path('gravel')}",
               "--conditions", "1", "--tile-size", "64", "--gutter", "4", "-o", str(out),
               "--quiet"])
    assert rc == 0
    spec = json.loads((out / "tileset.json").read_text())
    assert spec["materials"] == ["forest", "ground"] and len(spec["tiles"]) == 4
    assert (out / "contact.png").exists() and (out / "assembled.png").exists()
    rc = main(["tiles", "--materials", f"forest={photo_path('grass')},ground=stone",
               "-o", str(tmp_path / "mixed"), "--quiet"])
    assert rc == 2 and "'--materials'" in capsys.readouterr().err
