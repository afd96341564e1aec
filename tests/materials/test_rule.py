"""Material rules (tritex.materials.rule)."""

import numpy as np
import pytest

from tritex import ParameterError
from tritex.materials import parse_material_rule

RULE = "ground: slope > 35 or height > 0.7; forest: else"


def test_parse_hand_computed():
    rule = parse_material_rule(RULE)
    assert rule.materials == ("ground", "forest")
    assert rule.clauses[0][1] == ((("slope", ">", 35.0),), (("height", ">", 0.7),))
    assert rule.clauses[1][1] == ()


def test_weights_far_from_thresholds_are_crisp_and_soft_at_them():
    rule = parse_material_rule(RULE)
    props = {"slope": np.array([0.0, 60.0, 0.0, 35.0]),
             "height": np.array([0.1, 0.1, 0.95, 0.1]), "curvature": np.zeros(4)}
    w = rule.weights(props)
    assert np.allclose(w.sum(axis=1), 1.0)
    assert w[0, 1] > 0.999 and w[1, 0] > 0.999 and w[2, 0] > 0.999
    assert w[3, 0] == pytest.approx(0.5, abs=1e-9)  # at the threshold: half and half


def test_and_binds_tighter_than_or():
    rule = parse_material_rule("a: height > 0.5 and slope < 10 or curvature > 3; b: else")
    props = {"height": np.array([0.9, 0.9, 0.1]), "slope": np.array([0.0, 50.0, 50.0]),
             "curvature": np.array([0.0, 0.0, 9.0])}
    w = rule.weights(props)
    assert w[0, 0] > 0.99 and w[1, 1] > 0.99 and w[2, 0] > 0.99


@pytest.mark.parametrize("bad", ["ground slope > 3", "g: slop > 3", "g: slope >> 3",
                                 "g: else; g: else", ""])
def test_bad_rules_are_refused_with_the_clause(bad):
    with pytest.raises(ParameterError, match="material_rule"):
        parse_material_rule(bad)
