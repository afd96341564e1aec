"""Split input faces by the points and chords that lie in them: one triangulation per face.

Used twice: to insert the texture vertices into the input mesh (points only) and to cut the
mesh along the geodesic edges (points and chords; shared/DESIGN.md section 1, step 4). Each
face is triangulated once with all of its points, never by successive 1-to-3 splits, which
leave slivers (issue 3).

Points ("nodes") are numbered globally: ``0..n-1`` are the input vertices, and each extra node
lies on an input edge (``kind == EDGE``, parameter ``t`` from ``edges[e, 0]`` to ``edges[e, 1]``)
or inside an input face (``kind == FACE``, barycentric coordinates). An extra node on an edge
is shared by both faces of the edge, so the split faces stay conforming.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ... import tolerances as tol
from ...mesh.topology import edge_half_edges, grouped

EDGE = 1
FACE = 2


@dataclass(frozen=True, eq=False)
class ExtraNodes:
    """Points added to an input mesh, each on an edge or inside a face.

    Attributes
    ----------
    kind : (k,) int8
        ``EDGE`` (1) or ``FACE`` (2).
    element : (k,) int64
        The input edge (index into ``mesh.edges``) or face holding the node.
    t : (k,) float64
        Parameter along the edge, from ``edges[e, 0]`` (0) to ``edges[e, 1]`` (1); 0 for FACE.
    bary : (k, 3) float64
        Barycentric coordinates in the face for FACE nodes; zeros for EDGE nodes.
    """

    kind: np.ndarray
    element: np.ndarray
    t: np.ndarray
    bary: np.ndarray

    def positions(self, mesh) -> np.ndarray:
        """(k, 3) float64 positions on ``mesh`` (exactly on their edge or face plane)."""
        pos = np.zeros((len(self.kind), 3))
        on_edge = self.kind == EDGE
        e = mesh.edges[self.element[on_edge]]
        t = self.t[on_edge, None]
        pos[on_edge] = (1.0 - t) * mesh.vertices[e[:, 0]] + t * mesh.vertices[e[:, 1]]
        in_face = ~on_edge
        corners = mesh.vertices[mesh.faces[self.element[in_face]]]
        pos[in_face] = np.einsum("kj,kjd->kd", self.bary[in_face], corners)
        return pos


@dataclass(frozen=True, eq=False)
class FaceTriangulation:
    """The input faces split by their nodes and chords.

    Attributes
    ----------
    faces : (f, 3) int64
        Node indices (input vertices first, then extra nodes offset by ``n``), counter-clockwise
        like the input face each lies in.
    face_source : (f,) int64
        Input face each output face lies in.
    face_side : (f, 3) int8
        For output side ``j`` (corner j to j+1): the side ``k`` of the input face it lies on,
        or -1 when it runs inside the input face.
    crossings : (p, 2) int64
        Pairs of chord indices that cross, touch or overlap inside a face (empty when valid).
    failed_faces : (q,) int64
        Input faces that could not be split (crossing chords, or numerically degenerate
        pieces); they are left out of :attr:`faces`.
    """

    faces: np.ndarray
    face_source: np.ndarray
    face_side: np.ndarray
    crossings: np.ndarray
    failed_faces: np.ndarray


def edge_faces(mesh) -> np.ndarray:
    """(e, 2) int64 the faces on each edge of ``mesh`` (-1 in column 1 on the boundary)."""

    half = edge_half_edges(mesh.face_edges, len(mesh.edges))
    return np.where(half >= 0, half // 3, -1)


def face_frames(mesh, faces: np.ndarray) -> np.ndarray:
    """(q, 3, 2) float64 corners of each face laid flat isometrically (corner 0 at the origin).

    Parameters
    ----------
    mesh : Mesh
    faces : (q,) int64
        Face indices.
    """
    p = mesh.vertices[mesh.faces[faces]]
    a = p[:, 1] - p[:, 0]
    b = p[:, 2] - p[:, 0]
    la = np.linalg.norm(a, axis=1)
    x = np.einsum("ij,ij->i", a, b) / la
    y = np.linalg.norm(np.cross(a, b), axis=1) / la
    out = np.zeros((len(faces), 3, 2))
    out[:, 1, 0] = la
    out[:, 2, 0] = x
    out[:, 2, 1] = y
    return out


def triangulate_faces(mesh, nodes: ExtraNodes, chords=None, chord_face=None) -> FaceTriangulation:
    """Split every input face that holds extra nodes or chords; keep the others as they are.

    Parameters
    ----------
    mesh : Mesh
    nodes : ExtraNodes
        The extra nodes; node ``n + i`` is ``nodes[i]``.
    chords : (c, 2) int64, optional
        Segments that must become edges, as node index pairs, each inside one face.
    chord_face : (c,) int64, optional
        The input face holding each chord.

    Returns
    -------
    FaceTriangulation
    """
    n = len(mesh.vertices)
    chords = np.zeros((0, 2), np.int64) if chords is None else np.asarray(chords, np.int64)
    chord_face = np.zeros(0, np.int64) if chord_face is None else np.asarray(chord_face, np.int64)
    nf = len(mesh.faces)
    # Nodes on each edge, sorted along it.
    on_edge = np.flatnonzero(nodes.kind == EDGE)
    order = np.lexsort((nodes.t[on_edge], nodes.element[on_edge]))
    edge_nodes = on_edge[order]
    edge_count = np.bincount(nodes.element[edge_nodes], minlength=len(mesh.edges))
    edge_ptr = np.r_[0, np.cumsum(edge_count)]
    in_face = np.flatnonzero(nodes.kind == FACE)
    touched = np.zeros(nf, bool)
    touched[chord_face] = True
    touched[nodes.element[in_face]] = True
    touched |= (edge_count[mesh.face_edges] > 0).any(axis=1)
    tf = np.flatnonzero(touched)
    local = np.full(nf, -1, np.int64)
    local[tf] = np.arange(len(tf))
    frames = face_frames(mesh, tf)

    bnd_ptr, bnd_node, bnd_xy, bnd_side = _boundary_lists(
        mesh, nodes, tf, frames, edge_nodes, edge_ptr
    )
    fi = local[nodes.element[in_face]]
    int_ptr, order = grouped(fi, len(tf))
    int_node = in_face[order]
    int_xy = np.einsum("kj,kjd->kd", nodes.bary[int_node], frames[fi[order]])
    chord_ptr, corder = grouped(local[chord_face], len(tf))

    tri, tri_face, tri_side, status, cross = _triangulate_kernel(
        bnd_ptr, bnd_node, bnd_xy, bnd_side, int_ptr, int_node + n, int_xy,
        chord_ptr, chords[corder], corder, tol.SLIVER_SINE, tol.POINT_ON_SIDE_BARY,
    )
    keep = ~touched
    faces = np.concatenate([mesh.faces[keep], tri])
    face_source = np.concatenate([np.flatnonzero(keep), tf[tri_face]])
    side = np.concatenate([np.tile(np.array([0, 1, 2], np.int8), (int(keep.sum()), 1)), tri_side])
    order = grouped(face_source, nf)[1]
    return FaceTriangulation(
        faces=faces[order], face_source=face_source[order], face_side=side[order],
        crossings=cross, failed_faces=tf[status != 0],
    )


def _boundary_lists(mesh, nodes, tf, frames, edge_nodes, edge_ptr):
    """Boundary nodes of each touched face in counter-clockwise order, with 2D positions.

    Returns ``ptr (q+1,)``, ``node (b,)`` (node indices), ``xy (b, 2)`` and ``side (b,)``: the
    input face side that the boundary edge leaving each node lies on.
    """
    e = mesh.face_edges[tf]                                   # (q, 3)
    forward = mesh.faces[tf] == mesh.edges[e, 0]              # (q, 3)
    cnt = (edge_ptr[1:] - edge_ptr[:-1])[e]                   # nodes per (face, side)
    ptr = np.r_[0, np.cumsum((1 + cnt).sum(axis=1))]
    node, xy, side = _boundary_lists_kernel(
        np.ascontiguousarray(mesh.faces[tf]), e, forward, cnt, ptr, frames,
        np.asarray(edge_nodes, np.int64), np.asarray(edge_ptr, np.int64),
        np.asarray(nodes.t, np.float64), len(mesh.vertices))
    return ptr, node, xy, side


@njit(cache=True)
def _boundary_lists_kernel(corners, e, forward, cnt, ptr, frames, edge_nodes, edge_ptr, t, n):
    """Per face: each corner, then the nodes on the side leaving it, in order (numba: numpy's
    temporaries dominate at a million faces)."""
    node = np.zeros(ptr[-1], np.int64)
    xy = np.zeros((ptr[-1], 2))
    side = np.zeros(ptr[-1], np.int64)
    for q in range(len(corners)):
        at = ptr[q]
        for k in range(3):
            node[at], side[at] = corners[q, k], k
            xy[at, 0], xy[at, 1] = frames[q, k, 0], frames[q, k, 1]
            at += 1
            c, k1 = cnt[q, k], (k + 1) % 3
            for r in range(1, c + 1):
                i = edge_nodes[edge_ptr[e[q, k]] + (r - 1 if forward[q, k] else c - r)]
                s = t[i] if forward[q, k] else 1.0 - t[i]
                node[at], side[at] = i + n, k
                xy[at, 0] = (1.0 - s) * frames[q, k, 0] + s * frames[q, k1, 0]
                xy[at, 1] = (1.0 - s) * frames[q, k, 1] + s * frames[q, k1, 1]
                at += 1
    return node, xy, side


# ---------------------------------------------------------------------------------------------
# The kernel (numba; this module is imported only when a surface is tiled). Per face: reject
# crossing chords, trace the pieces that the chords cut
# the face polygon into, ear-clip each piece (best minimum angle first), then insert the free
# interior points.


@njit(cache=True)
def _orient(ax, ay, bx, by, cx, cy):
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@njit(cache=True)
def _segments_conflict(xy, a, b, c, d):
    """True when segments ab and cd cross, touch, or overlap (shared endpoints aside)."""
    shared = (a == c) + (a == d) + (b == c) + (b == d)
    if shared >= 2:
        return True
    if shared == 1:
        # Overlap only when collinear and pointing the same way from the shared end.
        if a == c or a == d:
            o, p = a, b
            q = d if a == c else c
        else:
            o, p = b, a
            q = d if b == c else c
        ux, uy = xy[p, 0] - xy[o, 0], xy[p, 1] - xy[o, 1]
        vx, vy = xy[q, 0] - xy[o, 0], xy[q, 1] - xy[o, 1]
        return ux * vy - uy * vx == 0.0 and ux * vx + uy * vy > 0.0
    o1 = _orient(xy[a, 0], xy[a, 1], xy[b, 0], xy[b, 1], xy[c, 0], xy[c, 1])
    o2 = _orient(xy[a, 0], xy[a, 1], xy[b, 0], xy[b, 1], xy[d, 0], xy[d, 1])
    o3 = _orient(xy[c, 0], xy[c, 1], xy[d, 0], xy[d, 1], xy[a, 0], xy[a, 1])
    o4 = _orient(xy[c, 0], xy[c, 1], xy[d, 0], xy[d, 1], xy[b, 0], xy[b, 1])
    return o1 * o2 <= 0.0 and o3 * o4 <= 0.0


@njit(cache=True)
def _min_angle_sine(xy, a, b, c):
    """Smallest sine of the three angles of triangle abc (negative when abc is clockwise)."""
    area2 = _orient(xy[a, 0], xy[a, 1], xy[b, 0], xy[b, 1], xy[c, 0], xy[c, 1])
    lab = np.hypot(xy[b, 0] - xy[a, 0], xy[b, 1] - xy[a, 1])
    lbc = np.hypot(xy[c, 0] - xy[b, 0], xy[c, 1] - xy[b, 1])
    lca = np.hypot(xy[a, 0] - xy[c, 0], xy[a, 1] - xy[c, 1])
    longest = max(lab, lbc, lca)
    if longest == 0.0:
        return -1.0
    # The smallest angle is opposite the shortest side: sin = 2A / (product of its two sides).
    return area2 / (longest * max(lab * lbc, lbc * lca, lca * lab) / longest)


@njit(cache=True)
def _inside_or_on(xy, a, b, c, p, sliver):
    """Whether ``p`` lies inside triangle abc or within ``sliver`` (a sine) of its sides."""
    scale = sliver * max(
        (xy[b, 0] - xy[a, 0]) ** 2 + (xy[b, 1] - xy[a, 1]) ** 2,
        (xy[c, 0] - xy[b, 0]) ** 2 + (xy[c, 1] - xy[b, 1]) ** 2,
        (xy[a, 0] - xy[c, 0]) ** 2 + (xy[a, 1] - xy[c, 1]) ** 2,
    )
    o1 = _orient(xy[a, 0], xy[a, 1], xy[b, 0], xy[b, 1], xy[p, 0], xy[p, 1])
    o2 = _orient(xy[b, 0], xy[b, 1], xy[c, 0], xy[c, 1], xy[p, 0], xy[p, 1])
    o3 = _orient(xy[c, 0], xy[c, 1], xy[a, 0], xy[a, 1], xy[p, 0], xy[p, 1])
    return o1 >= -scale and o2 >= -scale and o3 >= -scale


@njit(cache=True)
def _ear_clip(xy, poly, tags, k, sliver, out, out_side, cur):
    """Triangulate the CCW polygon ``poly[:k]`` into ``out[cur:]``; returns (cur, ok).

    Ears are cut best minimum angle first; ``ok`` is False when only degenerate ears (minimum
    angle sine at most ``sliver``) are left.
    """
    while k > 3:
        best, best_q = -1, -np.inf
        for i in range(k):
            a, b, c = poly[(i - 1) % k], poly[i], poly[(i + 1) % k]
            q = _min_angle_sine(xy, a, b, c)
            if q <= best_q:
                continue
            clear = True
            for j in range(k):
                p = poly[j]
                if p != a and p != b and p != c and _inside_or_on(xy, a, b, c, p, sliver):
                    clear = False
                    break
            if clear:
                best, best_q = i, q
        if best < 0 or best_q <= sliver:
            return cur, False
        i = best
        ia, ic = (i - 1) % k, (i + 1) % k
        out[cur, 0], out[cur, 1], out[cur, 2] = poly[ia], poly[i], poly[ic]
        out_side[cur, 0], out_side[cur, 1], out_side[cur, 2] = tags[ia], tags[i], -1
        cur += 1
        tags[ia] = -1  # the new diagonal c -> a replaces sides a -> b -> c
        for j in range(i, k - 1):
            poly[j] = poly[j + 1]
            tags[j] = tags[j + 1]
        k -= 1
    out[cur, 0], out[cur, 1], out[cur, 2] = poly[0], poly[1], poly[2]
    out_side[cur, 0], out_side[cur, 1], out_side[cur, 2] = tags[0], tags[1], tags[2]
    return cur + 1, _min_angle_sine(xy, poly[0], poly[1], poly[2]) > sliver


@njit(cache=True)
def _insert_point(xy, p, out, out_side, start, cur, on_side):
    """Insert local point ``p`` into triangles ``out[start:cur]``; returns (cur, ok).

    A point within barycentric ``on_side`` of a triangle side splits that side and the
    triangle across it; ``ok`` is False when the side is on the face boundary.
    """
    best, best_q, best_j = -1, -np.inf, 0
    for t in range(start, cur):
        a, b, c = out[t, 0], out[t, 1], out[t, 2]
        area = _orient(xy[a, 0], xy[a, 1], xy[b, 0], xy[b, 1], xy[c, 0], xy[c, 1])
        w0 = _orient(xy[b, 0], xy[b, 1], xy[c, 0], xy[c, 1], xy[p, 0], xy[p, 1]) / area
        w1 = _orient(xy[c, 0], xy[c, 1], xy[a, 0], xy[a, 1], xy[p, 0], xy[p, 1]) / area
        w2 = 1.0 - w0 - w1
        q = min(w0, w1, w2)
        if q > best_q:
            best, best_q = t, q
            best_j = (1 if w0 == q else 2 if w1 == q else 0)  # side j is opposite corner j+2
    a, b, c = out[best, 0], out[best, 1], out[best, 2]
    sab, sbc, sca = out_side[best, 0], out_side[best, 1], out_side[best, 2]
    if best_q > on_side:
        out[best, 0], out[best, 1], out[best, 2] = a, b, p
        out_side[best, 0], out_side[best, 1], out_side[best, 2] = sab, -1, -1
        out[cur, 0], out[cur, 1], out[cur, 2] = b, c, p
        out_side[cur, 0], out_side[cur, 1], out_side[cur, 2] = sbc, -1, -1
        out[cur + 1, 0], out[cur + 1, 1], out[cur + 1, 2] = c, a, p
        out_side[cur + 1, 0], out_side[cur + 1, 1], out_side[cur + 1, 2] = sca, -1, -1
        return cur + 2, True
    # On side best_j of the triangle: split it and its neighbour across that side.
    tri = (a, b, c)
    u, v, w = tri[best_j], tri[(best_j + 1) % 3], tri[(best_j + 2) % 3]
    s_uv = out_side[best, best_j]
    s_vw = out_side[best, (best_j + 1) % 3]
    s_wu = out_side[best, (best_j + 2) % 3]
    out[best, 0], out[best, 1], out[best, 2] = u, p, w
    out_side[best, 0], out_side[best, 1], out_side[best, 2] = s_uv, -1, s_wu
    out[cur, 0], out[cur, 1], out[cur, 2] = p, v, w
    out_side[cur, 0], out_side[cur, 1], out_side[cur, 2] = s_uv, s_vw, -1
    cur += 1
    for t in range(start, cur):
        for j in range(3):
            if out[t, j] == v and out[t, (j + 1) % 3] == u:
                x = out[t, (j + 2) % 3]
                s_ux = out_side[t, (j + 1) % 3]
                s_xv = out_side[t, (j + 2) % 3]
                out[t, 0], out[t, 1], out[t, 2] = v, p, x
                out_side[t, 0], out_side[t, 1], out_side[t, 2] = -1, -1, s_xv
                out[cur, 0], out[cur, 1], out[cur, 2] = p, u, x
                out_side[cur, 0], out_side[cur, 1], out_side[cur, 2] = -1, s_ux, -1
                return cur + 1, True
    # No neighbour: the point lies on the face boundary (callers snap those onto edges).
    return cur, False


@njit(cache=True)
def _triangulate_kernel(bnd_ptr, bnd_node, bnd_xy, bnd_side, int_ptr, int_node, int_xy,
                        chord_ptr, chords, chord_id, sliver, on_side):
    q = len(bnd_ptr) - 1
    total, n_pairs = _output_sizes(bnd_ptr, int_ptr, chord_ptr)
    out = np.zeros((total, 3), np.int64)
    out_side = np.full((total, 3), -1, np.int8)
    out_face = np.zeros(total, np.int64)
    status = np.zeros(q, np.int64)
    cross = np.zeros((n_pairs, 2), np.int64)
    n_cross = 0
    cur = 0
    for f in range(q):
        b0, nb = bnd_ptr[f], bnd_ptr[f + 1] - bnd_ptr[f]
        i0, ni = int_ptr[f], int_ptr[f + 1] - int_ptr[f]
        c0, nc = chord_ptr[f], chord_ptr[f + 1] - chord_ptr[f]
        xy, node = _face_nodes(bnd_node[b0:b0 + nb], bnd_xy[b0:b0 + nb], int_node[i0:i0 + ni],
                               int_xy[i0:i0 + ni])
        ca, cb, used, bad = _chord_ends(node, chords[c0:c0 + nc])
        if bad:
            status[f] = 2
            continue
        n_cross, bad = _crossings(xy, ca, cb, chord_id[c0:c0 + nc], cross, n_cross)
        if bad:
            status[f] = 1
            continue
        start = cur
        cur, ok = _pieces(xy, ca, cb, bnd_side[b0:b0 + nb], sliver, out, out_side, cur)
        for i in range(ni):
            if ok and not used[nb + i]:
                cur, ok = _insert_point(xy, nb + i, out, out_side, start, cur, on_side)
        if not ok:
            cur = start
            status[f] = 3
            continue
        for t in range(start, cur):
            out_face[t] = f
            for j in range(3):
                out[t, j] = node[out[t, j]]
    return out[:cur], out_face[:cur], out_side[:cur], status, cross[:n_cross]


@njit(cache=True)
def _output_sizes(bnd_ptr, int_ptr, chord_ptr):
    """Triangles in all faces' triangulations at most, and pairs of chords within a face."""
    total = 0
    n_pairs = 0
    for f in range(len(bnd_ptr) - 1):
        nb = bnd_ptr[f + 1] - bnd_ptr[f]
        ni = int_ptr[f + 1] - int_ptr[f]
        nc = chord_ptr[f + 1] - chord_ptr[f]
        total += nb + 2 * ni - 2
        n_pairs += nc * (nc - 1) // 2
    return total, n_pairs


