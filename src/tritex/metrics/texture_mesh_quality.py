"""The ``texture_mesh`` report block: angles, edge spread, count and topology against the input."""

from __future__ import annotations

import numpy as np


def triangle_angles_deg(x: np.ndarray) -> np.ndarray:
    """(t, 3) float64 interior angles in degrees of triangles ``x`` (t, 3, 3), at each corner."""
    e = [x[:, (k + 2) % 3] - x[:, (k + 1) % 3] for k in range(3)]  # side opposite corner k
    out = np.zeros((len(x), 3))
    for k in range(3):
        u, v = -e[(k + 2) % 3], e[(k + 1) % 3]
        cos = np.einsum("ij,ij->i", u, v) / np.maximum(
            np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1), 1e-300
        )
        out[:, k] = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
    return out


def triangle_normals(x: np.ndarray) -> np.ndarray:
    """(t, 3) float64 unit normals of triangles ``x`` (t, 3, 3) (zero for degenerate ones)."""
    n = np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0])
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def facing(x: np.ndarray, triangles: np.ndarray, up: np.ndarray) -> np.ndarray:
    """(t,) float64 cosine between each triangle's normal and the sum of the surface normals
    ``up`` (k, 3) at its vertices ``x`` (k, 3): negative for a triangle facing against the
    surface under it, near -1 for one folded flat over it.

    Parameters
    ----------
    x : (k, 3) float64
    triangles : (t, 3) int64
    up : (k, 3) float64
    """
    ref = up[triangles].sum(axis=1)
    ref /= np.maximum(np.linalg.norm(ref, axis=1, keepdims=True), 1e-300)
    return np.einsum("ij,ij->i", triangle_normals(x[triangles]), ref)


def texture_mesh_quality(tm) -> dict:
    """Measure a :class:`~tritex.surface.TextureMesh` (shared/DESIGN.md, sections 4 and 5).

    Returns
    -------
    dict
        ``vertices``, ``triangles``, ``target_edge_length``, ``edge_length_cv``,
        ``min_angle_deg_p1``, ``frac_angle_below_30`` (fraction of triangles with an angle
        under 30 degrees) and the extra fields ``min_angle_deg``, ``edge_mean_over_L``,
        ``count_ratio`` (triangles against ``area / (sqrt(3)/4 L^2)``),
        ``boundary_edge_min_over_L``, ``euler`` and ``boundary_loops`` (input and texture
        mesh), ``sideways_triangles`` (facing the surface under their corners at a right angle
        or more: laid across a limb thinner than L), ``refined_components``.
    """
    x = tm.positions[tm.triangles]
    angles = triangle_angles_deg(x)
    min_angle = angles.min(axis=1)
    e = tm.positions[tm.edges]
    lengths = np.linalg.norm(e[:, 1] - e[:, 0], axis=1)
    as_mesh = tm.as_mesh()
    loops = as_mesh.boundary_loops
    boundary_lengths = [
        np.linalg.norm(tm.positions[np.roll(lp, -1)] - tm.positions[lp], axis=1) for lp in loops
    ]
    L = tm.edge_length
    up = tm.mesh.face_normals[tm.host_face]
    target = tm.mesh.area / (np.sqrt(3) / 4 * L * L)
    return {
        "vertices": int(len(tm.host_face)),
        "triangles": int(len(tm.triangles)),
        "target_edge_length": float(L),
        "edge_length_cv": float(lengths.std() / lengths.mean()),
        "min_angle_deg_p1": float(np.percentile(min_angle, 1)),
        "frac_angle_below_30": float((min_angle < 30.0).mean()),
        "min_angle_deg": float(min_angle.min()),
        "edge_mean_over_L": float(lengths.mean() / L),
        "count_ratio": float(len(tm.triangles) / target),
        "boundary_edge_min_over_L": (
            float(np.concatenate(boundary_lengths).min() / L) if boundary_lengths else None
        ),
        "euler": {"input": int(tm.mesh.component_euler().sum()),
                  "texture_mesh": int(as_mesh.component_euler().sum())},
        "boundary_loops": {"input": len(tm.mesh.boundary_loops), "texture_mesh": len(loops)},
        "sideways_triangles": int((facing(tm.positions, tm.triangles, up) <= 0).sum()),
        "thin_parts_refined": bool(tm.thin_parts_refined or len(tm.refined_near)),
        "refined_components": [
            {"component": r.component, "edge_length": r.edge_length, "reason": r.reason}
            for r in tm.refinements
        ],
    }
