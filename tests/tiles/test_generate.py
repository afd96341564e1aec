import numpy as np
import pytest

from tests.outside_checkers import check_tileset, outside_check
from tests.tiles.conftest import SMALL, small_tileset
from tritex.errors import ParameterError
from tritex.metrics.tile_continuity import edge_errors
from tritex.tiles import PRESETS, generate_tileset
from tritex.tiles.atlas import apron_px
from tritex.tiles.frames import CORNERS
from tritex.tiles.generate import material_weights
from tritex.tiles.options import MaterialOptions

RADIUS = MaterialOptions().blend_radius


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_every_preset_is_complete_and_not_flat(preset):
    ts = small_tileset(None, preset)
    assert len(ts) == 4 and ts.atlas.dtype == np.uint8
    # Per-tile standard deviation: no constant tiles.
    for k in range(len(ts)):
        px = np.round(ts.tile_px(k, np.random.default_rng(k).dirichlet([1, 1, 1], 400)
                                 @ CORNERS)).astype(int)
        assert ts.atlas[px[:, 1], px[:, 0]].std() > 6.0


def test_same_seed_same_atlas_other_seed_other_atlas():
    a = generate_tileset("worley", conditions=2, seed=4, **SMALL)
    b = generate_tileset("worley", conditions=2, seed=4, **SMALL)
    c = generate_tileset("worley", conditions=2, seed=5, **SMALL)
    assert np.array_equal(a.atlas, b.atlas) and not np.array_equal(a.atlas, c.atlas)


def test_counts_with_variants_and_materials():
    assert len(small_tileset(conditions=4)) == 24
    assert len(small_tileset(conditions=2, variants=3)) == 12
    ts = small_tileset(conditions=1, materials=("forest", "ground"))
    assert len(ts) == 4 and ts.conditions.materials == ("forest", "ground")


def test_materials_by_preset():
    ts = generate_tileset(conditions=1, materials={"a": "cells", "b": "fbm"}, **SMALL)
    assert len(ts) == 4
    assert ts.generator["preset"] == {"a": "cells", "b": "fbm"}


def test_material_weights_keep_corners_and_edges_exact():
    mats = np.array([0, 1, 1])
    w = material_weights(CORNERS, mats, 2, RADIUS)
    np.testing.assert_allclose(w, [[1, 0], [0, 1], [0, 1]])
    # On edge 0 (corners 0 and 1) the opposite corner does not count, whatever it holds.
    p = np.column_stack([np.linspace(0, 1, 11), np.full(11, -0.05)])
    np.testing.assert_allclose(material_weights(p, np.array([0, 1, 0]), 2, RADIUS),
                               material_weights(p, np.array([0, 1, 1]), 2, RADIUS))


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"tile_size": 3}, "parameter 'tile_size' - value '3' is outside the range of 16-4096"),
    ({"gutter": 1}, "parameter 'gutter' - value '1' is outside the range of 2-64"),
    ({"tile_size": 32, "gutter": 8}, "parameter 'gutter' - value '8' is outside the range"),
    ({"variants": 0}, "parameter 'variants'"),
    ({"density": 1}, "parameter 'density' - value '1' is outside the range of 2-400"),
    ({"kind": "wood"}, "parameter 'kind'"),
    ({"preset": "nope"}, "parameter 'preset' - value 'nope' is not one of"),
    ({"kind": "perlin", "preset": "cells"}, "is a worley preset, not perlin"),
    ({"kind": "perlin", "density": 10}, "parameter 'density' does not apply to perlin"),
    ({"octaves": 0}, "parameter 'octaves'"),
    ({"ramp": "#zzzzzz"}, "parameter 'ramp'"),
    ({"conditions": 0}, "parameter 'conditions'"),
])
def test_parameters_are_checked(kwargs, message):
    kwargs = {"tile_size": 64, "gutter": 4, **kwargs}
    with pytest.raises(ParameterError, match=message.replace("(", r"\(").replace(")", r"\)")):
        generate_tileset(**kwargs)


@pytest.mark.parametrize("preset", ["cracks", "lava"])
def test_worst_presets_are_continuous_at_256_px(preset):
    # The outside checker's figure (issue 4): edge pairs that may meet, t in [0.1, 0.9], on the
    # edge and 1-2 px either side, max <= 3/255 (sharp detail next to the edges once reached 3.5).
    ts = generate_tileset(preset=preset, conditions=4, tile_size=256, seed=0)
    err = edge_errors(ts, np.linspace(0.1, 0.9, 33), (0.0, 1.0, 2.0, -1.0, -2.0))
    assert err.max() <= 3.0 and err.mean() <= 0.5


def test_material_transition_tiles_keep_contrast_and_stay_continuous(tmp_path):
    generate_tileset(materials={"forest": "fbm", "ground": "stone"}, conditions=1,
                     tile_size=256).save(tmp_path)
    # Held at seed 0 with the apron and picked Perlin draws.
    assert outside_check("check_homogeneity.py", tmp_path)["worst"] <= 0.06
    continuity = check_tileset(tmp_path)
    assert continuity["edge_error_mean"] <= 0.5 and continuity["edge_error_max"] <= 3


@pytest.mark.parametrize("preset", ["fbm", "cells"])
def test_atlas_is_shaded_out_to_the_apron(preset):
    # Beyond the gutter the tile's field goes on to the apron, not the flat fill.
    ts = generate_tileset(preset=preset, conditions=2, tile_size=256)
    outer = apron_px(256, ts.gutter_px)
    assert outer > ts.gutter_px
    t = np.linspace(0.3, 0.7, 60)
    for k in range(len(ts)):
        out = np.column_stack([t, np.full_like(t, -(outer - 2) / 256)])  # below edge 0
        px = np.floor(ts.tile_px(k, out)).astype(int)
        assert ts.atlas[px[:, 1], px[:, 0]].std(axis=0).max() > 2.0
