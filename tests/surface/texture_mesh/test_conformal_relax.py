"""Conformal relaxation, valence flips and boundary slides of the texture mesh
(tritex.surface.texture_mesh.conformal_relax, valence_flips, boundary_slide)."""

import numpy as np

from tritex import mesh_from_arrays
from tritex.mesh.closest import closest_surface_points
from tritex.mesh.surface_point import surface_positions
from tritex.mesh.topology import boundary_loops
from tritex.metrics.texture_mesh_quality import facing
from tritex.surface.texture_mesh.boundary_slide import BoundaryPath, slide_boundary
from tritex.surface.texture_mesh.conformal_relax import mips_energy, relax_conformal
from tritex.surface.texture_mesh.draft import Draft
from tritex.surface.texture_mesh.valence_flips import flip_valence

EXACT = 1e-12  # positions computed from exact inputs


def hexagon_fan(centre):
    """A flat regular hexagon of circumradius 1 in z = 0 fanned from an inner vertex at
    ``centre`` (2,): vertex 0 is the centre, 1..6 the corners."""
    a = np.arange(6) * np.pi / 3
    v = np.r_[[[*centre, 0.0]], np.stack([np.cos(a), np.sin(a), np.zeros(6)], 1)]
    f = np.stack([np.zeros(6, int), 1 + np.arange(6), 1 + (np.arange(6) + 1) % 6], 1)
    return v, f


def as_points(part, x):
    faces, bary, _ = closest_surface_points(part, x)
    return faces, bary


def test_mips_energy_hand_computed():
    equilateral = np.array([[0, 0, 0], [1, 0, 0], [0.5, np.sqrt(3) / 2, 0]])
    right = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    g = np.array([[0, 1, 2]])
    assert abs(mips_energy(equilateral, g)[0] - 2.0) < EXACT
    # Squared sides 1 + 1 + 2 over sqrt(3) x twice the area 1.
    assert abs(mips_energy(right, g)[0] - 4 / np.sqrt(3)) < EXACT


def test_relax_centres_a_regular_hexagon():
    v, f = hexagon_fan((0.0, 0.0))
    part = mesh_from_arrays(v, f)  # the input surface: the hexagon
    start, _ = hexagon_fan((0.3, -0.2))  # the texture mesh: same corners, centre off
    faces, bary = as_points(part, start)
    on_b = np.arange(7) > 0
    relaxed = relax_conformal(Draft(part, faces, bary, f, on_b), sweeps=3)
    faces, bary = relaxed.host_face, relaxed.bary
    x = surface_positions(part, faces, bary)
    # By symmetry the six triangles are equilateral with the centre at the origin.
    assert np.abs(x[0]).max() < 1e-6
    assert np.array_equal(x[1:], v[1:])  # boundary vertices do not move
    assert abs(mips_energy(x, f) - 2.0).max() < 1e-6


def union_jack(n=4):
    """The unit square as n x n quads whose diagonals alternate, so that interior vertices have
    4 or 8 edges."""
    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    v = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], 1)
    f = []
    for i in range(n):
        for j in range(n):
            a, b, c, d = i * (n + 1) + j, i * (n + 1) + j + 1, (i + 1) * (n + 1) + j + 1, \
                (i + 1) * (n + 1) + j
            f += [[a, b, c], [a, c, d]] if (i + j) % 2 == 0 else [[a, b, d], [b, c, d]]
    return v, np.array(f)


def test_valence_flips_regularise_a_union_jack():
    v, f = union_jack()
    on_b = np.zeros(len(v), bool)
    on_b[boundary_loops(f)[0]] = True
    up = np.tile([0.0, 0.0, 1.0], (len(v), 1))
    g = flip_valence(v, f, up, on_b)
    inner = ~on_b

    def deviation(tris):
        valence = np.bincount(tris.ravel(), minlength=len(v))[inner]
        return np.abs(valence - 6).sum()

    assert deviation(g) < deviation(f)
    assert (facing(v, g, up) > 0).all()  # every triangle still counter-clockwise from +z
    sides = np.sort(g[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, count = np.unique(sides, axis=0, return_counts=True)
    assert count.max() <= 2 and len(g) == len(f)


def test_slide_evens_out_a_boundary_vertex_and_stays_on_the_side():
    v, f = union_jack()
    part = mesh_from_arrays(v, f)
    x = v.copy()
    x[1, 0] += 0.08  # the vertex at (0.25, 0) slid along the bottom side, towards (0.5, 0)
    faces, bary = as_points(part, x)
    loops = boundary_loops(f)
    before = mips_energy(x, f)[(f == 1).any(axis=1)].sum()
    on_b = np.isin(np.arange(len(faces)), np.concatenate(loops))
    slid = slide_boundary(Draft(part, faces, bary, f, on_b), (loops, BoundaryPath(part)), 0.25)
    faces, bary = slid.host_face, slid.bary
    y = surface_positions(part, faces, bary)
    assert y[1, 1] == 0.0 and 0.0 < y[1, 0] < 0.33  # on the bottom side, moved back
    assert mips_energy(y, f)[(f == 1).any(axis=1)].sum() < before
    # Every boundary vertex stays exactly on a side (corners need not stay vertices).
    b = loops[0]
    assert ((y[b, :2] == 0.0) | (y[b, :2] == 1.0)).any(axis=1).all()
    assert (y[:, 2] == 0.0).all() and (facing(y, f, np.tile([0.0, 0, 1], (len(y), 1))) > 0).all()


def test_boundary_path_arc_between_goes_the_shorter_way_round():
    v, f = union_jack()  # the unit square: a loop of 16 segments of 0.25
    path = BoundaryPath(mesh_from_arrays(v, f))
    seg, along = path.locate(np.array([[0.25, 0.0, 0.0], [0.0, 0.75, 0.0], [1.0, 0.5, 0.0]]))
    arc = path.arc_between(seg[[0, 0]], along[[0, 0]], seg[[1, 2]], along[[1, 2]])
    np.testing.assert_allclose(arc, [1.0, 1.25], atol=EXACT)
    assert not path.on_hole.any()


def test_slides_keep_the_alligators_tail_tip():
    # Slides had walked the vertex on the tail's tip 0.36 L back at 0.05 (seed 0: to x = 982 of
    # 1000.5), the last edge cutting off a rounded tip whose patch shrank the texture 7 x.
    from tests.conftest import shared_mesh
    from tritex import texture_mesh

    mesh = shared_mesh("alligator")
    for seed in (0, 1):
        tm = texture_mesh(mesh, scale=0.05, seed=seed)
        tip = tm.positions[tm.on_boundary][:, 0].max()
        assert mesh.vertices[:, 0].max() - tip <= 0.1 * tm.edge_length  # measured 0.06 L
