"""The textured output as renderable arrays: one vertex per (output vertex, patch)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..mesh.mesh import vertex_normals
from ..mesh.topology import unique_pairs


@dataclass(frozen=True, eq=False)
class TexturedMesh:
    """Vertex arrays ready for glTF / OBJ / rendering.

    Attributes
    ----------
    positions : (n, 3) float64
    normals : (n, 3) float64
        Area-weighted vertex normals of the cut surface (the same on both sides of a seam, so
        shading is smooth across patches).
    uv : (n, 2) float64
        Atlas UV in [0, 1], v down from the top of the image.
    patch_id : (n,) int64
        Patch (texture triangle) of each vertex.
    triangles : (m, 3) int64
        Counter-clockwise triangles.
    atlas : (h, w, 3) uint8
        The texture.
    """

    positions: np.ndarray
    normals: np.ndarray
    uv: np.ndarray
    patch_id: np.ndarray
    triangles: np.ndarray
    atlas: np.ndarray


def textured_mesh(vertices, faces, face_patch, corner_uv, atlas) -> TexturedMesh:
    """Split shared vertices where patches meet, so each vertex carries one UV.

    Parameters
    ----------
    vertices : (v, 3) float64
        Output vertices (shared between patches).
    faces : (f, 3) int64
    face_patch : (f,) int64
    corner_uv : (f, 3, 2) float64
        Atlas UV of each face corner; the same for every corner of one vertex in one patch.
    atlas : (h, w, 3) uint8

    Returns
    -------
    TexturedMesh
    """
    uniq, first, inverse = unique_pairs(faces.ravel(), np.repeat(face_patch, 3))
    tris = inverse.reshape(-1, 3).astype(np.int64)
    n_vert = vertex_normals(vertices, faces)
    return TexturedMesh(
        positions=vertices[uniq[:, 0]],
        normals=n_vert[uniq[:, 0]],
        uv=corner_uv.reshape(-1, 2)[first],
        patch_id=uniq[:, 1],
        triangles=tris,
        atlas=atlas,
    )


def png_bytes(image: np.ndarray) -> bytes:
    """PNG encoding of an (h, w, 3) uint8 image, deterministic (fixed compression level)."""
    import io

    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image)).save(buf, format="PNG", compress_level=6)
    return buf.getvalue()