@njit(cache=True)
def _face_nodes(b_node, b_xy, i_node, i_xy):
    """One face's (n, 2) local positions and (n,) nodes: its boundary, then its free points."""
    nb, ni = len(b_node), len(i_node)
    xy = np.zeros((nb + ni, 2))
    node = np.zeros(nb + ni, np.int64)
    for i in range(nb):
        xy[i] = b_xy[i]
        node[i] = b_node[i]
    for i in range(ni):
        xy[nb + i] = i_xy[i]
        node[nb + i] = i_node[i]
    return xy, node


@njit(cache=True)
def _chord_ends(node, chords):
    """Local ends ``ca``, ``cb`` (c,) of the face's chords, which nodes they use, and whether a
    chord has an end missing from the face or both ends on one node."""
    n, nc = len(node), len(chords)
    ca = np.zeros(nc, np.int64)
    cb = np.zeros(nc, np.int64)
    used = np.zeros(n, np.bool_)
    bad = False
    for c in range(nc):
        ca[c], cb[c] = -1, -1
        for i in range(n):
            if node[i] == chords[c, 0]:
                ca[c] = i
            if node[i] == chords[c, 1]:
                cb[c] = i
        if ca[c] < 0 or cb[c] < 0 or ca[c] == cb[c]:
            bad = True
        else:
            used[ca[c]] = True
            used[cb[c]] = True
    return ca, cb, used, bad


