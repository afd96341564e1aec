"""Shared patch sides reparameterised for conformality: each side point's tile-edge parameter is
the mean of what the sliding conformal maps of its two patches put there.

shared/DESIGN.md section 1, step 5 maps each side onto its tile edge by normalised arc length so
that both patches sharing it agree. Agreement needs only that both read one parameter ``s`` per
side point (one as ``s``, the other as ``1 - s``); arc length is one choice, and a poor one near
corners whose angle on the surface is far from 60 degrees: a conformal map of a patch with a 90
degree corner onto the tile spreads the points near it along the tile edges faster than arc
length, one with a 40 degree corner slower. Here each patch is mapped by a least-squares
conformal map (LSCM, Lévy et al. 2002) with its corners on the tile corners and every side point
free to slide along its tile edge (:func:`~tritex.surface.uv.free_side.conformal_points`); a
shared side then takes, point by point, the mean of its two patches' parameters, made strictly
increasing from 0 to 1 (each step at least ``SIDE_MIN_STEP`` times its arc-length step), and
the mean-value map fills the interior as before (:mod:`~tritex.surface.uv.harmonic`; a
strictly monotone boundary on the convex tile keeps it free of flips).

The mean of two per-patch maps, not one coupled solve: the coupled LSCM did no better at a
global solve's cost (docs/decisions.md, conformal sides).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ...mesh.topology import csr_row_ids
from ..cut.patch_mesh import PatchMesh
from ..cut.patch_shapes import patch_shapes
from .boundary import TILE_CORNERS, SideParameters, side_points, unit_parameters
from .free_side import conformal_gradients, conformal_points
from .options import UVOptions


def conformal_side_parameters(mesh: PatchMesh, sides: SideParameters, triangles: np.ndarray,
                              triangle_edges: np.ndarray, edges: np.ndarray,
                              lengths: np.ndarray,
                              options: UVOptions = UVOptions()) -> SideParameters:
    """``sides`` with ``s`` the mean of its patches' sliding conformal parameters.

    Parameters
    ----------
    mesh : PatchMesh
        The cut surface (flat faces opened: no face has all its corners on one side).
    sides : SideParameters
        Arc-length parameters (:func:`~tritex.surface.uv.boundary.side_parameters`).
    triangles, triangle_edges : (t, 3) int64
        Texture triangles and the texture edge of each of their sides.
    edges : (e, 2) int64
        Texture edges.
    lengths : (e,) float64
        Geodesic length of each texture edge: only patches that :func:`distorted_patches`
        picks are mapped, the others read their sides by arc length.
    options : UVOptions
        Which patches are mapped, the solves and the least step.

    Returns
    -------
    SideParameters
        Same paths; ``s`` strictly increasing along each, exactly 0 and 1 at its ends.
    """
    vertices, faces, face_patch = mesh.vertices, mesh.faces, mesh.face_patch
    nv = len(vertices)
    pts = side_points(sides, triangles, triangle_edges, edges, nv)
    path = csr_row_ids(sides.ptr)[pts.index]
    inner = (pts.index != sides.ptr[:-1][path]) & (pts.index != sides.ptr[1:][path] - 1)
    n = len(sides.s)
    count = np.bincount(pts.index[inner], minlength=n)
    solve = distorted_patches(mesh, lengths[triangle_edges], options)
    keep = solve[face_patch]
    mine = solve[pts.key // nv]
    if not (inner & mine).any():
        return sides
    faces, face_patch = faces[keep], face_patch[keep]
    pts_key, index, tile_edge, forward = (a[mine] for a in (pts.key, pts.index, pts.tile_edge,
                                                               pts.forward))
    inner = inner[mine]
    point_key, corner = np.unique(face_patch[:, None] * nv + faces, return_inverse=True)
    corner = corner.reshape(-1, 3)
    at = np.searchsorted(point_key, pts_key)
    edge = np.full(len(point_key), -1, np.int64)
    edge[at[inner]] = tile_edge[inner]
    fixed_uv = np.full((len(point_key), 2), np.nan)
    ends = ~inner
    s_end = sides.s[index[ends]]
    t_end = np.where(forward[ends], s_end, 1.0 - s_end)  # 0 or 1: a tile corner
    fixed_uv[at[ends]] = TILE_CORNERS[(tile_edge[ends] + (t_end == 1.0)) % 3]
    grad = (*conformal_gradients(vertices, faces), corner)
    uv = conformal_points(grad, fixed_uv, edge, point_key // nv, options)[at[inner]]
    j = tile_edge[inner]
    c0 = TILE_CORNERS[j]
    t = np.einsum("ij,ij->i", uv - c0, TILE_CORNERS[(j + 1) % 3] - c0)  # tile edges: length 1
    idx = index[inner]
    solved = np.bincount(idx, minlength=n)
    # A patch not solved reads its sides by arc length, as before.
    total = np.bincount(idx, np.where(forward[inner], t, 1.0 - t), n) + (count - solved) * sides.s
    s = np.where(count > 0, total / np.maximum(count, 1), sides.s)
    return replace(sides, s=_strictly_increasing(s, sides, options.side_min_step))


def distorted_patches(mesh: PatchMesh, side_lengths: np.ndarray,
                      options: UVOptions = UVOptions()) -> np.ndarray:
    """(t,) bool: patches whose arc-length map is likely to be distorted, read from their
    geodesic sides: the flat triangle with those sides is far from equilateral (conformal
    distortion above ``options.side_reparam_shape``), or the patch's area is more than
    ``side_reparam_area`` away from that triangle's, relatively (it is curved).

    The others are near-equilateral and near-flat: their sliding map is close to arc length,
    and leaving them out is what keeps large meshes in their time budget.
    """

    shape, patch_area, flat_area = patch_shapes(mesh, side_lengths)
    with np.errstate(divide="ignore", invalid="ignore"):
        off = np.abs(patch_area / flat_area - 1.0)
    return (shape > options.side_reparam_shape) | ~(off <= options.side_reparam_area)


def _strictly_increasing(s: np.ndarray, sides: SideParameters, min_step: float) -> np.ndarray:
    """(p,) float64 ``s`` made to rise along each path by at least ``min_step`` times its
    arc-length step, rescaled to run from exactly 0 to exactly 1."""
    step = np.maximum(np.diff(s, prepend=0.0), min_step * np.diff(sides.s, prepend=0.0))
    step[sides.ptr[:-1]] = 0.0
    return unit_parameters(np.cumsum(step), sides.ptr)
