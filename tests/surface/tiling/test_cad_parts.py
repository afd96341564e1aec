"""CAD-like parts: few, long faces, every vertex on a boundary or a sharp rim thinner than L.

Each of these failed before: the remesher splits no edge at a boundary or kept vertex, so the
flat hexagon's texture mesh was 60 triangles fanned from its centre (conformal p95 8.96), and
the thin disc's denser remesh of its rim asked the remesher to remesh no face at all (a
segmentation fault).
"""

import numpy as np
import pytest
import trimesh

import tritex
from tests.surface.conftest import hexagon
from tritex.surface.texture_mesh.remesh import _faces_near

# Tolerances: the harmonic p95 target of issue 3 at 0.02-0.03; no flipped UV face. The disc's
# rim, L / 3 high, is straddled by patches that wrap it: 1.80 tiled at L (1.40 where rounding
# its coordinates to an OBJ's 9 digits makes the remesh refine it to L / 2).
P95_MAX = 1.5
P95_THIN_RIM_MAX = 1.9


def tile(mesh, **size):
    return tritex.tile_surface(mesh, tritex.texture_mesh(mesh, **size))


def test_flat_hexagon_of_six_faces_tiles_like_a_fine_mesh():
    d = tile(hexagon(), edge_length=0.1).figures.distortion
    assert d["flipped_faces"] == 0
    assert d["conformal_p95"] <= P95_MAX


def test_thin_disc_with_fan_caps_tiles():
    # Radius 1, 0.03 thick (L / 3 at scale 0.03), caps of 96 faces as long as the radius.
    c = trimesh.creation.cylinder(radius=1.0, height=0.03, sections=96)
    disc = tritex.mesh_from_arrays(c.vertices, c.faces, name="disc")
    d = tile(disc, scale=0.03).figures.distortion
    assert d["flipped_faces"] == 0
    assert d["conformal_p95"] <= P95_THIN_RIM_MAX


@pytest.mark.parametrize("name, make", [
    # Before: p95 2.49 (a washer, genus 1, 0.1 thick); "a geodesic path point lies 1.4e-09
    # off" (a rod 0.1 across, under 2 L); 13577 edges crossing after 12 repair rounds (a
    # 2 x 0.2 x 1 beam of 12 faces).
    ("washer", lambda: trimesh.creation.annulus(r_min=0.5, r_max=1.0, height=0.1, sections=64)),
    ("rod", lambda: trimesh.creation.cylinder(radius=0.05, height=2.0, sections=24)),
    ("beam", lambda: trimesh.creation.box((2.0, 0.2, 1.0))),
])
def test_thin_cad_parts_tile_at_the_default_scale(name, make):
    m = make()
    d = tile(tritex.mesh_from_arrays(m.vertices, m.faces, name=name), scale=0.03).figures
    assert d.distortion["flipped_faces"] == 0 and d.crossing_chords == 0
    assert d.distortion["conformal_p95"] <= P95_MAX


def test_faces_near_marked_vertices_grow_past_a_bow_tie():
    # In the hexagon's fan of 6, two opposite faces, sharing only the centre, alone have every
    # corner marked: the remesher cannot take that vertex, so the fan is taken whole.
    h = hexagon()
    u, g = h.vertices, h.faces
    other = g[3]
    assert len(np.intersect1d(other, g[0])) == 1  # opposite: the fan as built, in order
    marked = np.isin(np.arange(len(u)), np.r_[g[0], other])
    assert _faces_near(u, g, marked, 1e-9).all()
    centre = np.intersect1d(g[0], other)
    marked[centre] = False
    assert not _faces_near(u, g, marked, 1e-9).any()
