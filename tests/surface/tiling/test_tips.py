"""Cut-off tips: a sphere with one vertex pulled out into a spike, under a texture mesh that
skips the spike, has exactly that tip; the armadillo's claws are remeshed finer there and only
there; meshes with no tip are left alone; tips keep clear of holes, and refining them gets the
bunny and the armadillo under issue 3's 1.65 at scale 0.05."""

import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree

import tritex
from tests.surface.conftest import make_texture_mesh
from tritex import Options
from tritex.mesh.mesh import Mesh
from tritex.mesh.surface_point import surface_positions
from tritex.surface.texture_mesh.remesh import cut_off_tips, refine_cut_off_tips
from tritex.surface.texture_mesh.triangulation import TextureMesh

DEFAULTS = Options()
THIN = DEFAULTS.texture_mesh.thin


def spiked_sphere_under_a_texture_mesh(height: float):
    """An icosphere with vertex 0 moved out to ``height`` times the radius, and a texture mesh
    on its other vertices: vertex 0's five triangles replaced by three across their rim."""
    sphere = trimesh.creation.icosphere(subdivisions=2)
    vertices = np.array(sphere.vertices)
    vertices[0] *= height
    faces = np.array(sphere.faces, np.int64)
    mesh = Mesh(vertices, faces, "spiked")
    fan = faces[(faces == 0).any(axis=1)]
    rim_next = {int(f[(list(f).index(0) + 1) % 3]): int(f[(list(f).index(0) + 2) % 3])
                for f in fan}
    rim = [next(iter(rim_next))]
    while len(rim) < len(rim_next):
        rim.append(rim_next[rim[-1]])
    cap = [[rim[0], rim[1], rim[2]], [rim[0], rim[2], rim[3]], [rim[0], rim[3], rim[4]]]
    others = np.arange(1, len(vertices))
    owner = np.zeros(len(vertices), np.int64)
    owner[faces.ravel()] = np.repeat(np.arange(len(faces)), 3)
    bary = (faces[owner[others]] == others[:, None]).astype(np.float64)
    index = np.full(len(vertices), -1)
    index[others] = np.arange(len(others))
    triangles = index[np.vstack([faces[~(faces == 0).any(axis=1)], cap])]
    tm = TextureMesh(mesh=mesh, host_face=owner[others], bary=bary, triangles=triangles,
                     edge_length=0.3, on_boundary=np.zeros(len(others), bool))
    return mesh, tm


def test_the_spike_is_the_only_tip():
    mesh, tm = spiked_sphere_under_a_texture_mesh(2.0)
    tips = cut_off_tips(tm)
    assert np.array_equal(tips, mesh.vertices[:1])
    # A shorter spike, less than TIP_DISTANCE x L out of the rim's plane, is no tip.
    _, low = spiked_sphere_under_a_texture_mesh(1.0 + 0.5 * THIN.tip_distance * 0.3)
    assert len(cut_off_tips(low)) == 0


def test_claws_are_remeshed_finer_near_their_tips_only():
    tm = make_texture_mesh("armadillo", 0.03)
    tips = cut_off_tips(tm)
    assert len(tips) >= 10  # measured 16: claws and fingers
    assert (cKDTree(tips).query(tips, k=2)[0][:, 1] >= THIN.tip_spacing * tm.edge_length).all()
    refined = refine_cut_off_tips(tm)
    assert np.array_equal(refined.refined_near, tips)
    assert len(refined.triangles) > len(tm.triangles)  # measured 1740 -> 2394

    def edge_lengths_near(t, inside):
        x = surface_positions(t.mesh, t.host_face, t.bary)
        e = t.triangles[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
        near = (cKDTree(tips).query(x[e[:, 0]])[0] <= THIN.tip_near * t.edge_length) == inside
        return np.linalg.norm(x[e[near, 0]] - x[e[near, 1]], axis=1)

    assert np.median(edge_lengths_near(refined, True)) < 0.6 * tm.edge_length
    assert np.median(edge_lengths_near(refined, False)) > 0.8 * tm.edge_length
    # The remesh moves other vertices too: a few places are cut off anew (measured 3).
    assert len(cut_off_tips(refined)) <= len(tips) // 4


def test_meshes_without_tips_are_left_alone():
    assert refine_cut_off_tips(make_texture_mesh("spot", 0.03)) is None
    assert refine_cut_off_tips(make_texture_mesh("fandisk", 0.05)) is None


@pytest.mark.parametrize(("name", "measured"), [("stanford-bunny", 1.486), ("armadillo", 1.630)])
def test_tips_refined_at_the_coarsest_scale(name, measured):
    # Bunny at 0.05 (holes): the first rebuild's new draw of the holes left crossings there,
    # the second tiles (1.721 before tips were refined on surfaces with holes); armadillo at
    # 0.05: 1.893 before a rebuild that leaves crossings was followed by others (the texture
    # mesh without its sideways triangle now tiles at the first). Issue 3 asks <= 1.65.
    tm = make_texture_mesh(name, 0.05)
    tiling = tritex.tile_surface(tm.mesh, tm)
    assert len(tiling.texture_mesh.refined_near) > 0
    assert tiling.figures.distortion["conformal_p95"] <= measured + 0.02


def test_tips_keep_clear_of_holes():
    tm = make_texture_mesh("stanford-bunny", 0.05)
    clearance = (THIN.tip_near + 1) * tm.edge_length
    tips = cut_off_tips(tm, clearance)
    assert len(tips) >= 4  # measured 5, on the ears
    rims = tm.mesh.vertices[np.concatenate(tm.mesh.boundary_loops)]
    to_holes = cKDTree(rims).query(tips)[0]
    assert (to_holes > clearance).all()
    # The ear tips are about 10 L from the holes: past the nearest one's distance, it goes.
    far = cut_off_tips(tm, to_holes.min())
    assert len(far) and (cKDTree(rims).query(far)[0] > to_holes.min()).all()
    refined = refine_cut_off_tips(tm, seed=1)
    assert refined.summary()["boundary_loops"] == {"input": 5, "texture_mesh": 5}
    assert refined.summary()["euler"]["texture_mesh"] == refined.summary()["euler"]["input"]
