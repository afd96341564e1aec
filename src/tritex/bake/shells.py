"""UV shells (charts) of a layout, and which of them are mirrored."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Shells:
    """The charts of a UV layout.

    Attributes
    ----------
    label : (m,) int64
        Shell of each triangle, ``0..count-1``: triangles joined by an edge whose two ends
        have the same positions and the same UVs on both sides.
    count : int
    mirrored : (count,) bool
        Shells whose UV area, signed by the triangles' winding, is negative: they show the
        texture mirrored.
    """

    label: np.ndarray
    count: int
    mirrored: np.ndarray


def uv_shells(positions: np.ndarray, triangles: np.ndarray, uv: np.ndarray) -> Shells:
    """The UV shells of a mesh with per-vertex UVs.

    Parameters
    ----------
    positions : (n, 3) float64
    triangles : (m, 3) int64
    uv : (n, 2) float64
        glTF convention (v down).

    Returns
    -------
    Shells
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    from ..mesh.topology import unique_rows

    m = len(triangles)
    # Corners that share position and UV are one chart vertex, whatever the index says.
    key = np.hstack([_quantized(positions), _quantized(uv)])[triangles.ravel()]
    _, _, corner = unique_rows(key)
    corner = np.asarray(corner, np.int64).reshape(m, 3)
    a = np.concatenate([corner[:, k] for k in range(3)])
    b = np.concatenate([corner[:, (k + 1) % 3] for k in range(3)])
    face = np.tile(np.arange(m), 3)
    edge = np.minimum(a, b) * (int(corner.max()) + 1) + np.maximum(a, b)
    order = np.argsort(edge, kind="stable")
    same = edge[order][1:] == edge[order][:-1]
    f0, f1 = face[order][:-1][same], face[order][1:][same]
    graph = coo_matrix((np.ones(len(f0)), (f0, f1)), shape=(m, m))
    count, label = connected_components(graph, directed=False)
    t = uv[triangles]
    # v runs down in glTF: flip it so that counter-clockwise means positive area.
    signed = (t[:, 1, 0] - t[:, 0, 0]) * (t[:, 0, 1] - t[:, 2, 1]) - \
        (t[:, 0, 1] - t[:, 1, 1]) * (t[:, 2, 0] - t[:, 0, 0])
    area = np.bincount(label, signed, minlength=count)
    return Shells(label.astype(np.int64), int(count), area < 0)


def _quantized(x: np.ndarray) -> np.ndarray:
    """``x`` (n, d) as integers at a billionth of its extent."""
    scale = max(float(np.ptp(x, axis=0).max()) if len(x) else 0.0, 1e-300)
    return np.round((x - x.min(axis=0)) / (1e-9 * scale)).astype(np.int64)
