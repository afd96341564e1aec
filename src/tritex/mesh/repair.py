"""Validate and repair mesh arrays: what is safe is repaired and counted, the rest refused."""

from __future__ import annotations

import numpy as np

from .. import tolerances as tol
from ..errors import MeshError
from .mesh import Mesh
from .topology import orientation_flips, split_nonmanifold_vertices, unique_rows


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
    v, f = _weld(v, f, repairs)
    f = _drop_bad_faces(v, f, repairs)
    if len(f) == 0:
        raise MeshError(f"{name}: every face is degenerate (zero area); the mesh has no surface.")
    mesh = Mesh(v, f, name)
    _refuse_nonmanifold_edges(mesh)
    v, f = _split_fans(mesh, repairs)
    v, f = _drop_unreferenced(v, f, repairs)
    if v is not mesh.vertices or f is not mesh.faces:
        mesh = Mesh(v, f, name)
    return mesh.reoriented(_orientation(mesh, repairs), repairs)


def _weld(v, f, repairs):
    diag = float(np.linalg.norm(v.max(0) - v.min(0))) or 1.0
    q = np.round(v / (tol.MERGE_REL * diag)).astype(np.int64)
    _, first, inverse = unique_rows(q)
    merged = len(v) - len(first)
    if merged:
        repairs["merged_vertices"] = merged
        # Keep the first occurrence's coordinates, in first-occurrence order.
        order = np.argsort(first)
        rank = np.zeros_like(order)
        rank[order] = np.arange(len(order))
        v = v[first[order]]
        f = rank[inverse.ravel()][f]
    return v, f


def _drop_bad_faces(v, f, repairs):
    repeated = (f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 2] == f[:, 0])
    p = v[f]
    area2 = np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    diag = float(np.linalg.norm(v.max(0) - v.min(0))) or 1.0
    degenerate = repeated | (area2 <= 2 * tol.DEGENERATE_AREA_REL2 * diag * diag)
    if degenerate.any():
        repairs["degenerate_faces"] = int(degenerate.sum())
    f = f[~degenerate]
    _, first, _ = unique_rows(np.sort(f, axis=1))
    if len(first) < len(f):
        repairs["duplicate_faces"] = len(f) - len(first)
        f = f[np.sort(first)]
    return f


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
    flip, orientable = orientation_flips(mesh.faces, mesh.face_edges, len(mesh.edges),
                                          mesh.face_components)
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
