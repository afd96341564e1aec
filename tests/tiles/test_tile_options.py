"""Tile options: defaults as the tiles were made before the options existed, every knob checked
against its range, and a changed knob changing both the tiles and the cache entry."""

from dataclasses import replace

import numpy as np
import pytest

from tritex.errors import ParameterError
from tritex.options_fields import knob_values, with_overrides
from tritex.tiles import TileOptions, generate_tileset
from tritex.tiles.cache import CACHE_ENV, cache_key, cached_tileset
from tritex.tiles.options import (
    BandOptions,
    MaterialOptions,
    PerlinOptions,
    PhotoOptions,
    PrefilterOptions,
    TemplateOptions,
    WorleyOptions,
)

PARAMS = {"preset": "cells", "conditions": 1, "tile_size": 64, "seed": 0}


def test_defaults_are_the_values_the_tiles_were_made_with():
    knobs = knob_values(TileOptions())
    assert knobs["band.extra_px"] == 3.0 and knobs["band.corner_px"] == 5.0
    assert knobs["band.max_band"] == 0.15 and knobs["band.taper"] == 0.3
    assert knobs["worley.packing"] == 0.7 and knobs["worley.candidates_per_area"] == 20
    assert knobs["perlin.kernel"] == 0.8 and knobs["perlin.scale"] == 21.5
    assert knobs["prefilter.radius_px"] == 1.0 and knobs["prefilter.centre"] == 0.25
    assert knobs["materials.blend_radius"] == 0.7
    assert knobs["photo.cut_cycles"] == 2 and knobs["photo.seam_penalty"] == 0.002
    assert knobs["template.grey"] == 128 and knobs["template.max_error"] == 3.0


@pytest.mark.parametrize("options_type", [BandOptions, PrefilterOptions, WorleyOptions,
                                          PerlinOptions, MaterialOptions, PhotoOptions,
                                          TemplateOptions])
def test_every_default_lies_in_its_range(options_type):
    options_type()  # raises if a default is outside its own range


@pytest.mark.parametrize(("make", "name"), [
    (lambda: WorleyOptions(packing=0.95), "WorleyOptions.packing"),
    (lambda: WorleyOptions(candidates_per_area=0), "WorleyOptions.candidates_per_area"),
    (lambda: WorleyOptions(candidates_per_area=2.5), "WorleyOptions.candidates_per_area"),
    (lambda: PerlinOptions(kernel=0.5), "PerlinOptions.kernel"),
    (lambda: BandOptions(taper=0.5), "BandOptions.taper"),
    (lambda: PhotoOptions(interior_sources=0), "PhotoOptions.interior_sources"),
    (lambda: TemplateOptions(grey=300), "TemplateOptions.grey"),
])
def test_a_knob_out_of_range_is_refused_by_name(make, name):
    with pytest.raises(ParameterError, match=rf"'{name}'"):
        make()


def test_knobs_of_two_stages_that_do_not_fit_are_refused():
    # A band of 0.2 leaves the blend radius room up to sqrt(3)/2 - 0.2 = 0.666 only.
    with pytest.raises(ParameterError, match="MaterialOptions.blend_radius"):
        TileOptions(band=BandOptions(max_band=0.2))
    # The edge filter's reach (full + fade + 2 px) must stay within the corner band.
    with pytest.raises(ParameterError, match="PrefilterOptions.edge_full_px"):
        TileOptions(prefilter=PrefilterOptions(edge_full_px=3.0))


def test_dotted_overrides_reach_the_tile_knobs():
    options = with_overrides(TileOptions(), {"worley.packing": "0.6", "photo.cut_cycles": "3"})
    assert options.worley.packing == 0.6 and options.photo.cut_cycles == 3
    with pytest.raises(ParameterError, match="--option worley.packing"):
        with_overrides(TileOptions(), {"worley.packing": "2"})


def test_a_changed_knob_changes_the_tiles_and_the_cache_key(tmp_path, monkeypatch):
    changed = replace(TileOptions(), worley=WorleyOptions(packing=0.55))
    a = generate_tileset(preset="cells", conditions=1, tile_size=64, seed=0)
    b = generate_tileset(preset="cells", conditions=1, tile_size=64, seed=0,
                         options=TileOptions())
    c = generate_tileset(preset="cells", conditions=1, tile_size=64, seed=0, options=changed)
    assert np.array_equal(a.atlas, b.atlas)  # None is the defaults
    assert not np.array_equal(a.atlas, c.atlas)
    assert cache_key(PARAMS) == cache_key(PARAMS, TileOptions())
    assert cache_key(PARAMS) != cache_key(PARAMS, changed)
    # So the cache never hands back the set made with other options.
    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    calls = []

    def make(options):
        def run():
            calls.append(options)
            return generate_tileset(**PARAMS, options=options)
        return run

    first = cached_tileset(PARAMS, make(TileOptions()), TileOptions())
    other = cached_tileset(PARAMS, make(changed), changed)
    again = cached_tileset(PARAMS, make(changed), changed)
    assert len(calls) == 2 and len(list((tmp_path / "tilesets").iterdir())) == 2
    assert np.array_equal(first.atlas, a.atlas) and np.array_equal(other.atlas, c.atlas)
    assert np.array_equal(again.atlas, c.atlas)
