"""The cut surface with the patch of every face: what the per-patch UV maps take."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class PatchMesh:
    """The input split along the geodesic edges, each face in one patch.

    Attributes
    ----------
    vertices : (v, 3) float64
        Output vertices.
    faces : (f, 3) int64
        Output faces, counter-clockwise.
    face_patch : (f,) int64
        Patch (texture triangle) of each face.
    """

    vertices: np.ndarray
    faces: np.ndarray
    face_patch: np.ndarray
