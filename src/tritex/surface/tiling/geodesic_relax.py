"""Relax texture vertices so that each triangle's geodesic sides come out near equal.

A patch's conformal distortion is, closely, that of the flat triangle with the patch's three
*geodesic* side lengths mapped onto the tile (see :mod:`~tritex.surface.uv.harmonic`: the
interior map cannot lower it). The remesher makes chords near equal, but a geodesic runs longer
than its chord where the surface bends between its ends, and those triangles hold the tail of
the distortion. Each round therefore moves the interior vertices of the triangles whose geodesic
shape is distorted past ``GEODESIC_RELAX_DISTORTION``, by ``GEODESIC_RELAX_STEP`` times a step in
the tangent plane, then onto the surface at the closest point. Two steps, from the log-map vector
of each edge at each end (the path's length along its first direction, in the tangent plane):

- ``"star"``: where the MIPS energy of the vertex's star is least (``conformal_relax``'s Newton
  solve), the star laid out from the log map but each triangle with its three *geodesic* sides;
- ``"centroid"``: the geodesic centroid of the neighbours (the mean of the log-map vectors).

(``conformal_relax`` evens out the chords before tiling; this evens out the geodesics after.)
The star step is tried first: it goes further than centroid rounds (docs/decisions.md,
geodesic relaxation).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numba import njit

from ...mesh.closest import closest_surface_points
from ...mesh.surface_point import surface_positions
from ...mesh.topology import grouped
from ...metrics.distortion import weighted_percentile
from ..cut.geodesics import GeodesicPaths
from ..cut.patch_shapes import triangle_shape_distortion
from ..texture_mesh.conformal_relax import star_newton, tangent_frames
from ..texture_mesh.options import RelaxOptions
from ..texture_mesh.triangulation import TextureMesh, apart_from_vertices
from .options import SurfaceOptions


def shape_distortion_p95(tm: TextureMesh, paths: GeodesicPaths) -> float:
    """Area-weighted p95 of :func:`triangle_shape_distortion` over the texture triangles,
    from their geodesic side lengths."""

    d, area = triangle_shape_distortion(paths.length[tm.triangle_edges])
    finite = np.isfinite(d)
    return float(weighted_percentile(d[finite], area[finite], 95.0))


RELAX_MOVES = ("star", "centroid")


def relaxed_texture_mesh(tm: TextureMesh, paths: GeodesicPaths,
                         move: str = "star",
                         options: SurfaceOptions = SurfaceOptions()) -> TextureMesh | None:
    """``tm`` with the interior vertices of its distorted triangles moved, or None if no
    triangle is distorted.

    Parameters
    ----------
    tm : TextureMesh
    paths : GeodesicPaths
        Its geodesic edges.
    move : str
        One of :data:`RELAX_MOVES`: towards the least MIPS energy of the vertex's geodesic star,
        or towards the geodesic centroid of its neighbours.
    options : SurfaceOptions
        Its ``tiling.relax`` and the Newton steps of ``texture_mesh.relax``.

    Returns
    -------
    TextureMesh or None
        Same vertices (moved ones on new surface points) and triangles.
    """
    d, _ = triangle_shape_distortion(paths.length[tm.triangle_edges])
    move_it = np.zeros(len(tm.host_face), bool)
    o = options.tiling.relax
    move_it[tm.triangles[d > o.distortion].ravel()] = True
    move_it &= ~tm.on_boundary
    if not move_it.any():
        return None
    logs = edge_log_vectors(tm, paths)
    if move == "star":
        step, ok = _star_steps(tm, paths, logs, move_it, options.texture_mesh.relax)
    else:
        step, ok = _centroid_steps(tm, logs)
    move_it &= ok
    target = tm.positions[move_it] + o.step * step[move_it]
    faces, bary, _ = closest_surface_points(tm.mesh, target)
    # A step onto (nearly) another vertex would leave an edge without a path (two vertices
    # projected onto one rim point).
    movers = np.flatnonzero(move_it)
    apart = apart_from_vertices(tm, surface_positions(tm.mesh, faces, bary), movers)
    if not apart.any():
        return None
    return _with_points(tm, movers[apart], faces[apart], bary[apart])


def edge_log_vectors(tm: TextureMesh, paths: GeodesicPaths) -> np.ndarray:
    """The log map of each texture edge at each of its ends.

    Parameters
    ----------
    tm : TextureMesh
    paths : GeodesicPaths

    Returns
    -------
    (e, 2, 3) float64
        Row ``[i, j]``: the direction in which edge ``i``'s path leaves ``edges[i, j]``,
        projected into the tangent plane of that vertex's input face, times the path's length;
        NaN for edges on the input's boundary and paths that leave along the normal.
    """
    mesh = tm.mesh
    pos = np.concatenate([mesh.vertices, paths.nodes.positions(mesh)])
    logs = np.full((len(tm.edges), 2, 3), np.nan)
    inner = np.flatnonzero(~paths.on_boundary)
    first, last = paths.ptr[inner], paths.ptr[inner + 1] - 1
    for end, (a, b) in enumerate(((first, first + 1), (last, last - 1))):
        step = pos[paths.node[b]] - pos[paths.node[a]]
        normal = mesh.face_normals[tm.host_face[tm.edges[inner, end]]]
        step -= np.einsum("ij,ij->i", step, normal)[:, None] * normal
        norm = np.linalg.norm(step, axis=1)
        ok = norm > 0
        logs[inner[ok], end] = step[ok] * (paths.length[inner[ok]] / norm[ok])[:, None]
    return logs


def _centroid_steps(tm, logs):
    """(k, 3) mean log vector of each vertex's edges, and (k,) bool where it has one."""
    total = np.zeros((len(tm.host_face), 3))
    count = np.zeros(len(tm.host_face), np.int64)
    for end in range(2):
        ok = np.isfinite(logs[:, end, 0])
        np.add.at(total, tm.edges[ok, end], logs[ok, end])
        count += np.bincount(tm.edges[ok, end], minlength=len(tm.host_face))
    return total / np.maximum(count, 1)[:, None], count > 0


