"""UV distortion of a tiling (shared/DESIGN.md section 5, "Distortion").

Per output face: the singular values s1 >= s2 of the affine map from the face (in 3D) to its
UV triangle scaled so that a tile edge has length ``L``. Conformal distortion ``s1 / s2``
(1 is ideal), area ratio ``s1 * s2``, and flipped faces (UV triangle clockwise). Percentiles
are weighted by face area.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._numba import njit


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
    conformal, area_ratio, flipped, area = njit(_distortion_kernel)(
        np.ascontiguousarray(vertices, np.float64), np.ascontiguousarray(faces, np.int64),
        np.ascontiguousarray(uv, np.float64), float(edge_length))
    return FaceDistortion(conformal=conformal, area_ratio=area_ratio, flipped=flipped, area=area)


def _distortion_kernel(vertices, faces, uv, edge_length):
    """Face by face (numba: numpy's temporaries dominate at a million faces)."""
    n = len(faces)
    conformal = np.zeros(n)
    area_ratio = np.zeros(n)
    flipped = np.zeros(n, np.bool_)
    area = np.zeros(n)
    for f in range(n):
        a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
        e1 = vertices[b] - vertices[a]
        e2 = vertices[c] - vertices[a]
        l1 = np.sqrt(e1[0] ** 2 + e1[1] ** 2 + e1[2] ** 2)
        nx = e1[1] * e2[2] - e1[2] * e2[1]
        ny = e1[2] * e2[0] - e1[0] * e2[2]
        nz = e1[0] * e2[1] - e1[1] * e2[0]
        area2 = np.sqrt(nx * nx + ny * ny + nz * nz)
        area[f] = area2 / 2.0
        if area2 == 0.0:  # no plane to map from (it weighs nothing)
            conformal[f], area_ratio[f], flipped[f] = np.inf, np.nan, False
            continue
        # The face in its own plane: corner 0 at the origin, side 0 along x.
        x2 = (e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]) / l1
        y2 = area2 / l1
        d1u = (uv[f, 1, 0] - uv[f, 0, 0]) * edge_length
        d1v = (uv[f, 1, 1] - uv[f, 0, 1]) * edge_length
        d2u = (uv[f, 2, 0] - uv[f, 0, 0]) * edge_length
        d2v = (uv[f, 2, 1] - uv[f, 0, 1]) * edge_length
        # J maps (l1, 0) -> d1 and (x2, y2) -> d2.
        j11 = d1u / l1
        j21 = d1v / l1
        j12 = (d2u - j11 * x2) / y2
        j22 = (d2v - j21 * x2) / y2
        det = j11 * j22 - j12 * j21
        frob = j11 * j11 + j12 * j12 + j21 * j21 + j22 * j22
        root = np.sqrt(max(frob * frob - 4.0 * det * det, 0.0))
        s1 = np.sqrt((frob + root) / 2.0)
        s2 = np.sqrt(max((frob - root) / 2.0, 0.0))
        conformal[f] = s1 / s2 if s2 > 0 else np.inf
        area_ratio[f] = np.sign(det) * s1 * s2
        flipped[f] = det <= 0.0
    return conformal, area_ratio, flipped, area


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
        **scale_figures(d),
        "flipped_faces": int(d.flipped.sum()),
    }


def scale_figures(d: FaceDistortion) -> dict:
    """How uniform the texture's scale is (shared/DESIGN.md section 5, ``check_scale.py``): per
    face the linear scale ``sqrt(s1 * s2)`` over its area-weighted median, ``off`` =
    ``max(r, 1 / r)``; the area fractions with ``off`` over 1.5 and 2, and the p99 of ``off``.
    Every tile has the same size in the atlas, so this is the checker's figure on the .glb."""
    ok = d.area > 0
    s = np.sqrt(np.abs(d.area_ratio[ok]))
    w = d.area[ok]
    if not len(w):
        return {"scale_off_1_5x": 0.0, "scale_off_2x": 0.0, "scale_p99": 1.0}
    r = s / max(weighted_percentile(s, w, 50), 1e-300)
    off = np.maximum(r, 1.0 / np.maximum(r, 1e-12))
    return {
        "scale_off_1_5x": float(w[off > 1.5].sum() / w.sum()),
        "scale_off_2x": float(w[off > 2.0].sum() / w.sum()),
        "scale_p99": weighted_percentile(off, w, 99),
    }
