"""Read the user's Wavefront OBJ with its ``vt``, and write it back textured: the same
``v``, ``vt``, ``vn`` and ``f`` lines with a material naming the baked image."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import MeshError


@dataclass(frozen=True, eq=False)
class ObjSurface:
    """An OBJ's triangles, one vertex per distinct (v, vt, vn) corner.

    Attributes
    ----------
    lines : list of str
        The file's lines, kept to write it back.
    positions : (n, 3) float64
    uv : (n, 2) float64 or None
        glTF convention (v down: ``1 - vt``); None unless every face has ``vt``.
    normals : (n, 3) float64 or None
        From ``vn`` where every face has them.
    triangles : (m, 3) int64
        Polygons fanned into triangles.
    faces : int
        ``f`` lines in the file.
    corner_position : (n,) int64
        The ``v`` index (from 0) of each vertex.
    """

    lines: list
    positions: np.ndarray
    uv: np.ndarray | None
    normals: np.ndarray | None
    triangles: np.ndarray
    faces: int
    corner_position: np.ndarray


def read_obj(path) -> ObjSurface:
    """Parse an OBJ (``v``, ``vt``, ``vn``, ``f`` with negative indices; other lines kept).

    Raises
    ------
    MeshError
        Unreadable file, bad indices, or no faces (a point cloud).
    """
    p = Path(path)
    try:
        lines = p.read_text(errors="replace").splitlines()
    except OSError as exc:
        raise MeshError(f"{p}: the file could not be read ({exc}); check the path.") from None
    fast = _triangle_arrays(lines)
    v, vt, vn, corners, fan = fast if fast is not None else _parsed_lines(p, lines)
    if not len(fan):
        raise MeshError(
            f"{p}: the file contains no faces (empty, or a point cloud); give a surface mesh."
        )
    c = np.asarray(corners, np.int64)
    if (c[:, 0] < 0).any() or (c[:, 0] >= len(v)).any() or (c[:, 1] >= len(vt)).any() \
            or (c[:, 2] >= len(vn)).any():
        raise MeshError(f"{p}: a face refers to a vertex that does not exist; the file is "
                        "corrupt.")
    # One key per (v, vt, vn), ordered as the rows are: np.unique of rows, without its sort
    # of row views.
    nt, nn = len(vt) + 1, len(vn) + 1
    key = (c[:, 0] * nt + (c[:, 1] + 1)) * nn + (c[:, 2] + 1)
    first, inverse = np.unique(key, return_index=True, return_inverse=True)[1:]
    uniq = c[first]
    tri = inverse.ravel()[np.asarray(fan, np.int64)]
    pos = np.asarray(v, np.float64)[uniq[:, 0]]
    uv = None
    if (uniq[:, 1] >= 0).all() and len(vt):
        t = np.asarray(vt, np.float64)[uniq[:, 1]]
        uv = np.stack([t[:, 0], 1.0 - t[:, 1]], axis=1)
    normals = np.asarray(vn, np.float64)[uniq[:, 2]] if (uniq[:, 2] >= 0).all() and len(vn) \
        else None
    n_faces = sum(1 for line in lines if line.startswith("f ") or line.startswith("f\t"))
    return ObjSurface(lines, pos, uv, normals, tri.astype(np.int64), n_faces, uniq[:, 0])



def _triangle_arrays(lines):
    """``(v, vt, vn, corners, fan)`` of a file of plain ``v``/``vt``/``vn`` lines and
    triangles with positive indices, one layout for all (read with numpy); None for
    anything else (the line-by-line reader takes it)."""
    groups = {"v ": [], "vt ": [], "vn ": [], "f ": []}
    for line in lines:
        if line[:1] in ("v", "f"):
            key = line[:3] if line[:3] in groups else line[:2]
            if key not in groups:
                return None
            groups[key].append(line[len(key):])
    try:
        arrays = [np.array(" ".join(groups[k]).split(), np.float64) for k in ("v ", "vt ", "vn ")]
        tokens = " ".join(groups["f "]).split()
    except ValueError:
        return None
    faces = len(groups["f "])
    if faces == 0 or len(tokens) != 3 * faces or any(
            a.size != w * len(groups[k]) for a, w, k in zip(arrays, (3, 2, 3), ("v ", "vt ",
                                                                             "vn "), strict=True)):
        return None
    joined = " ".join(tokens)
    first = tokens[0]
    if joined.count("/") != first.count("/") * len(tokens) or \
            joined.count("//") != first.count("//") * len(tokens):
        return None
    fields = [k for k, text in enumerate(first.split("/")) if text]
    try:
        index = np.array(joined.replace("/", " ").split(), np.int64)
    except ValueError:
        return None
    if index.size != len(tokens) * len(fields) or (index <= 0).any():
        return None
    corners = np.full((len(tokens), 3), -1, np.int64)
    corners[:, fields] = index.reshape(len(tokens), len(fields)) - 1
    v, vt, vn = (a.reshape(-1, w) for a, w in zip(arrays, (3, 2, 3), strict=True))
    return v, vt, vn, corners, np.arange(len(tokens), dtype=np.int64).reshape(-1, 3)


def _parsed_lines(p, lines):
    """``(v, vt, vn, corners, fan)`` read line by line (polygons, negative indices)."""
    v, vt, vn, corners, fan = [], [], [], [], []
    for number, line in enumerate(lines, 1):
        parts = line.split()
        if not parts:
            continue
        try:
            if parts[0] == "v":
                v.append([float(x) for x in parts[1:4]])
            elif parts[0] == "vt":
                vt.append([float(parts[1]), float(parts[2]) if len(parts) > 2 else 0.0])
            elif parts[0] == "vn":
                vn.append([float(x) for x in parts[1:4]])
            elif parts[0] == "f":
                poly = [_corner(c, len(v), len(vt), len(vn)) for c in parts[1:]]
                if len(poly) >= 3:
                    base = len(corners)
                    corners += poly
                    fan += [(base, base + k, base + k + 1) for k in range(1, len(poly) - 1)]
        except (ValueError, IndexError):
            raise MeshError(
                f"{p}: line {number} ('{line.strip()[:40]}') is not valid OBJ; fix or remove it."
            ) from None
    return v, vt, vn, corners, fan

def _corner(token: str, nv: int, nt: int, nn: int) -> tuple[int, int, int]:
    """``v``, ``v/vt``, ``v//vn`` or ``v/vt/vn`` as 0-based indices (-1 for absent)."""
    fields = token.split("/")
    out = []
    for k, count in enumerate((nv, nt, nn)):
        text = fields[k] if k < len(fields) else ""
        if not text:
            out.append(-1)
            continue
        i = int(text)
        out.append(i - 1 if i > 0 else count + i)
    return out[0], out[1], out[2]


