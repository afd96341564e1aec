"""Each patch against the flat triangle with its three geodesic side lengths: the shape the
tile map cannot improve on, and the area the patch wraps."""

from __future__ import annotations

import numpy as np

from .patch_mesh import PatchMesh


def triangle_shape_distortion(lengths: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Conformal distortion of the map from flat triangles with the given side lengths onto
    the equilateral tile, and their areas.

    Parameters
    ----------
    lengths : (t, 3) float64
        Side ``j`` runs from corner ``j`` to corner ``j + 1``.

    Returns
    -------
    distortion : (t,) float64
        sigma1 / sigma2 of the affine map (1 for an equilateral triangle; inf if degenerate).
    area : (t,) float64
    """
    l0, l1, l2 = lengths.T
    x = (l0 * l0 + l2 * l2 - l1 * l1) / (2.0 * l0)  # corner 2 laid out over side 0
    y = np.sqrt(np.maximum(l2 * l2 - x * x, 0.0))
    # J = Q P^-1 with P = [[l0, x], [0, y]] (sides 0 and -2 as columns) and Q the tile's.
    h = np.sqrt(3.0) / 2.0
    with np.errstate(divide="ignore", invalid="ignore"):
        j00, j01 = 1.0 / l0, (0.5 - x / l0) / y
        j11 = h / y
        frob = j00 * j00 + j01 * j01 + j11 * j11
        det = np.abs(j00 * j11)
        ratio = (frob + np.sqrt(np.maximum(frob * frob - 4.0 * det * det, 0.0))) / (2.0 * det)
    return np.where(y > 0, ratio, np.inf), 0.5 * l0 * y


def patch_shapes(mesh: PatchMesh,
                 side_lengths: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each patch against the flat triangle with its geodesic sides.

    Parameters
    ----------
    mesh : PatchMesh
        The cut surface and each face's patch.
    side_lengths : (t, 3) float64
        Geodesic length of each patch side.

    Returns
    -------
    shape : (t,) float64
        :func:`triangle_shape_distortion` of the flat triangle.
    patch_area, flat_area : (t,) float64
        The patch's area on the surface and the flat triangle's.
    """
    shape, flat_area = triangle_shape_distortion(side_lengths)
    c = mesh.vertices[mesh.faces]
    area = 0.5 * np.linalg.norm(np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]), axis=1)
    return shape, np.bincount(mesh.face_patch, area, len(side_lengths)), flat_area
