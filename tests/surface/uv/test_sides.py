"""Shared sides reparameterised: a unit square cut along its diagonal into two right-angled
patches (each mapped onto the equilateral tile) gets a diagonal parameter symmetric about its
middle and a less distorted map than arc length; an equilateral patch keeps arc length bit for
bit."""

import numpy as np

from tests.surface.conftest import patch_grid
from tritex.metrics.distortion import face_distortion
from tritex.surface.cut.patch_mesh import PatchMesh
from tritex.surface.uv.boundary import TILE_CORNERS, boundary_uv, side_parameters
from tritex.surface.uv.harmonic import harmonic_uv
from tritex.surface.uv.sides import conformal_side_parameters, distorted_patches

M = 12  # grid cells along the square's side


def square_patches():
    """The unit square as an M x M grid, cells split along the main diagonal's direction, cut
    by the diagonal into patch 0 (below, texture triangle A B C) and patch 1 (above, A C D).

    Returns ``(vertices, faces, face_patch, sides, triangles, triangle_edges, edges,
    lengths)`` as the tiling has them."""
    i, j = np.meshgrid(np.arange(M + 1), np.arange(M + 1), indexing="ij")
    vertices = np.column_stack([i.ravel() / M, j.ravel() / M, np.zeros(i.size)])
    v = (i * (M + 1) + j)[:-1, :-1].ravel()
    right, up, diag = v + M + 1, v + 1, v + M + 2
    faces = np.vstack([np.column_stack([v, right, diag]), np.column_stack([v, diag, up])])
    centre = vertices[faces].mean(axis=1)
    face_patch = (centre[:, 1] > centre[:, 0]).astype(np.int64)
    k = np.arange(M + 1)
    a, b, c, d = 0, M * (M + 1), M * (M + 1) + M, M
    paths = [k * (M + 1), b + k, k * (M + 2), c - k * (M + 1), d - k]  # AB BC AC CD DA
    edges = np.array([[p[0], p[-1]] for p in paths])
    ptr = np.r_[0, np.cumsum([len(p) for p in paths])]
    sides = side_parameters(vertices, ptr, np.concatenate(paths))
    triangles = np.array([[a, b, c], [a, c, d]])
    triangle_edges = np.array([[0, 1, 2], [2, 3, 4]])
    lengths = np.array([1.0, 1.0, np.sqrt(2.0), 1.0, 1.0])
    return vertices, faces, face_patch, sides, triangles, triangle_edges, edges, lengths


def mapped(vertices, faces, face_patch, sides, triangles, triangle_edges, edges):
    """The mean-value map with these side parameters: (f, 3, 2) float64."""
    nv = len(vertices)
    boundary = boundary_uv(sides, triangles, triangle_edges, edges, nv)
    is_boundary = np.zeros(nv, bool)
    is_boundary[sides.node] = True
    return harmonic_uv(PatchMesh(vertices, faces, face_patch), is_boundary, boundary)


def test_the_diagonal_is_reparameterised_symmetrically_and_lowers_distortion():
    vertices, faces, face_patch, sides, triangles, triangle_edges, edges, lengths = \
        square_patches()
    mesh = PatchMesh(vertices, faces, face_patch)
    assert distorted_patches(mesh, lengths[triangle_edges]).all()
    new = conformal_side_parameters(mesh, sides, triangles, triangle_edges, edges, lengths)
    assert np.array_equal(new.ptr, sides.ptr) and np.array_equal(new.node, sides.node)
    for i in range(len(new.ptr) - 1):
        s = new.s[new.ptr[i]:new.ptr[i + 1]]
        assert s[0] == 0.0 and s[-1] == 1.0 and (np.diff(s) > 0).all()
    diagonal = new.s[new.ptr[2]:new.ptr[3]]
    # Both patches see 45 degree corners at both ends: symmetric about the middle, and not
    # arc length (a conformal map pulls points towards corners narrower than 60 degrees).
    assert np.abs(diagonal + diagonal[::-1] - 1.0).max() <= 1e-9
    arc = sides.s[sides.ptr[2]:sides.ptr[3]]
    assert np.abs(diagonal - arc).max() > 0.01
    before = face_distortion(vertices, faces,
                             mapped(vertices, faces, face_patch, sides, triangles,
                                    triangle_edges, edges), 1.0)
    after = face_distortion(vertices, faces,
                            mapped(vertices, faces, face_patch, new, triangles, triangle_edges,
                                   edges), 1.0)
    assert not after.flipped.any()
    mean = [np.average(d.conformal, weights=d.area) for d in (before, after)]
    assert abs(mean[0] - np.sqrt(3.0)) <= 1e-9  # the affine map of a right isosceles triangle
    assert mean[1] <= 1.1  # measured 1.079


def test_an_equilateral_flat_patch_keeps_arc_length():
    bary, faces, paths = patch_grid(7)
    vertices = np.column_stack([bary @ TILE_CORNERS, np.zeros(len(bary))])
    ptr = np.r_[0, np.cumsum([len(p) for p in paths])]
    sides = side_parameters(vertices, ptr, np.concatenate(paths))
    triangles = np.array([[paths[0][0], paths[1][0], paths[2][0]]])
    edges = np.array([[p[0], p[-1]] for p in paths])
    face_patch = np.zeros(len(faces), np.int64)
    new = conformal_side_parameters(PatchMesh(vertices, faces, face_patch), sides, triangles,
                                    np.array([[0, 1, 2]]), edges, np.ones(3))
    assert np.array_equal(new.s, sides.s)