@njit(cache=True)
def _crossings(xy, ca, cb, chord_id, cross, n_cross):
    """Record the pairs of the face's chords that conflict in ``cross`` from row ``n_cross``;
    returns the new row count and whether any did."""
    bad = False
    nc = len(ca)
    for c in range(nc):
        for d in range(c + 1, nc):
            if _segments_conflict(xy, ca[c], cb[c], ca[d], cb[d]):
                cross[n_cross, 0] = chord_id[c]
                cross[n_cross, 1] = chord_id[d]
                n_cross += 1
                bad = True
    return n_cross, bad


@njit(cache=True)
def _pieces(xy, ca, cb, sides, sliver, out, out_side, cur):
    """Ear-clip each piece the chords cut the face into, from row ``cur`` of ``out``; returns
    the next free row and whether every piece closed and triangulated."""
    hs, hd, ht = _half_edges(len(sides), ca, cb, sides)
    nxt = _next_half_edges(xy, hs, hd)
    nh = len(hs)
    seen = np.zeros(nh, np.bool_)
    poly = np.zeros(nh, np.int64)
    tags = np.zeros(nh, np.int64)
    for h0 in range(nh):
        if seen[h0]:
            continue
        k = 0
        h = h0
        while h >= 0 and not seen[h]:
            seen[h] = True
            poly[k], tags[k] = hs[h], ht[h]
            k += 1
            h = nxt[h]
        if h != h0 or k < 3:
            return cur, False
        cur, piece_ok = _ear_clip(xy, poly, tags, k, sliver, out, out_side, cur)
        if not piece_ok:
            return cur, False
    return cur, True


