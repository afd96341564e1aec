import json

import numpy as np
import pytest

from tests.outside_checkers import check_tileset
from tests.tiles.conftest import small_tileset
from tritex.errors import TileSetError
from tritex.tiles import generate_tileset, load_tileset


def test_round_trip(tmp_path):
    ts = small_tileset(conditions=3, materials=None)
    ts.save(tmp_path)
    again = load_tileset(tmp_path)
    assert np.array_equal(again.atlas, ts.atlas)
    np.testing.assert_allclose(again.corners_px, ts.corners_px, atol=1e-6)
    assert np.array_equal(again.signatures, ts.signatures)
    assert again.conditions == ts.conditions
    spec = json.loads((tmp_path / "tileset.json").read_text())
    assert spec["format"] == "tritex-tileset/1" and spec["gutter_px"] == 4
    assert spec["conditions"]["complement"] == [1, 0, 2]


def test_missing_and_malformed(tmp_path):
    with pytest.raises(TileSetError, match="no tileset.json"):
        load_tileset(tmp_path)
    (tmp_path / "tileset.json").write_text("{")
    with pytest.raises(TileSetError, match="not valid JSON"):
        load_tileset(tmp_path)
    (tmp_path / "tileset.json").write_text(json.dumps({"format": "other"}))
    with pytest.raises(TileSetError, match="format"):
        load_tileset(tmp_path)


@pytest.mark.parametrize(("kind", "preset"), [("worley", "cells"), ("perlin", "fbm")])
def test_outside_checker_passes(tmp_path, kind, preset):
    # The consumer's own tool (shared/tools/check_tileset.py), at a realistic tile size; the
    # issue's limits: mean <= 0.5, max <= 3 (of 255).
    generate_tileset(kind, preset, conditions=2, tile_size=160, gutter=6, seed=1).save(tmp_path)
    fig = check_tileset(tmp_path)
    assert fig["signatures_missing"] == 0
    assert fig["edge_error_mean"] <= 0.5 and fig["band_error_mean"] <= 0.5
    assert fig["edge_error_max"] <= 3.0
    assert fig["tile_std"] > 10.0
