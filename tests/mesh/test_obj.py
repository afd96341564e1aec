"""The plain-OBJ reader (tritex.mesh.obj): trimesh's arrays for the forms it reads, None (so
trimesh reads the file) for the others."""

import numpy as np
import pytest

from tests.conftest import shared_mesh_path
from tritex import load_mesh, mesh_from_arrays
from tritex.mesh.obj import read_obj

# A square of two triangles, a vertex written twice, a zero-area face and, at vertex 1, a
# second fan touching the first only there (a pinch); the last vertex is used by no face.
PINCHED = """# a hand-made mesh
v 0 0 0
v 1 0 0
v 0 1 0
v 1 1 0
v 1 0 0
v -1 0 0
v 0 -1 0
v -1 -1 0
v 1 2 0
v 9 9 9
o square
f 1 5 4
f 1 4 3
g fan
s off
f 1 6 8
f 1 8 7
f 2 4 9
"""


def trimesh_arrays(path):
    import trimesh

    m = trimesh.load(str(path), process=False)
    return np.asarray(m.vertices, np.float64), np.asarray(m.faces, np.int64)


def same_mesh(a, b):
    return (np.array_equal(a.vertices, b.vertices) and np.array_equal(a.faces, b.faces)
            and a.repairs == b.repairs)


def with_corners(text, form):
    """``text`` with each face corner ``i`` written as ``form.format(i)``."""
    lines = []
    for line in text.splitlines():
        if line.startswith("f "):
            line = "f " + " ".join(form.format(int(i)) for i in line.split()[1:])
        lines.append(line)
    return "\n".join(lines) + "\n"


def test_pinched_mesh_by_hand(tmp_path):
    path = tmp_path / "p.obj"
    path.write_text(PINCHED)
    mesh = load_mesh(path)
    # Vertex 4 welds onto 1, face 2 4 9 is dropped, vertex 0 gets one copy per fan.
    assert mesh.repairs == {"merged_vertices": 1, "degenerate_faces": 1,
                            "split_nonmanifold_vertices": 1}
    assert mesh.vertices.tolist() == [[0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0],
                                      [-1, 0, 0], [0, -1, 0], [-1, -1, 0]]
    assert mesh.faces.tolist() == [[0, 2, 4], [0, 4, 3], [1, 5, 7], [1, 7, 6]]
    assert mesh.face_components.tolist() == [0, 0, 1, 1]


@pytest.mark.parametrize("form", ["{0}", "{0}/{0}", "{0}/1/{0}", "{0}/{0}/1"])
@pytest.mark.parametrize("newline", ["\n", "\r\n"])
def test_plain_forms_read_as_trimesh_reads_them(tmp_path, form, newline):
    text = with_corners(PINCHED, form) + "vt 0 0\nvt 1 0\nvn 0 0 1\n"
    path = tmp_path / "p.obj"
    path.write_bytes(text.replace("\n", newline).encode())
    ours = read_obj(path)
    assert ours is not None
    theirs = trimesh_arrays(path)
    # Without texture or normal indices the arrays are trimesh's; with them, trimesh's order
    # among a vertex's copies is its sort's, so the welded meshes are compared.
    if form == "{0}":
        assert np.array_equal(ours[0], theirs[0]) and np.array_equal(ours[1], theirs[1])
    assert same_mesh(mesh_from_arrays(*ours), mesh_from_arrays(*theirs))


@pytest.mark.parametrize(
    ("change", "why"),
    [
        (lambda t: t.replace("f 1 5 4", "f 1 5 4 2"), "a quad"),
        (lambda t: t.replace("f 1 5 4", "f -10 -6 -7"), "relative indices"),
        (lambda t: t.replace("f 1 5 4", "f 1 5 40"), "an index past the last vertex"),
        (lambda t: t.replace("v 0 0 0", "v 0 0 0 1 0 0"), "vertex colours"),
        (lambda t: with_corners(t, "{0}//1"), "vertex//normal corners"),
        (lambda t: t.replace("o square", "usemtl red"), "a material"),
        (lambda t: t + "l 1 2\n", "a polyline"),
        (lambda t: t.replace("v 1 2 0", "v 1 2-e1 0"), "an exponent trimesh rewrites"),
        (lambda t: t.replace("v 9 9 9", "  v 9 9 9"), "an indented line"),
        (lambda t: t.replace("v 9 9 9", "v 9 nan 9"), "a NaN coordinate"),
        (lambda t: t.replace("# a hand-made mesh", "# \u00e9"), "non-ASCII text"),
    ],
)
def test_other_forms_are_left_to_trimesh(tmp_path, change, why):
    path = tmp_path / "p.obj"
    path.write_text(change(PINCHED), encoding="utf-8")
    assert read_obj(path) is None, why


def test_file_without_faces_is_left_to_trimesh(tmp_path):
    path = tmp_path / "p.obj"
    path.write_text("v 0 0 0\nv 1 0 0\n")
    assert read_obj(path) is None


@pytest.mark.parametrize("name", ["spot", "stanford-bunny"])
def test_shared_meshes_read_as_trimesh_reads_them(name):
    ours = read_obj(shared_mesh_path(name))
    assert ours is not None
    assert same_mesh(mesh_from_arrays(*ours), mesh_from_arrays(*trimesh_arrays(
        shared_mesh_path(name))))
