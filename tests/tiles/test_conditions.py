import itertools

import numpy as np
import pytest

from tritex.errors import ParameterError, TileSetError
from tritex.tiles import ConditionSet, EdgeType, canonical


@pytest.mark.parametrize("n", range(1, 7))
def test_signature_count_matches_the_paper(n):
    # shared/DESIGN.md section 2: n + n(n-1) + n(n-1)(n-2)/3 signatures up to rotation.
    cs = ConditionSet.from_count(n)
    assert len(cs.signatures()) == n + n * (n - 1) + n * (n - 1) * (n - 2) // 3


def test_two_labels_hand_computed():
    cs = ConditionSet.from_count(2)
    assert cs.complement.tolist() == [1, 0]
    assert cs.signatures().tolist() == [[0, 0, 0], [0, 0, 1], [0, 1, 1], [1, 1, 1]]
    assert [cs.label_name(c) for c in range(2)] == ["E0", "E0'"]


def test_odd_count_adds_a_symmetric_type():
    cs = ConditionSet.from_count(3)
    # Oriented labels first (2k, 2k+1 complement each other), the symmetric one is its own.
    assert cs.complement.tolist() == [1, 0, 2]
    assert cs.label_name(2) == "S1"


def test_paper_forest_and_ground_needs_four_tiles():
    # Two materials, one symmetric condition per material (paper section 2.3, Figure 5).
    cs = ConditionSet.with_materials(["forest", "ground"], 1)
    sigs = cs.signatures()
    assert len(sigs) == 4
    mats = sorted(tuple(sorted(cs.corner_materials(s).tolist())) for s in sigs)
    assert mats == [(0, 0, 0), (0, 0, 1), (0, 1, 1), (1, 1, 1)]


@pytest.mark.parametrize(("materials", "n"), [(2, 1), (2, 2), (3, 1), (2, 3)])
def test_material_counts_match_brute_force(materials, n):
    cs = ConditionSet.with_materials([f"m{i}" for i in range(materials)], n)
    # Independently: every corner-material triple, and for each of its three edges every label
    # joining those materials; count distinct rotations.
    seen = set()
    for mats in itertools.product(range(materials), repeat=3):
        choices = [cs.labels_between(mats[i], mats[(i + 1) % 3]) for i in range(3)]
        for sig in itertools.product(*choices):
            seen.add(tuple(canonical([sig])[0]))
    assert len(cs.signatures()) == len(seen)
    # Every signature is consistent: edge i ends where edge i+1 starts.
    for s in cs.signatures():
        for i in range(3):
            assert cs.end_material[s[i]] == cs.start_material[s[(i + 1) % 3]]


def test_complement_swaps_end_materials():
    cs = ConditionSet.with_materials(["a", "b"], 2)
    for c in range(cs.count):
        d = cs.complement[c]
        assert cs.start_material[d] == cs.end_material[c]
        assert cs.end_material[d] == cs.start_material[c]


def test_canonical_is_the_smallest_rotation():
    assert canonical([[1, 0, 2], [2, 1, 0], [0, 2, 1]]).tolist() == [[0, 2, 1]] * 3


def test_json_round_trip():
    cs = ConditionSet.with_materials(["a", "b"], 3)
    again = ConditionSet.from_json(cs.to_json(), cs.materials)
    assert again == cs
    assert again.signatures().tolist() == cs.signatures().tolist()


def test_json_without_types_rebuilds_from_complement():
    cs = ConditionSet.from_json({"count": 3, "complement": [1, 0, 2]}, ["default"])
    assert cs.count == 3 and len(cs.signatures()) == 11


def test_inconsistent_json_is_refused():
    with pytest.raises(TileSetError, match="inconsistent"):
        ConditionSet.from_json({"count": 2, "complement": [0, 1],
                                "types": [{"symmetric": False, "ends": [0, 0]}]}, ["default"])


@pytest.mark.parametrize("bad", [0, 17, 2.5, True])
def test_count_is_validated(bad):
    with pytest.raises(ParameterError, match="parameter 'conditions'"):
        ConditionSet.from_count(bad)


def test_symmetric_type_between_two_materials_is_refused():
    with pytest.raises(ParameterError, match="symmetric edge type cannot join"):
        ConditionSet([EdgeType(True, (0, 1))], ["a", "b"])


def test_inconsistent_signature_is_named():
    cs = ConditionSet.with_materials(["a", "b"], 1)
    ab = int(cs.labels_between(0, 1)[0])
    with pytest.raises(TileSetError, match="inconsistent"):
        cs.check_signature([ab, ab, ab])


def test_repeated_material_names_are_refused():
    with pytest.raises(ParameterError, match="repeats"):
        ConditionSet.with_materials(["a", "a"])


def test_labels_between_without_materials_is_everything():
    cs = ConditionSet.from_count(4)
    assert cs.labels_between(0, 0).tolist() == [0, 1, 2, 3]
    assert np.all(cs.start_material == 0)
