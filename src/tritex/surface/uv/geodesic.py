"""Per-patch UV by the paper's method (section 3.2): geodesic distances to the three sides of
the patch, each normalised by its value at the opposite corner, used as barycentric
coordinates after dividing by their sum.

Distances are propagated by a fast-marching front restricted to the patch (the paper's "front
propagation paradigm"), one run per side with the side's path vertices as the source. Each
triangle update assumes a planar front (so a source polyline gives perpendicular distances)
and falls back to the edge update when the front's characteristic misses the triangle.
Boundary vertices take the shared arc-length positions (``uv_boundary``), as with the
harmonic method, so both methods agree exactly along every side.
"""

from __future__ import annotations

import heapq

import numpy as np
from numba import njit

from ...mesh.topology import grouped
from ..cut.patch_mesh import PatchMesh
from .boundary import TILE_CORNERS, BoundaryUV
from .harmonic import corner_uv


def geodesic_uv(mesh: PatchMesh, is_boundary, boundary: BoundaryUV, sides, tm) -> np.ndarray:
    """Per-corner tile-space UV of every face, interior by normalised distances to the sides.

    Parameters
    ----------
    mesh : PatchMesh
        The cut surface and each face's patch.
    is_boundary : (v,) bool
        Vertices on a patch boundary.
    boundary : BoundaryUV
        From :func:`tritex.surface.uv.boundary.boundary_uv`.
    sides : SideParameters
        The path of every texture edge.
    tm : TextureMesh
        Its triangles' sides name the paths; corner ``j`` is opposite side ``j + 1``.

    Returns
    -------
    (f, 3, 2) float64
    """
    vertices, faces, face_patch = mesh.vertices, mesh.faces, mesh.face_patch
    pf_ptr, order = grouped(face_patch, len(tm.triangles))
    vf_ptr, vorder = grouped(faces, len(vertices))
    corner = _corner_vertices(sides, tm)
    bary = _side_distances(
        vertices, faces, face_patch, order, pf_ptr, vf_ptr, vorder // 3,
        tm.triangle_edges, sides.ptr, sides.node, corner,
    )
    total = bary.sum(axis=1, keepdims=True)
    bary = np.divide(bary, total, out=np.full_like(bary, 1.0 / 3.0), where=total > 0)
    return corner_uv(mesh, is_boundary, boundary, bary @ TILE_CORNERS)


def _corner_vertices(sides, tm):
    """(t, 3) int64 output vertex at each patch corner (the start of side j is corner j)."""
    e = tm.triangle_edges
    forward = tm.triangles == tm.edges[e, 0]
    start = sides.node[np.where(forward, sides.ptr[e], sides.ptr[e + 1] - 1)]
    return start


@njit(cache=True)
def _side_distances(V, F, face_patch, pf_order, pf_ptr, vf_ptr, vf_face, tri_edges, sptr,
                    snode, corner):
    nv = len(V)
    out = np.zeros((nv, 3))
    dist = np.full(nv, np.inf)
    stamp = np.zeros(nv, np.int64)
    done = np.zeros(nv, np.int64)
    touched = np.zeros(nv, np.int64)
    run = 0
    for p in range(len(pf_ptr) - 1):
        for j in range(3):
            run += 1
            e = tri_edges[p, j]
            n_touched = 0
            heap = [(0.0, np.int64(-1))]
            heap.pop()
            for k in range(sptr[e], sptr[e + 1]):
                v = snode[k]
                stamp[v] = run
                dist[v] = 0.0
                touched[n_touched] = v
                n_touched += 1
                heapq.heappush(heap, (0.0, v))
            while len(heap) > 0:
                d, v = heapq.heappop(heap)
                if done[v] == run or d > dist[v]:
                    continue
                done[v] = run
                for r in range(vf_ptr[v], vf_ptr[v + 1]):
                    f = vf_face[r]
                    if face_patch[f] != p:
                        continue
                    for c in range(3):
                        a = F[f, c]
                        if a == v:
                            continue
                        b = F[f, 0] + F[f, 1] + F[f, 2] - v - a
                        if done[a] == run:
                            continue
                        if done[b] == run:
                            cand = _triangle_update(V[v], dist[v], V[b], dist[b], V[a])
                        else:
                            cand = dist[v] + np.sqrt(((V[a] - V[v]) ** 2).sum())
                        if stamp[a] != run:
                            stamp[a] = run
                            dist[a] = np.inf
                            touched[n_touched] = a
                            n_touched += 1
                        if cand < dist[a]:
                            dist[a] = cand
                            heapq.heappush(heap, (cand, a))
            # Side j is opposite corner j + 2: its normalised distance is that corner's weight.
            opp = corner[p, (j + 2) % 3]
            scale = dist[opp] if stamp[opp] == run else 0.0
            for k in range(n_touched):
                v = touched[k]
                out[v, (j + 2) % 3] = dist[v] / scale if scale > 0 else 0.0
    return out


@njit(cache=True)
def _triangle_update(A, dA, B, dB, C):
    """Distance at C from known A, B by a planar front, else by the shorter edge."""
    ab = B - A
    ac = C - A
    c = np.sqrt((ab * ab).sum())
    edge = min(dA + np.sqrt((ac * ac).sum()), dB + np.sqrt(((C - B) ** 2).sum()))
    if c == 0.0:
        return edge
    cx = (ab * ac).sum() / c
    cy2 = (ac * ac).sum() - cx * cx
    if cy2 <= 0.0:
        return edge
    cy = np.sqrt(cy2)
    gx = (dB - dA) / c
    if abs(gx) >= 1.0:
        return edge
    gy = np.sqrt(1.0 - gx * gx)
    foot = cx - gx * cy / gy  # where the characteristic through C meets AB
    if foot < 0.0 or foot > c:
        return edge
    return min(edge, dA + gx * cx + gy * cy)
