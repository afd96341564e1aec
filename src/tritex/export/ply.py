"""Binary PLY with double-precision positions (trimesh writes float32, which moves texture
vertices off the input surface by ~1e-8 of the diagonal)."""

from __future__ import annotations

import numpy as np


def ply_bytes(vertices: np.ndarray, faces: np.ndarray) -> bytes:
    """A binary little-endian PLY file of a triangle mesh.

    Parameters
    ----------
    vertices : (n, 3) float
        Written as ``double`` x, y, z.
    faces : (m, 3) int
        Written as ``uchar`` count + ``int`` indices.

    Returns
    -------
    bytes
        The whole file.
    """
    v = np.ascontiguousarray(vertices, dtype="<f8")
    f = np.asarray(faces)
    header = (
        "ply\nformat binary_little_endian 1.0\ncomment tritex\n"
        f"element vertex {len(v)}\nproperty double x\nproperty double y\nproperty double z\n"
        f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    packed = np.zeros(len(f), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    packed["n"] = 3
    packed["i"] = f
    return header.encode("ascii") + v.tobytes() + packed.tobytes()
