"""Loading, repair and refusal of mesh files (tritex.mesh.load, tritex.mesh.repair)."""

import numpy as np
import pytest

from tests.conftest import ALL_MESHES, shared_mesh
from tritex import MeshError, load_mesh, mesh_from_arrays
from tritex.mesh.topology import edge_topology

TETRA_OBJ = """v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
f 1 3 2
f 1 2 4
f 2 3 4
f 3 1 4
"""


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text) if isinstance(text, str) else p.write_bytes(text)
    return p


def signed_volume(mesh):
    p = mesh.vertices[mesh.faces]
    return np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0


def test_tetrahedron_hand_computed(tmp_path):
    mesh = load_mesh(write(tmp_path, "t.obj", TETRA_OBJ))
    assert mesh.vertices.shape == (4, 3) and mesh.faces.shape == (4, 3)
    assert mesh.repairs == {}
    assert mesh.n_components == 1 and mesh.boundary_loops == []
    assert mesh.component_euler().tolist() == [2]
    assert signed_volume(mesh) == pytest.approx(1 / 6, abs=1e-15)
    assert mesh.area == pytest.approx(1.5 + np.sqrt(3) / 2, abs=1e-12)


def test_inward_tetrahedron_is_turned_outwards(tmp_path):
    flipped = TETRA_OBJ.replace("f 1 3 2", "f 1 2 3").replace("f 1 2 4", "f 1 4 2")
    flipped = flipped.replace("f 2 3 4", "f 2 4 3").replace("f 3 1 4", "f 3 4 1")
    mesh = load_mesh(write(tmp_path, "t.obj", flipped))
    assert signed_volume(mesh) == pytest.approx(1 / 6, abs=1e-15)
    assert mesh.repairs["flipped_faces"] == 4
    # The edge topology carried over from before the faces were turned is the true one.
    edges, face_edges = edge_topology(mesh.faces)
    assert np.array_equal(mesh.edges, edges) and np.array_equal(mesh.face_edges, face_edges)


def test_square_with_repairs():
    # Two triangles of a unit square with their own copies of the diagonal's vertices, one
    # face wound the other way, an unreferenced vertex and a zero-area face.
    v = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 0], [0, 1, 0], [0, 0, 0], [5, 5, 5]]
    f = [[0, 1, 2], [3, 5, 4], [0, 1, 1]]
    mesh = mesh_from_arrays(v, f)
    assert len(mesh.vertices) == 4 and len(mesh.faces) == 2
    assert mesh.repairs == {
        "merged_vertices": 2, "degenerate_faces": 1, "unreferenced_vertices": 1,
        "flipped_faces": 1,
    }
    assert len(mesh.boundary_loops) == 1 and len(mesh.boundary_loops[0]) == 4
    assert mesh.component_euler().tolist() == [1]
    n = mesh.face_normals
    assert np.allclose(n, n[0])


def test_quads_are_triangulated(tmp_path):
    mesh = load_mesh(write(tmp_path, "q.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"))
    assert len(mesh.faces) == 2 and mesh.area == pytest.approx(1.0)


def test_bowtie_vertex_is_split():
    v = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]]
    mesh = mesh_from_arrays(v, [[0, 1, 2], [0, 3, 4]])
    assert mesh.repairs["split_nonmanifold_vertices"] == 1
    assert len(mesh.vertices) == 6 and mesh.n_components == 2


def test_components_kept_apart(tmp_path):
    two = TETRA_OBJ + "".join(
        f"v {x + 3} {y} {z}\n" for x, y, z in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    ) + "f 5 7 6\nf 5 6 8\nf 6 7 8\nf 7 5 8\n"
    mesh = load_mesh(write(tmp_path, "two.obj", two))
    assert mesh.n_components == 2
    assert mesh.component_euler().tolist() == [2, 2]


@pytest.mark.parametrize(
    ("name", "content", "needle"),
    [
        ("missing.obj", None, "no such file"),
        ("mesh.xyz", "v 0 0 0\n", "unknown mesh format"),
        ("empty.obj", "", "no triangles"),
        ("points.obj", "v 0 0 0\nv 1 0 0\n", "no triangles"),
        ("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "NaN or infinite"),
        ("inf.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "NaN or infinite"),
        ("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "degenerate"),
        (
            "fin.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n",
            "more than two faces",
        ),
    ],
)
def test_bad_files_are_refused(tmp_path, name, content, needle):
    path = tmp_path / name if content is None else write(tmp_path, name, content)
    with pytest.raises(MeshError, match=needle) as info:
        load_mesh(path)
    assert str(path) in str(info.value)


def test_truncated_binary_ply_is_refused(tmp_path):
    from tritex.export.ply import ply_bytes

    mesh = shared_mesh("spot")
    data = ply_bytes(mesh.vertices, mesh.faces)
    path = write(tmp_path, "cut.ply", data[: len(data) // 2])
    with pytest.raises(MeshError, match="cut.ply"):
        load_mesh(path)


def test_moebius_strip_is_refused():
    n = 12
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rows = []
    for s in (-0.3, 0.3):
        r = 1 + s * np.cos(t / 2)
        rows.append(np.stack([r * np.cos(t), r * np.sin(t), s * np.sin(t / 2)], axis=1))
    v = np.vstack(rows)  # v[i] inner edge, v[n + i] outer edge; the strip's ends join crossed
    f = []
    for i in range(n):
        j = (i + 1) % n
        a, b, c, d = i, j, n + j, n + i
        if j == 0:
            b, c = n + j, j  # the half twist
        f += [[a, b, c], [a, c, d]]
    with pytest.raises(MeshError, match="non-orientable"):
        mesh_from_arrays(v, f)


@pytest.mark.parametrize("name", ALL_MESHES)
def test_shared_meshes_load_manifold_and_oriented(name):
    mesh = shared_mesh(name)
    assert (mesh.edge_face_count <= 2).all()
    # Consistent winding: every interior edge is traversed once in each direction.
    d = mesh.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    assert len(np.unique(d, axis=0)) == len(d)
    expected_loops = {"stanford-bunny": 5, "alligator": 1, "woody": 1}.get(name, 0)
    assert len(mesh.boundary_loops) == expected_loops
    if expected_loops == 0:
        assert signed_volume(mesh) > 0


def test_glb_scene_is_merged_into_one_mesh(tmp_path):
    import trimesh

    # Two tetrahedra in one glTF scene, the second moved by its node's transform.
    a = trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
                        [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], process=False)
    scene = trimesh.Scene()
    scene.add_geometry(a, node_name="a")
    moved = trimesh.transformations.translation_matrix([3, 0, 0])
    scene.add_geometry(a.copy(), node_name="b", transform=moved)
    path = tmp_path / "two.glb"
    scene.export(path)
    mesh = load_mesh(path)
    assert len(mesh.faces) == 8 and mesh.n_components == 2
    assert mesh.vertices[:, 0].max() == pytest.approx(4.0)
    assert mesh.component_euler().tolist() == [2, 2]
