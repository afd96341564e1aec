"""tile_surface: invariants over shared meshes (issue 3 figures) and its input checks."""

import numpy as np
import pytest

import tritex
from tests.conftest import shared_mesh
from tests.surface.conftest import make_texture_mesh
from tritex.surface.cut.patches import left_triangles
from tritex.surface.uv.boundary import TILE_CORNERS, tile_edge_distance

GEODESIC = tritex.SurfaceOptions(uv=tritex.UVOptions(method="geodesic"))

CASES = [("spot", 0.05), ("spot", 0.03), ("fandisk", 0.03), ("rocker-arm", 0.04),
         ("woody", 0.03), ("alligator", 0.03)]


@pytest.fixture(scope="module", params=CASES, ids=[f"{n}-{s}" for n, s in CASES])
def tiling(request):
    name, scale = request.param
    tm = make_texture_mesh(name, scale)
    return tritex.tile_surface(tm.mesh, tm)


def corner_uv_table(t):
    """(patch * n + vertex) -> uv for every patch corner of every face."""
    n = len(t.vertices)
    key = (t.face_patch[:, None] * n + t.faces).ravel()
    key, first = np.unique(key, return_index=True)
    return key, t.uv.reshape(-1, 2)[first]


def test_every_face_in_exactly_one_patch(tiling):
    tm = tiling.texture_mesh
    assert (tiling.face_patch >= 0).all()
    assert np.array_equal(np.unique(tiling.face_patch), np.arange(len(tm.triangles)))
    assert tiling.uv.shape == (len(tiling.faces), 3, 2)
    assert tiling.figures.crossing_chords == 0


def test_output_surface_equals_input(tiling):
    import igl

    mesh = tiling.texture_mesh.mesh
    d2, _, _ = igl.point_mesh_squared_distance(tiling.vertices, mesh.vertices, mesh.faces)
    assert np.sqrt(d2.max()) <= 1e-9 * mesh.diagonal
    out = tritex.Mesh(tiling.vertices, tiling.faces)
    assert abs(out.area / mesh.area - 1) <= 1e-9
    # Same orientation as the input face each output face lies in.
    normals = mesh.face_normals[tiling.face_source]
    assert (np.einsum("ij,ij->i", out.face_normals, normals) > 0).all()


def test_patch_corners_at_tile_corners(tiling):
    """Every patch corner on its tile corner, but for a corner in no other patch (a boundary
    vertex with one texture triangle), which lies in the tile (``uv_free_side``)."""
    tm = tiling.texture_mesh
    key, uv = corner_uv_table(tiling)
    n = len(tiling.vertices)
    alone = np.bincount(tm.triangles.ravel(), minlength=len(tm.host_face)) == 1
    for j in range(3):
        want = tiling.corner_vertex[tm.triangles[:, j]]
        got = uv[np.searchsorted(key, np.arange(len(tm.triangles)) * n + want)]
        shared = ~alone[tm.triangles[:, j]]
        assert np.array_equal(got[shared], np.broadcast_to(TILE_CORNERS[j], got[shared].shape))
        assert (tile_edge_distance(got[~shared]) >= -1e-12).all()


def test_boundary_agreement(tiling):
    """Both patches of a side put each of its points at tile-edge parameters t and 1 - t."""
    tm = tiling.texture_mesh
    key, uv = corner_uv_table(tiling)
    n = len(tiling.vertices)
    left = left_triangles(tm.triangles, tm.triangle_edges, tm.edges)
    sides = tiling.sides
    worst = 0.0
    for e in np.flatnonzero((left >= 0).all(axis=1)):
        nodes = sides.node[sides.ptr[e]:sides.ptr[e + 1]]
        params = []
        for col in range(2):
            p = left[e, col]
            j = int(np.flatnonzero(tm.triangle_edges[p] == e)[0])
            c0, c1 = TILE_CORNERS[j], TILE_CORNERS[(j + 1) % 3]
            q = uv[np.searchsorted(key, p * n + nodes)]
            # On the tile edge, and at which parameter.
            d = c1 - c0
            params.append((q - c0) @ d)
            off = np.abs((q - c0) @ np.array([-d[1], d[0]]))
            assert off.max() <= 1e-12
        worst = max(worst, float(np.abs(params[0] + params[1] - 1).max()))
    assert worst <= 1e-12


def test_uv_inside_the_tile(tiling):
    """Free boundary sides included: the atlas holds no texels of a tile beyond its edges."""
    assert tile_edge_distance(tiling.uv.reshape(-1, 2)).min() >= -1e-12


def test_side_parameters_shared_exactly(tiling):
    s = tiling.sides.s
    assert (s[tiling.sides.ptr[:-1]] == 0).all() and (s[tiling.sides.ptr[1:] - 1] == 1).all()
    assert (np.diff(s)[np.diff(np.repeat(np.arange(len(tiling.sides.ptr) - 1),
                                         np.diff(tiling.sides.ptr))) == 0] > 0).all()


def test_harmonic_figures(tiling):
    fig = tiling.figures
    assert fig.distortion["flipped_faces"] == 0
    # Issue 3 asks 1.5 at scales 0.02-0.03 and 1.65 at 0.05; these cases measure 1.29-1.36 (the
    # alligator, a flat open sheet with two thirds of its area in boundary patches, 1.348).
    assert fig.distortion["conformal_p95"] <= 1.5
    assert 1.0 < fig.face_ratio < 10.0


def test_rejects_bad_uv_method():
    with pytest.raises(tritex.ParameterError, match="UVOptions.method"):
        tritex.UVOptions(method="lscm")


def test_rejects_texture_mesh_of_another_mesh():
    tm = make_texture_mesh("spot", 0.05)
    other = tritex.Mesh(shared_mesh("spot").vertices.copy(), shared_mesh("spot").faces.copy())
    with pytest.raises(tritex.ParameterError, match="texture_mesh"):
        tritex.tile_surface(other, tm)


def test_tiles_an_independent_texture_mesh():
    """A plain isotropic remesh (not the project's texture mesh) tiles as well."""
    from tests.surface.conftest import standin_texture_mesh

    tm = standin_texture_mesh(shared_mesh("spot"), 0.04)
    t = tritex.tile_surface(tm.mesh, tm, options=GEODESIC)
    assert (t.face_patch >= 0).all() and t.figures.crossing_chords == 0