def _star_steps(tm, paths, logs, move, relax: RelaxOptions):
    """(k, 3) step of each ``move`` vertex to the least MIPS energy of its geodesic star (Newton
    steps as ``relax`` sets them), and (k,) bool where it has one (every log vector of the star
    known)."""
    tri, te, edges = tm.triangles, tm.triangle_edges, tm.edges
    e1, e2 = tangent_frames(tm.mesh.face_normals[tm.host_face])
    q = np.zeros((len(tri), 3, 4))
    for c in range(3):  # corner c sees corner c + 1 along side c, corner c + 2 along side c + 2
        v, ea, eb = tri[:, c], te[:, c], te[:, (c + 2) % 3]
        plane = []
        for e in (ea, eb):
            log = logs[e, (edges[e, 0] != v).astype(np.int64)]
            plane.append(np.stack([np.einsum("ij,ij->i", log, e1[v]),
                                   np.einsum("ij,ij->i", log, e2[v])], axis=1))
        lengths = paths.length[np.stack([ea, eb, te[:, (c + 1) % 3]], axis=1)]
        q[:, c] = geodesic_star_triangles(plane[0], plane[1], lengths)
    start, star = grouped(tri.ravel(), len(tm.host_face))
    step2, ok = _star_kernel(q.reshape(-1, 4), start, star, move, relax.area_floor,
                             relax.newton_steps, relax.backtracks)
    return step2[:, :1] * e1 + step2[:, 1:] * e2, ok


def geodesic_star_triangles(a: np.ndarray, b: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """Star triangles with their geodesic side lengths, laid where the log map puts them.

    The triangle with the three side lengths keeps its angle at the centre, centred on the
    bisector of the log-map directions ``a`` and ``b``.

    Parameters
    ----------
    a, b : (t, 2) float64
        Log-map vectors from the centre to the triangle's next and previous corners (CCW).
    lengths : (t, 3) float64
        Geodesic lengths from the centre to those corners, and between them.

    Returns
    -------
    (t, 4) float64
        The two corners, ``(ax, ay, bx, by)``, relative to the centre.
    """
    la, lb, lab = lengths.T
    with np.errstate(divide="ignore", invalid="ignore"):
        angle = np.arccos(np.clip((la * la + lb * lb - lab * lab) / (2.0 * la * lb), -1.0, 1.0))
    turn = np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], (a * b).sum(axis=1))
    mid = np.arctan2(a[:, 1], a[:, 0]) + 0.5 * turn
    lo, hi = mid - 0.5 * angle, mid + 0.5 * angle
    return np.stack([la * np.cos(lo), la * np.sin(lo), lb * np.cos(hi), lb * np.sin(hi)], axis=1)


@njit(cache=True)
def _star_kernel(q, start, star, move, floor_frac, newton_steps, backtracks):
    """Least-energy centre of each ``move`` vertex's star: ``(k, 2)`` steps and ``(k,)`` bool
    where found. The star of vertex ``v`` is ``q[star[start[v]:start[v + 1]]]`` (rows of
    ``(ax, ay, bx, by)``, NaN where a log vector is unknown); Newton as in ``conformal_relax``,
    keeping each twice-area above ``floor_frac`` of its start."""
    k = len(move)
    step, ok = np.zeros((k, 2)), np.zeros(k, np.bool_)
    most = 0
    for v in range(k):
        most = max(most, start[v + 1] - start[v])
    qs, floor = np.zeros((most, 4)), np.zeros(most)
    for v in range(k):
        m = start[v + 1] - start[v]
        if not move[v] or m == 0:
            continue
        for i in range(m):
            qs[i] = q[star[start[v] + i]]
            floor[i] = floor_frac * (qs[i, 0] * qs[i, 3] - qs[i, 1] * qs[i, 2])
        if not np.isfinite(qs[:m]).all():
            continue
        step[v, 0], step[v, 1] = star_newton(qs[:m], floor[:m], newton_steps, backtracks)
        ok[v] = True
    return step, ok


def with_vertices_of(tm: TextureMesh, source: TextureMesh, vertices: np.ndarray) -> TextureMesh:
    """``tm`` with ``vertices`` put back where ``source`` has them."""
    return _with_points(tm, vertices, source.host_face[vertices], source.bary[vertices])


def _with_points(tm: TextureMesh, vertices, faces, bary) -> TextureMesh:
    """``tm`` with ``vertices`` (an index or mask) on the surface points ``faces, bary``."""
    new_faces, new_bary = tm.host_face.copy(), tm.bary.copy()
    new_faces[vertices], new_bary[vertices] = faces, bary
    return replace(tm, host_face=new_faces, bary=new_bary)
