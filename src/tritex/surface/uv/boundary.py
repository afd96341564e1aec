"""Patch boundaries in tile space: each side mapped onto its tile edge by normalised arc length
(shared/DESIGN.md section 1, step 5, and section 2 "Tile space").

Each texture edge's arc-length parameterisation is computed once; the patch on one side reads
it as ``s`` and the patch on the other as ``1 - s``, so the two agree bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...mesh.topology import csr_row_ids, csr_rows

#: (3, 2) float64 tile corners c0, c1, c2 (shared/DESIGN.md section 2).
TILE_CORNERS = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(3.0) / 2.0]])


@dataclass(frozen=True, eq=False)
class SideParameters:
    """Arc-length parameter of every path node along its texture edge.

    Attributes
    ----------
    ptr : (e+1,) int64
        Side ``i`` is ``node[ptr[i]:ptr[i+1]]``.
    node : (p,) int64
        Output vertex of each point, from ``edges[i, 0]`` to ``edges[i, 1]``.
    s : (p,) float64
        Normalised arc length from the side's first end: exactly 0 and 1 at its ends.
    """

    ptr: np.ndarray
    node: np.ndarray
    s: np.ndarray


def side_parameters(vertices: np.ndarray, ptr: np.ndarray, node: np.ndarray) -> SideParameters:
    """Normalised arc length of each path.

    Parameters
    ----------
    vertices : (v, 3) float64
        Output vertices.
    ptr : (e+1,) int64
        Path offsets.
    node : (p,) int64
        Path nodes.
    """
    seg = np.linalg.norm(vertices[node[1:]] - vertices[node[:-1]], axis=1)
    return SideParameters(ptr=ptr, node=node, s=unit_parameters(np.r_[0.0, np.cumsum(seg)], ptr))


def unit_parameters(cum: np.ndarray, ptr: np.ndarray) -> np.ndarray:
    """(p,) float64 ``cum`` rescaled along each path to run from exactly 0 at its first point
    to exactly 1 at its last.

    Parameters
    ----------
    cum : (p,) float64
        Non-decreasing along each path (a running sum over all paths: only differences within
        a path count).
    ptr : (e + 1,) int64
        Path offsets.
    """
    path = csr_row_ids(ptr)
    from_start = cum - cum[ptr[:-1]][path]
    s = from_start / (cum[ptr[1:] - 1] - cum[ptr[:-1]])[path]
    s[ptr[:-1]] = 0.0
    s[ptr[1:] - 1] = 1.0
    return s


@dataclass(frozen=True)
class BoundaryUV:
    """Tile-space positions of the patch boundary vertices.

    Attributes
    ----------
    key : (b,) int64
        Sorted ``patch * n_vertices + vertex`` of each patch boundary vertex.
    uv : (b, 2) float64
        Its tile-space position.
    """

    key: np.ndarray
    uv: np.ndarray


def boundary_uv(sides: SideParameters, triangles, triangle_edges, edges,
                n_vertices: int) -> BoundaryUV:
    """Tile-space position of every boundary vertex of every patch.

    Parameters
    ----------
    sides : SideParameters
    triangles : (t, 3) int64
        Texture triangles (patch ``p`` is triangle ``p``).
    triangle_edges : (t, 3) int64
        Texture edge of each side.
    edges : (e, 2) int64
        Texture edges.
    n_vertices : int
        Number of output vertices.

    Returns
    -------
    BoundaryUV
    """
    pts = side_points(sides, triangles, triangle_edges, edges, n_vertices)
    key, first = np.unique(pts.key, return_index=True)
    return BoundaryUV(key, side_point_uv(sides, pts)[first])


def side_point_uv(sides: SideParameters, pts: SidePoints) -> np.ndarray:
    """(q, 2) float64 tile-space position of each of ``pts`` (:func:`side_points`) at its
    parameter in ``sides``: both patches of a shared side read one ``s``, bit for bit."""
    s = sides.s[pts.index]
    p = np.where(pts.forward, s, 1.0 - s)
    c0, c1 = TILE_CORNERS[pts.tile_edge], TILE_CORNERS[(pts.tile_edge + 1) % 3]
    uv = c0 + p[:, None] * (c1 - c0)
    # The corners exactly (the ends of every side).
    uv[p == 0.0] = c0[p == 0.0]
    uv[p == 1.0] = c1[p == 1.0]
    return uv


@dataclass(frozen=True, eq=False)
class SidePoints:
    """Every point of every patch side, as each patch sees it (a shared side's points twice).

    Attributes
    ----------
    key : (q,) int64
        ``patch * n_vertices + vertex``.
    index : (q,) int64
        Its index into ``SideParameters.node`` and ``.s``.
    tile_edge : (q,) int64
        The patch side (tile edge) it lies on, 0-2.
    forward : (q,) bool
        Whether the patch runs the texture edge from ``edges[i, 0]`` to ``edges[i, 1]`` (it
        reads the parameter as ``s``, otherwise as ``1 - s``).
    """

    key: np.ndarray
    index: np.ndarray
    tile_edge: np.ndarray
    forward: np.ndarray


def side_points(sides: SideParameters, triangles, triangle_edges, edges,
                n_vertices: int) -> SidePoints:
    """The points of every patch side (arguments as :func:`boundary_uv`)."""
    e = triangle_edges.ravel()
    forward = triangles.ravel() == edges[e, 0]
    row = np.repeat(np.arange(len(e)), np.diff(sides.ptr)[e])
    idx = csr_rows(sides.ptr, e)
    return SidePoints(key=(row // 3) * n_vertices + sides.node[idx], index=idx,
                      tile_edge=row % 3, forward=forward[row])


def tile_edge_distance(points: np.ndarray) -> np.ndarray:
    """(q, 3) float64 signed distance of tile-space ``points`` (q, 2) to the line of each tile
    edge ``e0, e1, e2``: positive on the tile's side (all three >= 0 inside the tile)."""
    a = TILE_CORNERS
    d = np.roll(TILE_CORNERS, -1, axis=0) - a  # unit edge vectors
    rel = points[:, None, :] - a[None]
    return d[None, :, 0] * rel[..., 1] - d[None, :, 1] * rel[..., 0]
