"""The user's mesh as the bake sees it: triangles and UVs in one set of arrays, and the file
it came from, to be written back unchanged but for its base colour."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import MeshError

FORMATS = (".glb", ".gltf", ".obj")


@dataclass(frozen=True, eq=False)
class UserMesh:
    """The triangles to bake into, and where they came from.

    Attributes
    ----------
    name : str
        The file (or ``"<arrays>"``), for messages.
    positions : (n, 3) float64
        World-space vertices (glTF: each primitive through its node's matrix).
    triangles : (m, 3) int64
    uv : (n, 2) float64 or None
        The UV layout, glTF convention (v down); None if the mesh has none.
    normals : (n, 3) float64 or None
    faces : int
        Faces as the file counts them (OBJ polygons, glTF triangles).
    source : GltfDocument, ObjSurface or None
        The parsed file, to write back.
    primitives : list
        glTF: ``(mesh, primitive, first vertex, vertex count)`` of each baked primitive.
    unwrap : object or None
        The automatic unwrap, when ``uv`` came from it (:class:`~tritex.bake.unwrap.Unwrap`).
    """

    name: str
    positions: np.ndarray
    triangles: np.ndarray
    uv: np.ndarray | None
    normals: np.ndarray | None
    faces: int
    source: object = None
    primitives: list = ()
    unwrap: object = None

    def with_unwrap(self, unwrap) -> UserMesh:
        """This mesh laid out by ``unwrap`` (vertices split at its seams)."""
        vm = unwrap.vertex
        return replace(self, positions=self.positions[vm], triangles=unwrap.triangles,
                       uv=unwrap.uv,
                       normals=None if self.normals is None else self.normals[vm],
                       unwrap=unwrap)


def read_user_mesh(path) -> UserMesh:
    """Read a .glb, .gltf or .obj as it is (no welding or repair).

    Raises
    ------
    MeshError
        Missing, unknown-format or unreadable files, and files with no triangles.
    """
    from .gltf_io import read_gltf
    from .obj_io import read_obj

    p = Path(path)
    if not p.is_file():
        raise MeshError(f"{p}: no such file; check the path.")
    suffix = p.suffix.lower()
    if suffix not in FORMATS:
        raise MeshError(
            f"{p}: tritex bake reads {', '.join(FORMATS)} (meshes that carry UVs), not "
            f"'{p.suffix}'; convert it, or texture it with `tritex texture`."
        )
    if suffix == ".obj":
        s = read_obj(p)
        return UserMesh(str(p), s.positions, s.triangles, s.uv, s.normals, s.faces, s)
    doc, s = read_gltf(p)
    return UserMesh(str(p), s.positions, s.triangles, s.uv, s.normals, len(s.triangles), doc,
                    s.primitives)


def arrays_user_mesh(positions, triangles, uv=None) -> UserMesh:
    """A :class:`UserMesh` of plain arrays (vertices (n, 3), triangles (m, 3), uv (n, 2) glTF
    convention or None)."""
    v = np.asarray(positions, np.float64)
    f = np.asarray(triangles, np.int64)
    if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3:
        raise MeshError(f"<arrays>: vertices {v.shape} and triangles {f.shape}, expected (n, 3) "
                        "and (m, 3); pass a triangle mesh.")
    if uv is not None:
        uv = np.asarray(uv, np.float64)
        if uv.shape != (len(v), 2):
            raise MeshError(f"<arrays>: uv has shape {uv.shape}, expected ({len(v)}, 2); give "
                            "one UV per vertex.")
    return UserMesh("<arrays>", v, f, uv, None, len(f))
