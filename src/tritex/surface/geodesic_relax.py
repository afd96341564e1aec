"""Relax texture vertices so that each triangle's geodesic sides come out near equal.

A patch's conformal distortion is, to within 0.06 in p95 on every shared mesh, that of the flat
triangle with the patch's three *geodesic* side lengths mapped onto the tile (see
``uv_harmonic``: the interior map cannot lower it). The remesher makes chords near equal, but a
geodesic runs longer than its chord where the surface bends between its ends (bunny at scale
0.03: 5% of the edges over 11% longer, 1% over 43%), and those triangles hold the tail of the
distortion. Each round therefore moves the interior vertices of the triangles whose geodesic
shape is distorted past ``GEODESIC_RELAX_DISTORTION`` towards the geodesic centroid of their
neighbours: by ``GEODESIC_RELAX_STEP`` times the mean over its edges of the log-map vector (the
path's length along its first direction, in the tangent plane), then onto the surface at the
closest point. (``conformal_relax`` evens out the chords before tiling; this evens out the
geodesics after.)

Measured (harmonic p95, scale 0.03): bunny 1.71 -> 1.51 and fandisk 1.54 -> 1.45 after 3 to
5 rounds; flipping edges by geodesic lengths instead would have improved 9 of the bunny's 1199
candidate edges.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .. import tolerances as tol
from ..mesh.closest import closest_surface_points
from .geodesics import GeodesicPaths
from .texture_mesh import TextureMesh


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


def shape_distortion_p95(tm: TextureMesh, paths: GeodesicPaths) -> float:
    """Area-weighted p95 of :func:`triangle_shape_distortion` over the texture triangles,
    from their geodesic side lengths."""
    from ..metrics.distortion import weighted_percentile

    d, area = triangle_shape_distortion(paths.length[tm.triangle_edges])
    finite = np.isfinite(d)
    return float(weighted_percentile(d[finite], area[finite], 95.0))


def relaxed_texture_mesh(tm: TextureMesh, paths: GeodesicPaths) -> TextureMesh | None:
    """``tm`` with the interior vertices of its distorted triangles moved towards the
    geodesic centroid of their neighbours, or None if no triangle is distorted.

    Parameters
    ----------
    tm : TextureMesh
    paths : GeodesicPaths
        Its geodesic edges.

    Returns
    -------
    TextureMesh or None
        Same vertices (moved ones on new surface points) and triangles.
    """
    d, _ = triangle_shape_distortion(paths.length[tm.triangle_edges])
    move = np.zeros(len(tm.faces), bool)
    move[tm.triangles[d > tol.GEODESIC_RELAX_DISTORTION].ravel()] = True
    move &= ~tm.on_boundary
    if not move.any():
        return None
    mesh = tm.mesh
    pos = np.concatenate([mesh.vertices, paths.nodes.positions(mesh)])
    inner = np.flatnonzero(~paths.on_boundary)
    first, last = paths.ptr[inner], paths.ptr[inner + 1] - 1
    # Each edge's path leaves its first end along node 1 and its second along node -2.
    ends = np.r_[tm.edges[inner, 0], tm.edges[inner, 1]]
    step = np.r_[pos[paths.node[first + 1]] - pos[paths.node[first]],
                 pos[paths.node[last - 1]] - pos[paths.node[last]]]
    normal = mesh.face_normals[tm.faces[ends]]
    step -= np.einsum("ij,ij->i", step, normal)[:, None] * normal
    norm = np.linalg.norm(step, axis=1)
    ok = norm > 0
    log = step[ok] * (np.r_[paths.length[inner], paths.length[inner]][ok] / norm[ok])[:, None]
    total = np.zeros((len(tm.faces), 3))
    np.add.at(total, ends[ok], log)
    count = np.bincount(ends[ok], minlength=len(tm.faces))
    move &= count > 0
    target = tm.positions[move] + tol.GEODESIC_RELAX_STEP * total[move] / count[move, None]
    faces, bary, _ = closest_surface_points(mesh, target)
    return _with_points(tm, move, faces, bary)


def with_vertices_of(tm: TextureMesh, source: TextureMesh, vertices: np.ndarray) -> TextureMesh:
    """``tm`` with ``vertices`` put back where ``source`` has them."""
    return _with_points(tm, vertices, source.faces[vertices], source.bary[vertices])


def _with_points(tm: TextureMesh, vertices, faces, bary) -> TextureMesh:
    """``tm`` with ``vertices`` (an index or mask) on the surface points ``faces, bary``."""
    new_faces, new_bary = tm.faces.copy(), tm.bary.copy()
    new_faces[vertices], new_bary[vertices] = faces, bary
    return replace(tm, faces=new_faces, bary=new_bary)