@njit(cache=True)
def _half_edges(nb, ca, cb, sides):
    """Half-edges (start, end, side tag): boundary sides one way (inside on the left), chords
    both ways."""
    nc = len(ca)
    nh = nb + 2 * nc
    hs = np.zeros(nh, np.int64)
    hd = np.zeros(nh, np.int64)
    ht = np.full(nh, -1, np.int64)
    for i in range(nb):
        hs[i], hd[i], ht[i] = i, (i + 1) % nb, sides[i]
    for c in range(nc):
        hs[nb + 2 * c], hd[nb + 2 * c] = ca[c], cb[c]
        hs[nb + 2 * c + 1], hd[nb + 2 * c + 1] = cb[c], ca[c]
    return hs, hd, ht


@njit(cache=True)
def _next_half_edges(xy, hs, hd):
    """(h,) the half-edge after each round its piece: the first turn clockwise at its end."""
    nh = len(hs)
    nxt = np.full(nh, -1, np.int64)
    for h in range(nh):
        v, u = hd[h], hs[h]
        base = np.arctan2(xy[u, 1] - xy[v, 1], xy[u, 0] - xy[v, 0])
        best_ang = np.inf
        for g in range(nh):
            if hs[g] != v:
                continue
            w = hd[g]
            ang = (base - np.arctan2(xy[w, 1] - xy[v, 1], xy[w, 0] - xy[v, 0])) % (2 * np.pi)
            if w == u or ang <= 0.0:
                ang = 2 * np.pi
            if ang < best_ang:
                best_ang, nxt[h] = ang, g
    return nxt
