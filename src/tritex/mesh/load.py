"""Read a mesh file (plain OBJ by tritex.mesh.obj, PLY by tritex.mesh.ply; other OBJ, STL, OFF,
glTF/GLB through trimesh) and validate it."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import MeshError
from .mesh import Mesh
from .obj import read_obj
from .ply import read_ply
from .repair import mesh_from_arrays

FORMATS = (".obj", ".ply", ".stl", ".off", ".gltf", ".glb")


def load_mesh(path) -> Mesh:
    """Load, validate and repair a triangle mesh file.

    Parameters
    ----------
    path : str or os.PathLike
        An ``.obj``, ``.ply``, ``.stl``, ``.off``, ``.gltf`` or ``.glb`` file. Polygons are
        triangulated (PLY triangle strips too, see :mod:`tritex.mesh.ply`); scenes are
        flattened into one mesh with their transforms applied.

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
    p = Path(path)
    name = str(p)
    if not p.is_file():
        raise MeshError(f"{name}: no such file; check the path.")
    if p.suffix.lower() not in FORMATS:
        raise MeshError(
            f"{name}: unknown mesh format '{p.suffix}'; give one of {', '.join(FORMATS)}."
        )
    plain = _read(read_obj, p, name) if p.suffix.lower() == ".obj" else None
    if p.suffix.lower() == ".ply":
        vertices, faces = _read(read_ply, p, name)
    elif plain is not None:
        vertices, faces = plain
    else:
        loaded = _read(_load_trimesh, p, name)
        vertices = np.asarray(getattr(loaded, "vertices", np.zeros((0, 3))), dtype=np.float64)
        faces = np.asarray(getattr(loaded, "faces", np.zeros((0, 3))))
    if faces.size == 0:
        raise MeshError(
            f"{name}: the file contains no triangles (empty, truncated, or a point cloud); "
            "give a surface mesh."
        )
    return mesh_from_arrays(vertices, faces.astype(np.int64), name)


def _read(reader, p: Path, name: str):
    """Call ``reader(p)``, turning the errors of a corrupt file into one MeshError sentence."""
    try:
        return reader(p)
    except MeshError:
        raise
    except Exception as exc:  # trimesh raises many types for corrupt files
        raise MeshError(
            f"{name}: the file could not be read ({type(exc).__name__}: {exc}); "
            "it is truncated or not a valid mesh file."
        ) from None


def _load_trimesh(p: Path):
    """Load a non-PLY file with trimesh, as one mesh."""
    import trimesh

    # Only a scene (glTF, multi-object files) is merged: force="mesh" would copy every mesh.
    loaded = trimesh.load(str(p), process=False)
    return loaded.to_mesh() if isinstance(loaded, trimesh.Scene) else loaded
