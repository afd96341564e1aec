"""Texture meshes for the surface-tiling tests.

``make_texture_mesh(name, scale)`` returns a :class:`TextureMesh` on a shared mesh. Until the
project's own ``texture_mesh`` lands it is a stand-in: gpytoolbox's isotropic remesh of the closed
input, each vertex located on the input by its exact closest point.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest
from tests.conftest import shared_mesh

from tritex.mesh.topology import boundary_loops
from tritex.surface import TextureMesh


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
        faces=np.asarray(face, np.int64),
        bary=bary,
        triangles=np.asarray(G, np.int64),
        edge_length=float(length),
        on_boundary=np.isin(np.arange(len(U)), np.concatenate([[], *boundary_loops(G)])),
    )


@cache
def make_texture_mesh(name: str, scale: float) -> TextureMesh:
    """A texture mesh on shared mesh ``name`` at ``scale`` (cached per session)."""
    return standin_texture_mesh(shared_mesh(name), scale)


@pytest.fixture(scope="session")
def texture_mesh_factory():
    """``factory(name, scale) -> TextureMesh`` on the shared meshes."""
    return make_texture_mesh
