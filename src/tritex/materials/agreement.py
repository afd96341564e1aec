"""How well the rendered materials follow the painted ones (issue 8's agreement figure)."""

from __future__ import annotations

import numpy as np


def shown_material(tiling, tileset, assignment) -> np.ndarray:
    """(f,) int64 material each output face shows: that of the tile corner nearest to the
    face's centre in tile space (transition tiles blend from corner to corner)."""
    fp = tiling.face_patch
    centre = tiling.uv.mean(axis=1)  # (f, 2) in the patch's tile space
    corners = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(3) / 2]])
    nearest_patch_corner = np.argmin(
        np.linalg.norm(centre[:, None, :] - corners[None], axis=2), axis=1)
    tile_corner = (nearest_patch_corner + assignment.rotation[fp]) % 3
    return tileset.corner_materials[assignment.tile[fp], tile_corner]


def material_agreement(tiling, tileset, assignment, probabilities, min_width: float) -> dict:
    """Area fraction where the shown material is the painted (argmax) one, away from edges.

    Parameters
    ----------
    tiling : Tiling
    tileset : TileSet
    assignment : Assignment
    probabilities : (n, m) float
        Painted probabilities per input vertex.
    min_width : float
        Only faces at least ``min_width / 2`` from the border of their painted region count
        (the issue asks for regions at least 3 texture edges wide: ``3 L``).

    Returns
    -------
    dict
        ``agreement`` (area fraction) and ``area_evaluated`` (fraction of the area counted).
    """
    from scipy.spatial import cKDTree

    from ..mesh.closest import closest_surface_points

    mesh = tiling.texture_mesh.mesh
    x = tiling.vertices[tiling.faces]
    centre = x.mean(axis=1)
    area = 0.5 * np.linalg.norm(np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), axis=1)
    f, b, _ = closest_surface_points(mesh, centre)
    painted = np.argmax(np.einsum("kj,kjm->km", b, probabilities[mesh.faces[f]]), axis=1)
    # Border of the painted regions: input vertices whose argmax differs from a neighbour's.
    label = np.argmax(probabilities, axis=1)
    e = mesh.edges
    border = np.unique(e[label[e[:, 0]] != label[e[:, 1]]].ravel())
    if len(border):
        d, _ = cKDTree(mesh.vertices[border]).query(centre)
        inside = d >= 0.5 * min_width
    else:
        inside = np.ones(len(centre), bool)
    shown = shown_material(tiling, tileset, assignment)
    counted = area[inside].sum()
    agree = area[inside & (shown == painted)].sum()
    return {"agreement": float(agree / counted) if counted > 0 else 1.0,
            "area_evaluated": float(counted / area.sum())}