def textured_obj(surface: ObjSurface, mtl_name: str, material: str = "tritex_bake") -> str:
    """The OBJ text with its materials replaced by ``material`` from ``mtl_name``: every other
    line as it was."""
    out = [f"mtllib {mtl_name}"]
    placed = False
    for line in surface.lines:
        head = line.split(maxsplit=1)[0] if line.strip() else ""
        if head in ("mtllib", "usemtl"):
            continue
        if head == "f" and not placed:
            out.append(f"usemtl {material}")
            placed = True
        out.append(line)
    return "\n".join(out) + "\n"


def unwrapped_obj(surface: ObjSurface, uv, triangles, corner_position, mtl_name: str,
                  material: str = "tritex_bake") -> str:
    """An OBJ of the file's ``v`` lines as they were, new ``vt`` and triangles ``f v/vt``
    (after an automatic unwrap).

    Parameters
    ----------
    surface : ObjSurface
    uv : (k, 2) float
        glTF convention (v down).
    triangles : (m, 3) int
        Into ``uv``.
    corner_position : (k,) int
        ``v`` index (from 0) of each UV vertex.
    """
    keep = [line for line in surface.lines if line.startswith("v ")]
    vt = [f"vt {u:.9g} {1.0 - w:.9g}" for u, w in np.asarray(uv, np.float64)]
    pv = np.asarray(corner_position, np.int64)[triangles] + 1
    ti = np.asarray(triangles, np.int64) + 1
    f = [f"f {a}/{x} {b}/{y} {c}/{z}" for (a, b, c), (x, y, z) in zip(pv.tolist(), ti.tolist(),
                                                                      strict=True)]
    return "\n".join([f"mtllib {mtl_name}", *keep, *vt, f"usemtl {material}", *f]) + "\n"


def mtl_text(png_name: str, material: str = "tritex_bake") -> str:
    """A one-material MTL with ``png_name`` as diffuse map."""
    return f"newmtl {material}\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd {png_name}\n"
