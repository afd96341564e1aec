"""Reading PLY geometry: faces, triangle strips, ASCII and binary (tritex.mesh.ply)."""

import struct

import numpy as np
import pytest

from tritex import MeshError, load_mesh
from tritex.mesh.ply import fan_triangles, read_ply, strip_triangles

# A 1 x 2 grid of unit squares in the z = 0 plane, vertex i at (i % 2, i // 2, 0).
GRID = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0), (0, 2, 0), (1, 2, 0)]
# The unit tetrahedron as one strip, every triangle facing out.
TETRA = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_STRIP = [0, 2, 1, 3, 0, 2]

FORMATS = {"ascii": None, "binary_little_endian": "<", "binary_big_endian": ">"}


def ply_file(path, fmt, vertices, faces=(), strips=()):
    """Write a PLY with float x y z, a uchar-counted face list (with an int property after
    it, which must be skipped) and an int-counted tristrips list."""
    header = [f"ply\nformat {fmt} 1.0\ncomment hand-made\nelement vertex {len(vertices)}\n"
              "property float x\nproperty float y\nproperty float z\n"]
    if faces:
        header.append(f"element face {len(faces)}\nproperty list uchar int vertex_indices\n"
                      "property int flags\n")
    if strips:
        header.append(f"element tristrips {len(strips)}\nproperty list int int vertex_indices\n")
    header.append("end_header\n")
    e = FORMATS[fmt]
    if e is None:
        rows = [" ".join(map(str, v)) for v in vertices]
        rows += [" ".join(map(str, [len(f), *f, 7])) for f in faces]
        rows += [" ".join(map(str, [len(s), *s])) for s in strips]
        body = ("\n".join(rows) + "\n").encode()
    else:
        body = b"".join(struct.pack(e + "3f", *v) for v in vertices)
        body += b"".join(struct.pack(f"{e}B{len(f)}ii", len(f), *f, 7) for f in faces)
        body += b"".join(struct.pack(f"{e}i{len(s)}i", len(s), *s) for s in strips)
    path.write_bytes("".join(header).encode() + body)
    return path


def test_strip_winding_alternates():
    # Triangle i is (s[i], s[i+1], s[i+2]) for even i, (s[i+1], s[i], s[i+2]) for odd i.
    tri = strip_triangles([0, 1, 2, 3, 4, 5], [6], 6)
    assert tri.tolist() == [[0, 1, 2], [2, 1, 3], [2, 3, 4], [4, 3, 5]]


def test_strip_restarts_at_minus_one_and_at_each_list():
    tri = strip_triangles([0, 1, 2, 3, -1, 2, 3, 4, 0, 1, 2], [8, 3], 6)
    assert tri.tolist() == [[0, 1, 2], [2, 1, 3], [2, 3, 4], [0, 1, 2]]


def test_strip_stitches_are_dropped_and_keep_the_parity():
    # 3 3 4 4 joins two strips; the four triangles that repeat a vertex are dropped.
    tri = strip_triangles([0, 1, 2, 3, 3, 4, 4, 5, 1], [9], 6)
    assert tri.tolist() == [[0, 1, 2], [2, 1, 3], [4, 5, 1]]


def test_strip_index_out_of_range_is_refused():
    with pytest.raises(MeshError, match=r"s.ply: a triangle strip refers to vertex 6 but the "
                       r"file has 6 vertices .*; the file is corrupt, export it again\."):
        strip_triangles([0, 1, 6], [3], 6, "s.ply")
    with pytest.raises(MeshError, match="vertex -2"):
        strip_triangles([0, 1, -2], [3], 6, "s.ply")


def test_fans():
    tri = fan_triangles([0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 0, 1], [4, 5, 3, 2])
    assert tri.tolist() == [
        [0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7], [4, 7, 8], [9, 10, 11],
    ]


@pytest.mark.parametrize("fmt", FORMATS)
def test_faces_of_mixed_sizes_and_strips(tmp_path, fmt):
    path = ply_file(tmp_path / "m.ply", fmt, GRID, faces=[[0, 1, 3, 2], [2, 3, 5]],
                    strips=[[2, 3, 4, 5], [0, 1, 2, -1, 1, 3, 2]])
    vertices, faces = read_ply(path)
    assert vertices.dtype == np.float64 and vertices.tolist() == [list(v) for v in GRID]
    assert faces.dtype == np.int64
    assert faces.tolist() == [[0, 1, 3], [0, 3, 2], [2, 3, 5],  # fans
                              [2, 3, 4], [4, 3, 5], [0, 1, 2], [1, 3, 2]]  # strips


@pytest.mark.parametrize("fmt", FORMATS)
def test_equal_length_faces_read_in_one_block(tmp_path, fmt):
    path = ply_file(tmp_path / "q.ply", fmt, GRID, faces=[[0, 1, 3, 2], [2, 3, 5, 4]])
    assert read_ply(path)[1].tolist() == [[0, 1, 3], [0, 3, 2], [2, 3, 5], [2, 5, 4]]


@pytest.mark.parametrize("fmt", FORMATS)
def test_tetrahedron_strip_loads_outward_with_no_repair(tmp_path, fmt):
    # A wrong winding of odd triangles would need flips (or be refused as non-orientable).
    mesh = load_mesh(ply_file(tmp_path / "t.ply", fmt, TETRA, strips=[TETRA_STRIP]))
    assert len(mesh.faces) == 4 and mesh.repairs == {}
    p = mesh.vertices[mesh.faces]
    volume = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0
    assert volume == pytest.approx(1 / 6, abs=1e-15)


@pytest.mark.parametrize("fmt", FORMATS)
def test_strip_out_of_range_names_the_file(tmp_path, fmt):
    path = ply_file(tmp_path / "bad.ply", fmt, TETRA, strips=[[0, 2, 1, 9]])
    with pytest.raises(MeshError, match=r"bad.ply: a triangle strip refers to vertex 9"):
        load_mesh(path)


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian"])
def test_truncated_body_is_refused(tmp_path, fmt):
    path = ply_file(tmp_path / "cut.ply", fmt, GRID, faces=[[0, 1, 3, 2], [2, 3, 5]])
    path.write_bytes(path.read_bytes()[:-6])
    with pytest.raises(MeshError, match="cut.ply: the PLY body ends before"):
        read_ply(path)


@pytest.mark.parametrize(
    ("header", "needle"),
    [("ply\nformat ascii 1.0\nelement vertex 0\nproperty half x\nend_header\n",
      "unreadable PLY property 'property half x'"),
     ("ply\nformat binary_middle_endian 1.0\nend_header\n", "unreadable PLY header line"),
     ("ply\nelement vertex 0\nend_header\n", "gives no known format"),
     ("solid x\n", "not a PLY file")],
)
def test_bad_headers_are_one_sentence(tmp_path, header, needle):
    path = tmp_path / "h.ply"
    path.write_text(header)
    with pytest.raises(MeshError, match=needle):
        read_ply(path)
