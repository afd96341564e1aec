"""tritex.bake.seams and seam_erasure: a hand-made seam (two quads sharing a 3D edge, laid out
apart and turned) made to read alike on both sides, and the seam finder on small cases."""

import numpy as np
import pytest

from tritex.bake import BakeOptions
from tritex.bake.seam_erasure import bilinear_taps, erase_seams
from tritex.bake.seams import seam_edges
from tritex.errors import ParameterError

SIZE = 32


def _two_quads():
    """Quads A (x in [0, 1]) and B (x in [1, 2]) sharing the edge P = (1, 0, 0), Q = (1, 1, 0).

    In texels, A lays PQ along the row y = 8.25 from x = 4.5 to 12.5; B lays it down the
    column x = 20.25 from y = 4.5 to 12.5. Both cross texel centres at t = k / 8, so along the
    edge both bilinear reads are linear between the same breaks, and agreeing at the solve's
    points (two per piece) means agreeing everywhere.
    """
    v = np.array([[0, 0, 0], [0, 1, 0], [1, 0, 0], [1, 1, 0],  # A: corners, then P, Q
                  [1, 0, 0], [1, 1, 0], [2, 0, 0], [2, 1, 0]], float)  # B: P, Q, corners
    px = np.array([[4.5, 0.5], [12.5, 0.5], [4.5, 8.25], [12.5, 8.25],
                   [20.25, 4.5], [20.25, 12.5], [28.25, 4.5], [28.25, 12.5]])
    tris = np.array([[0, 2, 3], [0, 3, 1], [4, 6, 7], [4, 7, 5]])
    return v, tris, px / SIZE


def _reads(image, t):
    """Bilinear reads of ``image`` (h, w, 3) at the edge's points ``t`` (k,) through A and B."""
    a = np.stack([4.5 + 8 * t, np.full_like(t, 8.25)], axis=1)
    b = np.stack([np.full_like(t, 20.25), 4.5 + 8 * t], axis=1)
    flat = image.reshape(-1, 3)
    out = []
    for p in (a, b):
        index, weight = bilinear_taps(p, SIZE, SIZE)
        out.append((flat[index] * weight[..., None]).sum(axis=1))
    return out


def test_the_seam_is_found_with_its_ends_in_order():
    v, tris, uv = _two_quads()
    seams = seam_edges(v, tris, uv, SIZE, SIZE)
    assert seams.count == 1
    ends = {tuple(seams.a0[0]), tuple(seams.a1[0])}
    assert ends == {(4.5, 8.25), (12.5, 8.25)}
    # The same 3D end on both sides: P is (4.5, 8.25) on A and (20.25, 4.5) on B.
    k = 0 if tuple(seams.a0[0]) == (4.5, 8.25) else 1
    b_at_p = (seams.b0, seams.b1)[k][0]
    assert tuple(b_at_p) == (20.25, 4.5)


def test_shared_uvs_make_no_seam():
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    uv = np.array([[0.1, 0.1], [0.9, 0.1], [0.9, 0.9], [0.1, 0.9]])
    assert seam_edges(v, np.array([[0, 1, 2], [0, 2, 3]]), uv, SIZE, SIZE).count == 0


def test_erasure_makes_both_sides_read_alike():
    v, tris, uv = _two_quads()
    rng = np.random.default_rng(0)
    image = rng.uniform(0, 255, (SIZE, SIZE, 3)).astype(np.float32)  # differs across the seam
    t = np.linspace(0, 1, 201)
    a, b = _reads(image, t)
    assert np.abs(a - b).mean() > 20
    seams = seam_edges(v, tris, uv, SIZE, SIZE)
    written = np.ones(SIZE * SIZE, bool)
    erased = erase_seams(image, written, seams, written, (1e-9, 1e-9), 2.0)
    out = image.reshape(-1, 3).astype(np.float64)
    out[erased.texels] = erased.values
    a, b = _reads(out.reshape(SIZE, SIZE, 3), t)
    assert np.abs(a - b).max() <= 1e-6
    # Only the texels the two reads reach changed: two rows on A, two columns on B.
    assert erased.figures["seam_texels"] == len(erased.texels) == 2 * 9 + 2 * 9
    untouched = np.setdiff1d(np.arange(SIZE * SIZE), erased.texels)
    assert np.array_equal(out[untouched], image.reshape(-1, 3)[untouched])


def test_the_data_weight_trades_agreement_for_change():
    v, tris, uv = _two_quads()
    image = np.random.default_rng(1).uniform(0, 255, (SIZE, SIZE, 3)).astype(np.float32)
    seams = seam_edges(v, tris, uv, SIZE, SIZE)
    written = np.ones(SIZE * SIZE, bool)
    t = np.linspace(0, 1, 201)
    errors, changes = [], []
    for weight in (1e-6, 1e-2, 1.0):
        erased = erase_seams(image, written, seams, written, (weight, weight), 2.0)
        out = image.reshape(-1, 3).astype(np.float64)
        out[erased.texels] = erased.values
        a, b = _reads(out.reshape(SIZE, SIZE, 3), t)
        errors.append(np.abs(a - b).mean())
        changes.append(np.abs(erased.values - image.reshape(-1, 3)[erased.texels]).mean())
    assert errors[0] < errors[1] < errors[2]
    assert changes[0] > changes[1] > changes[2]


@pytest.mark.parametrize("field, value, says", [
    ("seam_points", 0.1, "'seam_points' - value '0.1'"),
    ("seam_weight", 0.0, "'seam_weight' - value '0.0'"),
    ("seam_rim_weight", -1.0, "'seam_rim_weight' - value '-1.0'"),
    ("erase_seams", 1, "'erase_seams' - value '1'"),
])
def test_seam_options_are_checked(field, value, says):
    with pytest.raises(ParameterError, match=says):
        BakeOptions(**{field: value})
