"""Validate and repair mesh arrays: what is safe is repaired and counted, the rest refused."""

from __future__ import annotations

import numpy as np

from .. import tolerances as tol
from .._numba import njit
from ..errors import MeshError
from .mesh import Mesh
from .topology import first_occurrence_rows, oriented_components, split_nonmanifold_vertices


def mesh_from_arrays(vertices, faces, name: str = "<arrays>") -> Mesh:
    """Validate and repair a triangle mesh given as arrays.

    Repairs (each counted in ``Mesh.repairs``): welds duplicate vertices, drops degenerate,
    duplicate and unreferenced elements, splits non-manifold vertices into one vertex per fan,
    makes winding consistent per component and turns closed components outwards.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    name : str
        Named in error messages (the file path when called by :func:`load_mesh`).

    Returns
    -------
    Mesh

    Raises
    ------
    MeshError
        Empty mesh, NaN/inf coordinates, bad face indices, non-manifold edges (more than two
        faces on an edge: tritex refuses rather than guess how to split the sheets), or a
        non-orientable component.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces)
    if v.ndim != 2 or v.shape[1] != 3:
        raise MeshError(f"{name}: vertices have shape {v.shape}, expected (n, 3); pass 3D points.")
    if f.ndim != 2 or f.shape[1] != 3 or not np.issubdtype(f.dtype, np.integer):
        raise MeshError(
            f"{name}: faces have shape {f.shape} and dtype {f.dtype}, expected (m, 3) integers; "
            "triangulate the mesh first."
        )
    f = f.astype(np.int64)
    if len(f) == 0 or len(v) == 0:
        raise MeshError(f"{name}: the mesh has no faces; give a file that contains triangles.")
    if not np.isfinite(v).all():
        bad = int((~np.isfinite(v).all(axis=1)).sum())
        raise MeshError(
            f"{name}: {bad} vertices have NaN or infinite coordinates; fix or remove them."
        )
    if f.min() < 0 or f.max() >= len(v):
        raise MeshError(
            f"{name}: face indices run from {f.min()} to {f.max()} but there are {len(v)} "
            "vertices; the file is corrupt."
        )
    repairs: dict[str, int] = {}
    diag = _diagonal(v)
    welded, f = _weld(v, f, diag, repairs)
    f = _drop_bad_faces(welded, f, diag if welded is v else _diagonal(welded), repairs)
    v = welded
    if len(f) == 0:
        raise MeshError(f"{name}: every face is degenerate (zero area); the mesh has no surface.")
    mesh = Mesh(v, f, name)
    _refuse_nonmanifold_edges(mesh)
    v, f = _split_fans(mesh, repairs)
    v, f = _drop_unreferenced(v, f, repairs)
    if v is not mesh.vertices or f is not mesh.faces:
        mesh = Mesh(v, f, name)
    return mesh.reoriented(_orientation(mesh, repairs), repairs)


def _diagonal(v) -> float:
    """The bounding-box diagonal the tolerances scale by (1 for a single point)."""
    return float(np.linalg.norm(v.max(0) - v.min(0))) or 1.0


def _weld(v, f, diag, repairs):
    q = np.round(v / (tol.MERGE_REL * diag)).astype(np.int64)
    label, first = first_occurrence_rows(q)
    merged = len(v) - len(first)
    if merged:
        repairs["merged_vertices"] = merged
        # Keep the first occurrence's coordinates, in first-occurrence order.
        v = v[first]
        f = label[f]
    return v, f


def _drop_bad_faces(v, f, diag, repairs):
    degenerate = njit(_degenerate_kernel)(np.ascontiguousarray(v), np.ascontiguousarray(f),
                                          2 * tol.DEGENERATE_AREA_REL2 * diag * diag)
    if degenerate.any():
        repairs["degenerate_faces"] = int(degenerate.sum())
    f = f[~degenerate]
    _, first = first_occurrence_rows(np.sort(f, axis=1))
    if len(first) < len(f):
        repairs["duplicate_faces"] = len(f) - len(first)
        f = f[first]
    return f


def _degenerate_kernel(v, f, limit):
    """(m,) bool faces with a repeated vertex or twice their area at most ``limit``, the
    area as ``np.linalg.norm(np.cross(b - a, c - a))`` gives it, to the bit (the same
    operations in the same order, without its (m, 3, 3) temporaries)."""
    out = np.zeros(len(f), np.bool_)
    for i in range(len(f)):
        a, b, c = f[i, 0], f[i, 1], f[i, 2]
        if a == b or b == c or c == a:
            out[i] = True
            continue
        ux, uy, uz = v[b, 0] - v[a, 0], v[b, 1] - v[a, 1], v[b, 2] - v[a, 2]
        wx, wy, wz = v[c, 0] - v[a, 0], v[c, 1] - v[a, 1], v[c, 2] - v[a, 2]
        x = uy * wz - uz * wy
        y = uz * wx - ux * wz
        z = ux * wy - uy * wx
        out[i] = np.sqrt(x * x + y * y + z * z) <= limit
    return out


def _refuse_nonmanifold_edges(mesh):
    count = mesh.edge_face_count
    if (count > 2).any():
        a, b = mesh.edges[np.argmax(count > 2)]
        raise MeshError(
            f"{mesh.name}: {int((count > 2).sum())} edges are shared by more than two faces "
            f"(e.g. between vertices {a} and {b}); split the mesh into separate manifold sheets."
        )


def _split_fans(mesh, repairs):
    new_faces, source = split_nonmanifold_vertices(mesh.faces, mesh.face_edges, len(mesh.edges))
    extra = len(source) - np.count_nonzero(np.bincount(source))
    if extra == 0:
        return mesh.vertices, mesh.faces
    repairs["split_nonmanifold_vertices"] = extra
    return mesh.vertices[source], new_faces


def _drop_unreferenced(v, f, repairs):
    used = np.zeros(len(v), bool)
    used[f.ravel()] = True
    if not used.all():
        repairs["unreferenced_vertices"] = int((~used).sum())
        remap = np.cumsum(used) - 1
        v, f = v[used], remap[f]
    return v, f


def _orientation(mesh, repairs) -> np.ndarray:
    """(m,) bool faces to turn over: consistent winding per component, closed ones outwards."""
    labels, flip, orientable = oriented_components(mesh.faces, mesh.face_edges, len(mesh.edges))
    # cached_property stores in the instance dict, which a frozen dataclass leaves open.
    mesh.__dict__.setdefault("face_components", labels)
    if not orientable.all():
        comps = np.unique(mesh.face_components[~orientable])
        raise MeshError(
            f"{mesh.name}: {len(comps)} connected components are non-orientable (like a Moebius "
            "strip) and cannot carry oriented tiles; remove or cut them."
        )
    f = mesh.faces.copy()
    f[flip] = f[flip][:, ::-1]
    # Closed components face outwards: positive signed volume.
    comp = mesh.face_components
    p = mesh.vertices[f]
    vol = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2]))
    vol_c = np.bincount(comp, weights=vol, minlength=mesh.n_components)
    open_c = np.zeros(mesh.n_components, bool)
    boundary_faces = np.any(mesh.edge_face_count[mesh.face_edges] == 1, axis=1)
    open_c[comp[boundary_faces]] = True
    inward = (vol_c < 0) & ~open_c
    turn = inward[comp]
    changed = int((flip ^ turn).sum())
    if changed:
        repairs["flipped_faces"] = changed
    return flip ^ turn
