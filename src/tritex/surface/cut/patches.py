"""Patch labelling: which texture triangle each output face belongs to (paper section 3.1,
step 2, "the set of geometric triangles covered by each texture patch").

Faces are flood-filled across uncut edges. A region is accepted as the patch of texture
triangle ``t`` only when it is a topological disk whose boundary is exactly the three sides of
``t``, each traversed in ``t``'s counter-clockwise direction (the region on the left of every
side, shared/DESIGN.md section 2), never by its corner set alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from ...mesh import Mesh
from ...mesh.topology import edge_half_edges, index_of, unique_pairs
from .overlay import Overlay


@dataclass(frozen=True, eq=False)
class Patches:
    """Output faces labelled by texture triangle.

    Attributes
    ----------
    face_patch : (f,) int64
        Texture triangle of each output face; -1 where its region failed the checks.
    bad_triangles : (b,) int64
        Texture triangles without one valid patch (sorted).
    """

    face_patch: np.ndarray
    bad_triangles: np.ndarray


def left_triangles(triangles: np.ndarray, triangle_edges: np.ndarray, edges: np.ndarray):
    """(e, 2) int64 triangle on the left of each texture edge run forwards (column 0:
    ``edges[i, 0] -> edges[i, 1]``) and backwards (column 1); -1 where there is none."""
    left = np.full((len(edges), 2), -1, np.int64)
    start = triangles.ravel()
    e = triangle_edges.ravel()
    backwards = (start != edges[e, 0]).astype(np.int64)
    left[e, backwards] = np.repeat(np.arange(len(triangles)), 3)
    return left


def label_patches(overlay: Overlay, triangles: np.ndarray, triangle_edges: np.ndarray,
                  edges: np.ndarray) -> Patches:
    """Label each output face with its texture triangle and check every patch.

    Parameters
    ----------
    overlay : Overlay
        The cut mesh.
    triangles : (t, 3) int64
        Texture triangles.
    triangle_edges : (t, 3) int64
        Texture edge of each triangle side.
    edges : (e, 2) int64
        Texture edges, as the paths run.

    Returns
    -------
    Patches
    """
    out = Mesh(overlay.vertices, overlay.faces)
    nv, nt = len(out.vertices), len(triangles)
    # Which output edge each cut segment is, and which half-edges run along it.
    ekey = out.edges[:, 0] * nv + out.edges[:, 1]
    cut = overlay.cut
    ckey = np.minimum(cut[:, 0], cut[:, 1]) * nv + np.maximum(cut[:, 0], cut[:, 1])
    pos = index_of(ekey, ckey, presorted=True)  # edges are sorted rows
    found = pos >= 0
    is_cut = np.zeros(len(out.edges), bool)
    is_cut[pos[found]] = True
    cut_of_edge = np.full(len(out.edges), -1, np.int64)
    cut_of_edge[pos[found]] = np.flatnonzero(found)
    half = edge_half_edges(out.face_edges, len(out.edges))
    labels = _regions(out, half, is_cut)
    # Triangle on the left of each cut half-edge of each face.
    left = left_triangles(triangles, triangle_edges, edges)
    fe = out.face_edges
    f_idx, k = np.nonzero(is_cut[fe])
    c = cut_of_edge[fe[f_idx, k]]
    forward = out.faces[f_idx, k] == cut[c, 0]
    claim = left[overlay.cut_path[c], np.where(forward, 0, 1)]
    region_tri = _region_triangles(labels, f_idx, claim)
    ok = region_tri >= 0
    # Completeness: the region holds every segment of its triangle's three sides once.
    side_segments = np.bincount(overlay.cut_path, minlength=len(edges))
    need = side_segments[triangle_edges].sum(axis=1)
    n_regions = len(region_tri)
    got = np.bincount(labels[f_idx], minlength=n_regions)
    ok &= got == np.where(ok, need[np.maximum(region_tri, 0)], -1)
    ok &= _euler(out, half, labels, n_regions) == 1
    ok &= ~_touches_open_boundary(out, labels, is_cut, n_regions)
    # One region per triangle.
    tri_regions = np.bincount(region_tri[ok], minlength=nt)
    unique = tri_regions[np.maximum(region_tri, 0)] == 1
    ok &= unique
    face_patch = np.where(ok[labels], region_tri[labels], -1)
    good = np.zeros(nt, bool)
    good[region_tri[ok]] = True
    bad = np.flatnonzero(~good)
    if not found.all():
        bad = np.union1d(bad, np.flatnonzero(np.isin(triangle_edges,
                                                     overlay.cut_path[~found]).any(axis=1)))
    return Patches(face_patch=face_patch, bad_triangles=bad)


def _regions(out: Mesh, half: np.ndarray, is_cut: np.ndarray) -> np.ndarray:
    """(f,) int64 region of each face: faces joined across uncut interior edges (``half``:
    :func:`~tritex.mesh.topology.edge_half_edges` of ``out``)."""
    joined = (half[:, 1] >= 0) & ~is_cut
    f1, f2 = half[joined, 0] // 3, half[joined, 1] // 3
    m = len(out.faces)
    graph = sp.coo_matrix((np.ones(len(f1)), (f1, f2)), shape=(m, m))
    return connected_components(graph, directed=False)[1].astype(np.int64)


def _region_triangles(labels, claim_face, claim):
    """(r,) int64 the one triangle every cut half-edge of a region claims, or -1."""
    n = int(labels.max()) + 1
    region = labels[claim_face]
    lo = np.full(n, np.iinfo(np.int64).max)
    hi = np.full(n, -2, np.int64)
    np.minimum.at(lo, region, claim)
    np.maximum.at(hi, region, claim)
    return np.where((lo == hi) & (hi >= 0), hi, -1)


def _euler(out: Mesh, half, labels, n_regions):
    """(r,) int64 Euler characteristic V - E + F of each region."""
    nf = np.bincount(labels, minlength=n_regions)
    # An edge counts once for each distinct region among its (one or two) faces.
    edge_region = np.where(half >= 0, labels[half // 3], -1)
    ne = np.bincount(edge_region[:, 0], minlength=n_regions)
    other = (edge_region[:, 1] != edge_region[:, 0]) & (edge_region[:, 1] >= 0)
    ne += np.bincount(edge_region[other, 1], minlength=n_regions)
    nv = _vertices_per_region(out.faces, labels, len(out.vertices), n_regions)
    return nv - ne + nf


def _vertices_per_region(faces, labels, n_vertices, n_regions):
    """(r,) int64 distinct vertices of each region's faces: a vertex counts once for each
    region among its faces (only the few on cuts have more than one, so only they are
    sorted)."""
    corner_label = np.repeat(labels, 3)
    flat = faces.ravel()
    lo = np.full(n_vertices, np.iinfo(np.int64).max)
    hi = np.full(n_vertices, -1)
    np.minimum.at(lo, flat, corner_label)
    np.maximum.at(hi, flat, corner_label)
    single = (hi >= 0) & (lo == hi)
    count = np.bincount(lo[single], minlength=n_regions)
    shared = ~single[flat]
    pairs = unique_pairs(flat[shared], corner_label[shared])[0]
    return count + np.bincount(pairs[:, 1], minlength=n_regions)


def _touches_open_boundary(out: Mesh, labels, is_cut, n_regions):
    """(r,) bool regions bounded in part by an input boundary edge that no path follows."""
    open_edge = (out.edge_face_count == 1) & ~is_cut
    f_idx = np.nonzero(open_edge[out.face_edges])[0]
    return np.bincount(labels[f_idx], minlength=n_regions) > 0
