"""Edge lengths evened out where their spread is over issue 2's 0.15 (surface/edge_spread.py):
a hand-computed CV, the objective's gradient against finite differences, the alligator's
search at 0.05 and a settle on a closed mesh."""

import numpy as np
import pytest

from tests.conftest import shared_mesh
from tritex import Options, TextureMeshOptions, texture_mesh
from tritex.mesh.topology import boundary_loops, edge_topology
from tritex.metrics.texture_mesh_quality import triangle_angles_deg
from tritex.surface.texture_mesh import remesh
from tritex.surface.texture_mesh.draft import Draft
from tritex.surface.texture_mesh.edge_spread import (
    _objective,
    _Search,
    edge_cv,
    evened_edge_lengths,
)
from tritex.surface.texture_mesh.options import SpreadOptions

DEFAULTS = Options()


def test_edge_cv_of_a_right_triangle_by_hand():
    # Edges 1, 1 and sqrt(2): mean (2 + sqrt 2) / 3 = 1.138071, std 0.195262, CV 0.171573.
    x = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    assert edge_cv(x, np.array([[0, 1, 2]])) == pytest.approx(0.171573, abs=1e-6)


@pytest.fixture(scope="module")
def alligator_before():
    """The alligator's texture mesh at 0.05, seed 0, as the pipeline has it just before the
    step (the step switched off)."""
    mesh = shared_mesh("alligator")
    off = pytest.MonkeyPatch()
    off.setattr(remesh, "evened_edge_lengths", lambda draft, length, options: draft)
    try:
        return texture_mesh(mesh, scale=0.05, seed=0)
    finally:
        off.undo()


def test_objective_gradient_matches_finite_differences(alligator_before):
    tm = alligator_before
    s = _Search(tm.mesh, tm.positions, tm.host_face, tm.triangles, tm.on_boundary,
                tm.edge_length, DEFAULTS.texture_mesh)
    frame = s._frame(np.ones(len(s.x), bool))
    args = s._args(frame)
    rng = np.random.default_rng(0)
    z = rng.normal(size=len(frame["rim"]) + 2 * len(frame["inner"])) * 0.3 * tm.edge_length
    value, grad, terms = _objective(z, *args)
    assert (terms > 0).all()  # every penalty is exercised
    h = 1e-6 * tm.edge_length
    for k in rng.choice(len(z), 40, replace=False):
        e = np.zeros(len(z))
        e[k] = h
        fd = (_objective(z + e, *args)[0] - _objective(z - e, *args)[0]) / (2 * h)
        assert grad[k] == pytest.approx(fd, rel=1e-4, abs=1e-7 / tm.edge_length)


def test_alligator_search_meets_the_cv_figure_and_keeps_the_outline(alligator_before):
    tm = alligator_before
    mesh = tm.mesh
    assert edge_cv(tm.positions, tm.triangles) > 0.18  # measured 0.187 before the step
    evened = evened_edge_lengths(Draft(mesh, tm.host_face, tm.bary, tm.triangles, tm.on_boundary),
                                 tm.edge_length)
    x, g = evened.positions, evened.triangles
    cv = edge_cv(x, g)
    assert cv <= 0.14  # measured 0.136
    angle = triangle_angles_deg(x[g]).min(axis=1)
    assert angle.min() >= 30.0
    count = len(g) / (mesh.area / (np.sqrt(3) / 4 * tm.edge_length**2))
    assert abs(count - 1) <= DEFAULTS.texture_mesh.density.count_margin
    assert len(boundary_loops(g)) == 1 and len(x) - len(edge_topology(g)[0]) + len(g) == 1
    # The flat alligator stays covered: no tip cut off by a boundary edge (the tail's is 0.5 L
    # wide and 2 L long), and every boundary vertex on the outline.
    area = 0.5 * np.linalg.norm(np.cross(x[g[:, 1]] - x[g[:, 0]], x[g[:, 2]] - x[g[:, 0]]),
                                axis=1).sum()
    assert area >= 0.97 * mesh.area
    tail_tip = mesh.vertices[:, 0].max()
    assert x[:, 0].max() >= tail_tip - 0.1 * tm.edge_length


def test_alligator_texture_mesh_at_005_meets_the_figure_over_seeds():
    mesh = shared_mesh("alligator")
    for seed in range(3):
        q = texture_mesh(mesh, scale=0.05, seed=seed).summary()
        assert q["edge_length_cv"] <= 0.145  # measured 0.127-0.142 over seeds 0-7
        assert q["frac_angle_below_30"] == 0.0 and abs(q["count_ratio"] - 1) <= 0.06


def test_a_closed_component_is_settled_only_and_keeps_its_topology():
    mesh = shared_mesh("fandisk")
    tm = texture_mesh(mesh, scale=0.05)
    before = edge_cv(tm.positions, tm.triangles)  # 0.121, under the figure: not settled
    settle_only = TextureMeshOptions(spread=SpreadOptions(cv=0.0, max_triangles=0))  # no moves
    evened = evened_edge_lengths(Draft(tm.mesh, tm.host_face, tm.bary, tm.triangles,
                                       tm.on_boundary), tm.edge_length, settle_only)
    g, on_b = evened.triangles, evened.on_boundary
    assert g is tm.triangles or np.array_equal(g, tm.triangles)
    x = evened.positions
    assert edge_cv(x, g) < before - 0.02  # measured 0.121 -> 0.083 with the moves too
    assert triangle_angles_deg(x[g]).min() >= 30.0
    assert not on_b.any()
