"""Texture mesh and tiling with other draws where one does not tile (surface/tiled.py)."""

import pytest

from tests.conftest import shared_mesh
from tritex import Options
from tritex.errors import TilingError
from tritex.surface.tiling import draws as tiled

DEFAULTS = Options()


def _failing_until(monkeypatch, tiles):
    """Make ``tile_surface`` fail unless ``tiles(seed, edge_length)``; returns the calls."""
    calls = []
    real = tiled.tile_surface

    def tile_surface(mesh, tm, options):
        seed = calls_seed[-1]
        calls.append((seed, tm.edge_length))
        if not tiles(seed, tm.edge_length):
            raise TilingError("mesh: 3 geodesic texture edges still cross after 12 repair rounds")
        return real(mesh, tm, options=options)

    calls_seed = []
    real_tm = tiled.texture_mesh

    def texture_mesh(mesh, *, edge_length, seed, options):
        calls_seed.append(seed)
        return real_tm(mesh, edge_length=edge_length, seed=seed, options=options)

    monkeypatch.setattr(tiled, "tile_surface", tile_surface)
    monkeypatch.setattr(tiled, "texture_mesh", texture_mesh)
    return calls


def test_first_draw_that_tiles_is_kept(monkeypatch):
    mesh = shared_mesh("spot")
    calls = _failing_until(monkeypatch, lambda seed, length: seed == 7)
    result = tiled.tiled_surface(mesh, scale=0.05, seed=5)
    length = 0.05 * mesh.diagonal
    assert calls == [(5, length), (6, length), (7, length)]
    assert result.seed == 7 and [a.seed for a in result.failed] == [5, 6]
    assert result.tiling.texture_mesh.mesh is mesh
    (note,) = result.notes()
    assert "drawn 3 times (seed 7 instead of 5)" in note


def test_finer_lengths_after_every_seed_failed(monkeypatch):
    mesh = shared_mesh("spot")
    length = 0.05 * mesh.diagonal
    calls = _failing_until(monkeypatch, lambda seed, l: l < length / 1.2)
    result = tiled.tiled_surface(mesh, scale=0.05)
    assert len(calls) == DEFAULTS.tiling.seed_tries + 1
    assert calls[-1] == (0, pytest.approx(length / DEFAULTS.texture_mesh.remesh.refine_factor))
    assert "edge length" in result.notes()[0]


def test_no_draw_tiles(monkeypatch):
    calls = _failing_until(monkeypatch, lambda seed, length: False)
    with pytest.raises(TilingError, match="texture meshes were drawn"):
        tiled.tiled_surface(shared_mesh("woody"), scale=0.05)
    assert len(calls) == DEFAULTS.tiling.seed_tries * (DEFAULTS.tiling.finer_tries + 1)


def test_a_draw_that_does_not_tile_is_drawn_again():
    # The alligator at 0.12 (L = 122 on a body 176 tall): seed 1 leaves 62 crossing edges,
    # seed 2 tiles.
    result = tiled.tiled_surface(shared_mesh("alligator"), scale=0.12, seed=1)
    assert result.seed == 2 and len(result.failed) == 1
    assert "still cross" in result.failed[0].reason
    assert result.tiling.figures.crossing_chords == 0
    assert not any(tiled.tiled_surface(shared_mesh("spot"), scale=0.05).notes())


def test_a_scale_wider_than_the_surface_is_refined():
    # The alligator is 176 units tall: at scale 0.25 (L = 254) 13.7% of it maps with
    # distortion over 10, for every seed; 1.4 times finer tiles (p95 3.24).
    result = tiled.tiled_surface(shared_mesh("alligator"), scale=0.25)
    assert len(result.failed) == DEFAULTS.tiling.seed_tries
    assert result.texture_mesh.edge_length == pytest.approx(0.25 * 1015.37 / 1.4, rel=1e-4)
    assert "distortion above 10" in result.notes()[0]
    assert result.tiling.figures.distortion["conformal_p95"] < 3.5
