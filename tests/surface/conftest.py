"""Texture meshes for the surface-tiling tests.

``make_texture_mesh(name, scale)`` returns the project's :func:`tritex.texture_mesh` on a shared
mesh; ``standin_texture_mesh`` (gpytoolbox's isotropic remesh, vertices located by exact closest
points) is kept as an independent texture mesh for comparisons.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

from tests.conftest import shared_mesh
from tritex.mesh.topology import boundary_loops
from tritex.surface import TextureMesh

N = 10  # subdivisions of each side of the hand-made patches (patch_grid)


def standin_texture_mesh(mesh, scale: float) -> TextureMesh:
    """An isotropic remesh of ``mesh`` at edge length ``scale * diagonal`` as a TextureMesh
    (boundary loops are left as they are, so use it on closed meshes)."""
    import gpytoolbox
    import igl

    length = scale * mesh.diagonal
    U, G = gpytoolbox.remesh_botsch(mesh.vertices, mesh.faces.astype(np.int32), i=5, h=length)
    _, face, closest = igl.point_mesh_squared_distance(U, mesh.vertices, mesh.faces)
    corners = mesh.vertices[mesh.faces[face]]
    bary = igl.barycentric_coordinates(closest, corners[:, 0], corners[:, 1], corners[:, 2])
    bary = np.clip(np.asarray(bary, np.float64), 0.0, None)
    bary /= bary.sum(axis=1, keepdims=True)
    return TextureMesh(
        mesh=mesh,
        host_face=np.asarray(face, np.int64),
        bary=bary,
        triangles=np.asarray(G, np.int64),
        edge_length=float(length),
        on_boundary=np.isin(np.arange(len(U)), np.concatenate([[], *boundary_loops(G)])),
    )


@cache
def make_texture_mesh(name: str, scale: float) -> TextureMesh:
    """A texture mesh on shared mesh ``name`` at ``scale`` (cached per session)."""
    from tritex import texture_mesh

    return texture_mesh(shared_mesh(name), scale=scale)


@pytest.fixture(scope="session")
def texture_mesh_factory():
    """``factory(name, scale) -> TextureMesh`` on the shared meshes."""
    return make_texture_mesh


def hexagon():
    """A flat regular hexagon of radius 1 as 6 faces fanned from its centre (a CAD-like open
    part: every vertex but the centre on its boundary)."""
    from tritex import mesh_from_arrays

    a = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    v = np.r_[[[0.0, 0.0, 0.0]], np.c_[np.cos(a), np.sin(a), np.zeros(6)]]
    f = np.c_[np.zeros(6, int), 1 + np.arange(6), 1 + (np.arange(6) + 1) % 6]
    return mesh_from_arrays(v, f, name="hexagon")


def grid_square(n: int = 8):
    """The unit square in z = 0 as an n x n grid of quads, two triangles each (a Mesh)."""
    from tritex import mesh_from_arrays

    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    v = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    i = np.arange(n * (n + 1)).reshape(n, n + 1)[:, :n].ravel()
    f = np.r_[np.stack([i, i + 1, i + n + 2], 1), np.stack([i, i + n + 2, i + n + 1], 1)]
    return mesh_from_arrays(v, f)


def texture_mesh_on_plane(mesh, points_xy, triangles, edge_length=0.3) -> TextureMesh:
    """A TextureMesh on planar ``mesh`` (z = 0) with vertices at ``points_xy`` (k, 2)."""
    p = np.asarray(points_xy, np.float64)
    c = mesh.vertices[mesh.faces][:, :, :2]  # (m, 3, 2)
    faces, bary = [], []
    for q in p:
        d = c - q
        area = lambda a, b: a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]  # noqa: E731
        w = np.stack([area(d[:, 1], d[:, 2]), area(d[:, 2], d[:, 0]), area(d[:, 0], d[:, 1])], 1)
        w /= w.sum(axis=1, keepdims=True)
        f = int(np.argmax(w.min(axis=1)))
        faces.append(f)
        bary.append(np.clip(w[f], 0, None) / np.clip(w[f], 0, None).sum())
    return TextureMesh(
        mesh=mesh, host_face=np.asarray(faces, np.int64), bary=np.asarray(bary),
        triangles=np.asarray(triangles, np.int64), edge_length=edge_length,
        on_boundary=np.zeros(len(p), bool),
    )


def patch_grid(seed):
    """A triangle split into ``N * N`` faces, its vertices jittered: ``(bary, faces, sides)``.

    ``bary`` (v, 3) are barycentric coordinates in the triangle, boundary vertices jittered along
    their side only; ``sides[j]`` lists the vertices of side ``j`` from corner ``j`` to ``j+1``.
    """
    rng = np.random.default_rng(seed)
    ij = np.array([(i, j) for j in range(N + 1) for i in range(N + 1 - j)])
    vid = {tuple(p): k for k, p in enumerate(ij)}
    faces = []
    for i, j in ij:
        if i + j < N:
            faces.append([vid[i, j], vid[i + 1, j], vid[i, j + 1]])
        if i + j < N - 1:
            faces.append([vid[i + 1, j], vid[i + 1, j + 1], vid[i, j + 1]])
    b = ij / N + rng.uniform(-0.3, 0.3, ij.shape) / N
    i, j = ij.T
    b[j == 0, 1] = 0.0
    b[i == 0, 0] = 0.0
    side1 = i + j == N
    b[side1, 1] = 1.0 - b[side1, 0]
    for k in (vid[0, 0], vid[N, 0], vid[0, N]):
        b[k] = ij[k] / N
    sides = [
        [vid[k, 0] for k in range(N + 1)],
        [vid[N - k, k] for k in range(N + 1)],
        [vid[0, N - k] for k in range(N + 1)],
    ]
    bary = np.column_stack([1.0 - b.sum(axis=1), b])
    return bary, np.array(faces, np.int64), sides
