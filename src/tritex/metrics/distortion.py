"""UV distortion of a tiling (shared/DESIGN.md section 5, "Distortion").

Per output face: the singular values s1 >= s2 of the affine map from the face (in 3D) to its
UV triangle scaled so that a tile edge has length ``L``. Conformal distortion ``s1 / s2``
(1 is ideal), area ratio ``s1 * s2``, and flipped faces (UV triangle clockwise). Percentiles
are weighted by face area.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class FaceDistortion:
    """Per-face distortion.

    Attributes
    ----------
    conformal : (f,) float64
        ``s1 / s2`` (inf for a UV triangle of zero area).
    area_ratio : (f,) float64
        ``s1 * s2``, negative for flipped faces.
    flipped : (f,) bool
        UV triangle clockwise or degenerate.
    area : (f,) float64
        Face area in 3D (the weights).
    """

    conformal: np.ndarray
    area_ratio: np.ndarray
    flipped: np.ndarray
    area: np.ndarray


def face_distortion(vertices: np.ndarray, faces: np.ndarray, uv: np.ndarray,
                    edge_length: float) -> FaceDistortion:
    """Distortion of every face of a UV-mapped mesh.

    Parameters
    ----------
    vertices : (v, 3) float64
    faces : (f, 3) int64
    uv : (f, 3, 2) float64
        Per-corner tile-space UV.
    edge_length : float
        ``L``: tile space is scaled by it, so an undistorted map has s1 = s2 = 1.

    Returns
    -------
    FaceDistortion
    """
    p = vertices[faces]
    e1 = p[:, 1] - p[:, 0]
    e2 = p[:, 2] - p[:, 0]
    l1 = np.linalg.norm(e1, axis=1)
    normal = np.cross(e1, e2)
    area2 = np.linalg.norm(normal, axis=1)
    # The face in its own plane: corner 0 at the origin, side 0 along x.
    x2 = np.einsum("ij,ij->i", e1, e2) / l1
    y2 = area2 / l1
    q = uv * edge_length
    d1 = q[:, 1] - q[:, 0]
    d2 = q[:, 2] - q[:, 0]
    # J maps (l1, 0) -> d1 and (x2, y2) -> d2.
    j11 = d1[:, 0] / l1
    j21 = d1[:, 1] / l1
    j12 = (d2[:, 0] - j11 * x2) / y2
    j22 = (d2[:, 1] - j21 * x2) / y2
    det = j11 * j22 - j12 * j21
    frob = j11**2 + j12**2 + j21**2 + j22**2
    root = np.sqrt(np.maximum(frob**2 - 4 * det**2, 0.0))
    s1 = np.sqrt((frob + root) / 2)
    s2 = np.sqrt(np.maximum((frob - root) / 2, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        conformal = np.where(s2 > 0, s1 / s2, np.inf)
    return FaceDistortion(
        conformal=conformal, area_ratio=np.sign(det) * s1 * s2, flipped=det <= 0,
        area=area2 / 2,
    )


def weighted_percentile(values: np.ndarray, weights: np.ndarray, q: float) -> float:
    """Weighted percentile ``q`` (0-100) of ``values``: the smallest value whose cumulative
    weight reaches ``q`` percent of the total."""
    order = np.argsort(values)
    cum = np.cumsum(weights[order])
    if len(cum) == 0 or cum[-1] <= 0:
        return float("nan")
    k = int(np.searchsorted(cum, q / 100.0 * cum[-1]))
    return float(values[order][min(k, len(order) - 1)])


def distortion_summary(d: FaceDistortion) -> dict:
    """The report's ``distortion`` block (shared/DESIGN.md section 4), area-weighted."""
    return {
        "conformal_p50": weighted_percentile(d.conformal, d.area, 50),
        "conformal_p95": weighted_percentile(d.conformal, d.area, 95),
        "area_ratio_p95": weighted_percentile(np.abs(d.area_ratio), d.area, 95),
        "flipped_faces": int(d.flipped.sum()),
    }
