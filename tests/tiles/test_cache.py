"""Generated tile sets cached on disk: read back exactly, keyed by their parameters, and never
in the way (an unreadable entry is made again, an unwritable folder skipped, "off" honoured)."""

import json

import numpy as np
import pytest

from tritex.tiles import generate_tileset
from tritex.tiles.cache import CACHE_ENV, cache_folder, cached_tileset

PARAMS = {"preset": "cells", "conditions": 1, "tile_size": 64, "seed": 3}


def maker(calls):
    def make():
        calls.append(1)
        return generate_tileset(preset="cells", conditions=1, tile_size=64, seed=3)
    return make


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    return tmp_path / "tilesets"


def test_a_cached_set_reads_back_exactly_and_is_made_once(folder):
    calls = []
    made = cached_tileset(PARAMS, maker(calls))
    read = cached_tileset(PARAMS, maker(calls))
    assert len(calls) == 1 and len(list(folder.iterdir())) == 1
    for name in ("atlas", "corners_px", "signatures", "corner_materials"):
        a, b = getattr(made, name), getattr(read, name)
        assert a.dtype == b.dtype and np.array_equal(a, b)  # bit for bit, corners unrounded
    assert read.generator == json.loads(json.dumps(made.generator))  # as tileset.json has it
    assert np.array_equal(read.conditions.signatures(), made.conditions.signatures())
    assert (read.tile_size_px, read.gutter_px) == (made.tile_size_px, made.gutter_px)


def test_other_parameters_are_another_entry(folder):
    calls = []
    cached_tileset(PARAMS, maker(calls))
    cached_tileset({**PARAMS, "seed": 4}, maker(calls))
    assert len(calls) == 2 and len(list(folder.iterdir())) == 2


def test_an_unreadable_entry_is_made_again(folder):
    calls = []
    cached_tileset(PARAMS, maker(calls))
    (entry,) = folder.iterdir()
    (entry / "meta.json").write_text("{not json")
    assert cached_tileset(PARAMS, maker(calls)).atlas.shape and len(calls) == 2


def test_off_and_an_unwritable_folder_only_cost_the_cache(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setenv(CACHE_ENV, "off")
    assert cache_folder() is None
    cached_tileset(PARAMS, maker(calls))
    blocked = tmp_path / "file"
    blocked.write_text("")  # a file where the cache folder would go
    monkeypatch.setenv(CACHE_ENV, str(blocked))
    cached_tileset(PARAMS, maker(calls))
    assert len(calls) == 2


def test_without_the_variable_the_cache_is_the_users(monkeypatch, tmp_path):
    monkeypatch.delenv(CACHE_ENV, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache_folder() == tmp_path / "tritex" / "tilesets"
