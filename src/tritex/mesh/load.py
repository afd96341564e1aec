"""Read a mesh file (OBJ, PLY, STL, OFF, glTF/GLB) through trimesh and validate it."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import MeshError
from .mesh import Mesh
from .repair import mesh_from_arrays

FORMATS = (".obj", ".ply", ".stl", ".off", ".gltf", ".glb")


def load_mesh(path) -> Mesh:
    """Load, validate and repair a triangle mesh file.

    Parameters
    ----------
    path : str or os.PathLike
        An ``.obj``, ``.ply``, ``.stl``, ``.off``, ``.gltf`` or ``.glb`` file. Polygons are
        triangulated; scenes are flattened into one mesh with their transforms applied.

    Returns
    -------
    Mesh
        See :func:`mesh_from_arrays` for the repairs made.

    Raises
    ------
    MeshError
        Missing, unreadable, truncated or unknown-format files, and every refusal of
        :func:`mesh_from_arrays`.
    """
    import trimesh

    p = Path(path)
    name = str(p)
    if not p.is_file():
        raise MeshError(f"{name}: no such file; check the path.")
    if p.suffix.lower() not in FORMATS:
        raise MeshError(
            f"{name}: unknown mesh format '{p.suffix}'; give one of {', '.join(FORMATS)}."
        )
    try:
        # A single mesh comes back as it is; only a scene (glTF, multi-object files) is merged
        # into one, as force="mesh" does for both, copying a 1.6M-face PLY for 0.65 s.
        loaded = trimesh.load(str(p), process=False)
        if isinstance(loaded, trimesh.Scene):
            loaded = loaded.to_mesh()
    except Exception as exc:  # trimesh raises many types for corrupt files
        raise MeshError(
            f"{name}: the file could not be read ({type(exc).__name__}: {exc}); "
            "it is truncated or not a valid mesh file."
        ) from None
    vertices = np.asarray(getattr(loaded, "vertices", np.zeros((0, 3))), dtype=np.float64)
    faces = np.asarray(getattr(loaded, "faces", np.zeros((0, 3))))
    if faces.size == 0:
        raise MeshError(
            f"{name}: the file contains no triangles (empty, truncated, or a point cloud); "
            "give a surface mesh."
        )
    return mesh_from_arrays(vertices, faces.astype(np.int64), name)
