import numpy as np
import pytest

from tests.tiles.conftest import meeting_edges
from tritex.errors import ParameterError
from tritex.tiles import ConditionSet
from tritex.tiles.frames import band_samples
from tritex.tiles.perlin import PerlinStyle, PerlinTexture, lattice_noise, node_table
from tritex.tiles.ramps import hex_ramp
from tritex.tolerances import TILE_BAND_TAPER

BAND = (11 / 256, 5 / 256)


@pytest.mark.parametrize("n", [2, 3])
@pytest.mark.parametrize("m", [5, 10, 40])
def test_octave_matches_exactly_across_every_edge_pair(n, m):
    cs = ConditionSet.from_count(n)
    sigs = cs.signatures()
    tables = [node_table(cs, s, m, BAND, np.uint64(9), 100 + k) for k, s in enumerate(sigs)]
    band = band_samples(BAND[0], 0.003, BAND[1], TILE_BAND_TAPER)
    for a, b, (ma, ta), (mb, tb) in meeting_edges(cs, sigs):
        fa = lattice_noise(tables[a], band @ ma.T + ta)
        fb = lattice_noise(tables[b], band @ mb.T + tb)
        np.testing.assert_allclose(fa, fb, atol=1e-10)


def test_corner_has_zero_value_and_gradient():
    cs = ConditionSet.from_count(2)
    t = node_table(cs, [0, 0, 1], 10, BAND, np.uint64(1), 5)
    eps = 1e-5
    p = np.array([[0.0, 0.0], [eps, 0.0], [0.0, eps], [1.0, 0.0], [1 - eps, 0.0]])
    v = lattice_noise(t, p)
    assert abs(v[0]) < 1e-12 and abs(v[3]) < 1e-12
    assert abs(v[1] - v[0]) / eps < 1e-3 and abs(v[2] - v[0]) / eps < 1e-3


def test_coarse_octave_frees_the_nodes_next_to_a_corner():
    # With the kernel inside the lattice triangle and a narrow band near corners, the coarsest
    # octave's six neighbours of each corner are free (strip or tile nodes): no star there.
    cs = ConditionSet.from_count(2)
    t = node_table(cs, [0, 0, 1], 5, BAND, np.uint64(1), 5)
    ab = np.argwhere(t.zone >= 4) + t.origin
    corners = np.array([[0, 0], [5, 0], [0, 5]])
    for c in corners:
        d = ab - c
        hexdist = np.maximum(np.abs(d).max(axis=1), np.abs(d.sum(axis=1)))
        assert not np.any(hexdist == 1)


def test_noise_is_not_flat():
    cs = ConditionSet.from_count(2)
    t = node_table(cs, [0, 1, 1], 10, BAND, np.uint64(2), 5)
    rng = np.random.default_rng(0)
    p = rng.random((4000, 2)) * [1.0, 0.85]
    assert 0.5 < lattice_noise(t, p).std() < 2.0


def test_too_coarse_frequency_is_refused():
    style = PerlinStyle(frequency=2, octaves=1, ramp=hex_ramp("#000000", "#ffffff"))
    with pytest.raises(ParameterError, match="parameter 'frequency'"):
        PerlinTexture(ConditionSet.from_count(2), style, (0.1, 0.02), 0, 256)


def test_unknown_mode_is_refused():
    with pytest.raises(ParameterError, match="parameter 'mode'"):
        PerlinStyle(frequency=5, octaves=1, ramp=hex_ramp("#000000", "#ffffff"), mode="wood")
