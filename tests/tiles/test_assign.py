import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from tests.tiles.conftest import fake_tileset, graph, triangle_graphs
from tritex.errors import ParameterError, TileSetError
from tritex.tiles import ConditionSet, assign

DATA = Path(__file__).parent / "data"


def test_one_triangle_hand_computed():
    # One triangle, labels E0 (0) / Ē0 (1): its sides get labels (p0, p1, p2) and the chosen
    # tile with rotation r must satisfy s[(j + r) % 3] == p[j].
    ts = fake_tileset(ConditionSet.from_count(2))
    a = assign(graph([[0, 1, 2]]), ts, seed=3)
    p = a.triangle_labels[0]
    s = ts.signatures[a.tile[0]]
    r = a.rotation[0]
    assert [s[(j + r) % 3] for j in range(3)] == p.tolist()
    # Sides 0 -> 1 and 1 -> 2 run forward (low to high index), side 2 -> 0 backwards.
    assert p[0] == a.edge_label[0] and p[1] == a.edge_label[2]
    assert p[2] == ts.conditions.complement[a.edge_label[1]]


def test_two_triangles_see_complementary_labels():
    ts = fake_tileset(ConditionSet.from_count(4))
    for seed in range(20):
        a = assign(graph([[0, 1, 2], [2, 1, 3]]), ts, seed=seed)
        # Shared edge 1-2: side 1 of the first triangle, side 0 of the second.
        assert a.triangle_labels[1, 0] == ts.conditions.complement[a.triangle_labels[0, 1]]


@pytest.mark.parametrize("name", ["hexagon", "sphere", "fan9", "two_components"])
@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_invariants_on_triangle_graphs(name, n):
    ts = fake_tileset(ConditionSet.from_count(n), variants=2)
    tris = triangle_graphs()[name]
    a = assign(graph(tris), ts, seed=7)
    _check_assignment(a, tris, ts)


def test_materials_are_respected():
    cs = ConditionSet.with_materials(["a", "b"], 2)
    ts = fake_tileset(cs)
    tris = triangle_graphs()["sphere"]
    a = assign(graph(tris), ts, seed=1)
    _check_assignment(a, tris, ts)
    # Tile corner (j + r) % 3 shows triangle corner j: its material is that vertex's.
    for t, tri in enumerate(tris):
        mats = ts.corner_materials[a.tile[t]]
        for j in range(3):
            assert mats[(j + a.rotation[t]) % 3] == a.vertex_material[tri[j]]


def test_given_materials_and_probabilities():
    cs = ConditionSet.with_materials(["a", "b"], 1)
    ts = fake_tileset(cs)
    tris = triangle_graphs()["hexagon"]
    nv = tris.max() + 1
    fixed = np.arange(nv) % 2
    assert assign(graph(tris), ts, seed=0, materials=fixed).vertex_material.tolist() == \
        fixed.tolist()
    only_b = np.tile([0.0, 1.0], (nv, 1))
    assert np.all(assign(graph(tris), ts, seed=0, materials=only_b).vertex_material == 1)
    with pytest.raises(ParameterError, match="parameter 'materials'"):
        assign(graph(tris), ts, seed=0, materials=np.full(nv, 5))
    with pytest.raises(ParameterError, match="parameter 'materials'"):
        assign(graph(tris), ts, seed=0, materials=np.zeros((nv, 2)))


def test_deterministic_per_seed_and_varied_across_seeds():
    ts = fake_tileset(ConditionSet.from_count(2), variants=3)
    tris = triangle_graphs()["sphere"]
    a, b = assign(graph(tris), ts, seed=5), assign(graph(tris), ts, seed=5)
    assert np.array_equal(a.tile, b.tile) and np.array_equal(a.rotation, b.rotation)
    c = assign(graph(tris), ts, seed=6)
    assert not np.array_equal(a.tile, c.tile)
    # Every variant is used.
    assert len(np.unique(a.tile)) == len(ts.signatures)


def test_incomplete_set_is_refused_with_the_missing_signatures():
    cs = ConditionSet.from_count(2)
    ts = SimpleNamespace(conditions=cs, signatures=cs.signatures()[:2])
    with pytest.raises(TileSetError, match=r"2 of 4 signatures have no tile \(\(E0, E0', E0'\)"):
        assign(graph([[0, 1, 2]]), ts, seed=0)


def test_malformed_triangles_are_refused():
    ts = fake_tileset(ConditionSet.from_count(2))
    with pytest.raises(ParameterError, match="parameter 'texture_mesh'"):
        assign(graph(np.zeros((3, 2))), ts, seed=0)
    with pytest.raises(ParameterError, match="negative"):
        assign(graph([[0, -1, 2]]), ts, seed=0)


def test_seeded_regression():
    # Stored once from this code; order is part of the contract (per triangle). Never update
    # the file just to make the test pass: a change here changes every textured output.
    ts = fake_tileset(ConditionSet.from_count(2), variants=2)
    a = assign(graph(triangle_graphs()["hexagon"]), ts, seed=0)
    want = json.loads((DATA / "assign_hexagon3_seed0.json").read_text())
    assert a.tile.tolist() == want["tile"] and a.rotation.tolist() == want["rotation"]


def _check_assignment(a, tris, ts):
    cs = ts.conditions
    assert a.tile.shape == a.rotation.shape == (len(tris),)
    assert a.tile.dtype == np.int64 and set(np.unique(a.rotation)) <= {0, 1, 2}
    # The tile turned by r fits the triangle's labels (shared/DESIGN.md section 2).
    sig = ts.signatures[a.tile]
    turned = sig[np.arange(len(tris))[:, None], (np.arange(3)[None, :] + a.rotation[:, None]) % 3]
    assert np.array_equal(turned, a.triangle_labels)
    # Across every interior edge the two sides carry complementary labels.
    side = {}
    for t, tri in enumerate(tris):
        for j in range(3):
            side[(int(tri[j]), int(tri[(j + 1) % 3]))] = a.triangle_labels[t, j]
    for (u, v), lab in side.items():
        if (v, u) in side:
            assert side[(v, u)] == cs.complement[lab]
