"""Combinatorial helpers over face arrays: components, boundary loops, orientation, fans."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from .._numba import njit


def edge_half_edges(face_edges: np.ndarray, n_edges: int) -> np.ndarray:
    """(e, 2) int64 the half-edges ``3 * face + side`` on each edge of a manifold mesh, in
    increasing order; -1 in column 1 on the boundary (and in both for an unused edge).

    The first and the last half-edge per edge, in one pass (numba).
    """
    return njit(_edge_half_edges_kernel)(np.asarray(face_edges, np.int64).ravel(), int(n_edges))


def _edge_half_edges_kernel(flat, n_edges):
    out = np.full((n_edges, 2), -1, np.int64)
    for h in range(len(flat)):
        e = flat[h]
        if out[e, 0] < 0:
            out[e, 0] = h
        else:
            out[e, 1] = h
    return out


def face_components(faces: np.ndarray, face_edges: np.ndarray, n_edges: int) -> np.ndarray:
    """(m,) int64 label of the edge-connected component of each face, from 0, numbered in the
    order of each component's first face.

    Parameters
    ----------
    faces : (m, 3) int
    face_edges : (m, 3) int
        Edge index of each face side.
    n_edges : int

    Faces meet across an edge's first and last half-edge (:func:`edge_half_edges`), as in
    every other walk over faces here.
    """
    if len(faces) == 0:
        return np.zeros(0, np.int64)
    fe = np.ascontiguousarray(face_edges, np.int64)
    half = edge_half_edges(fe, n_edges)
    labels, _, _ = njit(_face_walk_kernel)(fe, half, np.zeros(0, np.int64))
    return labels


def _face_walk_kernel(face_edges, half, flat):
    """Label the faces by component (a depth-first walk from each unlabelled face in order,
    what scipy's connected_components numbers too) and, where ``flat`` (the corners' vertices)
    is given, flip each face against its neighbour when the two run along their edge the same
    way, so each component takes its first face's winding; a component where two neighbours
    still disagree after that is non-orientable (``bad``, per component)."""
    m = len(face_edges)
    label = np.full(m, -1, np.int64)
    flip = np.zeros(m, np.bool_)
    bad = np.zeros(m, np.bool_)
    stack = np.zeros(m, np.int64)
    c = 0
    for root in range(m):
        if label[root] >= 0:
            continue
        label[root] = c
        stack[0] = root
        top = 1
        while top > 0:
            top -= 1
            f = stack[top]
            for k in range(3):
                h = 3 * f + k
                e = face_edges[f, k]
                if half[e, 0] == h:
                    o = half[e, 1]
                elif half[e, 1] == h:
                    o = half[e, 0]
                else:  # a middle sheet of a non-manifold edge
                    continue
                if o < 0:
                    continue
                g = o // 3
                # Two faces agree when they run along their shared edge in opposite directions.
                turn = len(flat) > 0 and flat[h] == flat[o]
                if label[g] < 0:
                    label[g] = c
                    flip[g] = flip[f] ^ turn
                    stack[top] = g
                    top += 1
                elif flip[g] != (flip[f] ^ turn):
                    bad[c] = True
        c += 1
    return label, flip, bad[:c].copy()


def boundary_loops(faces: np.ndarray, side_on_boundary: np.ndarray | None = None,
                   ) -> list[np.ndarray]:
    """Boundary loops of a manifold mesh, each a (k,) int64 array of vertices in face order.

    A boundary edge is a directed face edge whose reverse is not a face edge; on a mesh with
    manifold vertices each boundary vertex starts exactly one, so loops are followed by it.
    ``side_on_boundary`` ((m, 3) bool: face side k, corner k to k+1, has one face), where the
    caller knows it, saves finding the reverses.
    """
    directed = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2).astype(np.int64)
    if side_on_boundary is None:  # a sorted lookup: 8x faster than np.isin here
        n = int(faces.max()) + 1 if len(faces) else 0
        side_on_boundary = index_of(directed[:, 1] * n + directed[:, 0],
                                    directed[:, 0] * n + directed[:, 1]) < 0
    boundary = directed[np.asarray(side_on_boundary).ravel()]
    if len(boundary) == 0:
        return []
    nxt = dict(zip(boundary[:, 0].tolist(), boundary[:, 1].tolist(), strict=True))
    loops, seen = [], set()
    for start in sorted(nxt):
        if start in seen:
            continue
        loop = [start]
        seen.add(start)
        v = nxt[start]
        while v != start and v not in seen:
            loop.append(v)
            seen.add(v)
            v = nxt[v]
        loops.append(np.asarray(loop, np.int64))
    return loops


def _several_fans(flat, half) -> bool:
    """Whether any vertex's corners (``flat``: the vertex of each) fall in two or more fans,
    the corners of a vertex being joined across each edge through it (the links of
    :func:`_fan_links`, made here as they are used; union-find: a tenth of the time of the
    sparse components that number the fans when there are)."""
    parent = np.arange(len(flat))
    for e in range(len(half)):
        c1, c2 = half[e, 0], half[e, 1]
        if c2 < 0:
            continue
        b1 = c1 - c1 % 3 + (c1 % 3 + 1) % 3
        b2 = c2 - c2 % 3 + (c2 % 3 + 1) % 3
        if flat[c1] != flat[c2]:
            b2, c2 = c2, b2
        for a, b in ((c1, c2), (b1, b2)):
            while parent[a] != a:
                parent[a] = parent[parent[a]]
                a = parent[a]
            while parent[b] != b:
                parent[b] = parent[parent[b]]
                b = parent[b]
            if a != b:
                parent[max(a, b)] = min(a, b)
    first = np.full(flat.max() + 1 if len(flat) else 0, -1)
    for c in range(len(flat)):
        r = c
        while parent[r] != r:
            r = parent[r]
        v = flat[c]
        if first[v] < 0:
            first[v] = r
        elif first[v] != r:
            return True
    return False


def orientation_flips(faces: np.ndarray, face_edges: np.ndarray, n_edges: int,
                      labels: np.ndarray):
    """Which faces to flip so that every component is consistently oriented.

    ``labels`` ((m,) int) is each face's component (:func:`face_components`).

    Returns
    -------
    flip : (m,) bool
        Faces whose winding must be reversed (each component keeps its first face's winding).
    orientable : (m,) bool
        False on every face of a non-orientable component (a Moebius strip, a Klein bottle).
    """
    _, flip, orientable = oriented_components(faces, face_edges, n_edges)
    return flip, orientable


def oriented_components(faces: np.ndarray, face_edges: np.ndarray, n_edges: int):
    """:func:`face_components` and :func:`orientation_flips` from one walk over the faces.

    Returns
    -------
    labels : (m,) int64
    flip : (m,) bool
    orientable : (m,) bool
    """
    fe = np.ascontiguousarray(face_edges, np.int64)
    flat = np.asarray(faces, np.int64).ravel()
    if len(flat) == 0:
        return np.zeros(0, np.int64), np.zeros(0, bool), np.zeros(0, bool)
    labels, flip, bad = njit(_face_walk_kernel)(fe, edge_half_edges(fe, n_edges), flat)
    return labels, flip, ~bad[labels]


def split_nonmanifold_vertices(faces: np.ndarray, face_edges: np.ndarray, n_edges: int):
    """Give each fan of faces around a vertex its own vertex (a bow-tie becomes two vertices).

    Corners of one vertex are in the same fan when their faces share an edge through it.

    Returns
    -------
    new_faces : (m, 3) int64
        Faces over the new vertex numbering.
    source : (n', ) int64
        Original vertex of each new vertex.
    """
    m = len(faces)
    flat = np.asarray(faces, np.int64).ravel()
    half = edge_half_edges(face_edges, n_edges)
    if not njit(_several_fans)(flat, half):  # the usual case: number the used vertices
        used = np.zeros(int(flat.max(initial=-1)) + 1, bool)
        used[flat] = True
        return (np.cumsum(used) - 1)[faces].astype(np.int64), np.flatnonzero(used)
    rows, cols = _fan_links(flat, half)
    graph = sp.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(3 * m, 3 * m))
    _, fan = connected_components(graph, directed=False)
    uniq, _, inverse = unique_pairs(flat, fan)
    return inverse.reshape(m, 3), uniq[:, 0]


def _fan_links(flat, half):
    """(k,) rows and cols: the corners of one vertex joined across an edge through it."""
    inner = half[half[:, 1] >= 0]
    c1, c2 = inner[:, 0], inner[:, 1]
    # Face side k runs corner k -> corner k+1: both of its corners touch the shared edge.
    a1, b1 = c1, c1 - c1 % 3 + (c1 % 3 + 1) % 3
    a2, b2 = c2, c2 - c2 % 3 + (c2 % 3 + 1) % 3
    # Match corners by vertex: corner a1 pairs with whichever of a2, b2 holds the same vertex.
    same = flat[a1] == flat[a2]
    return np.r_[a1, b1], np.r_[np.where(same, a2, b2), np.where(same, b2, a2)]


def edge_topology(faces: np.ndarray):
    """Unique undirected edges of a triangle mesh and the edge of each face side.

    Parameters
    ----------
    faces : (m, 3) int

    Returns
    -------
    edges : (e, 2) int64
        Unique edges, each row sorted.
    face_edges : (m, 3) int64
        Index into ``edges`` of face side ``k`` (corner k to corner k+1).
    """
    f = np.asarray(faces, np.int64)
    if len(f) == 0:
        return np.zeros((0, 2), np.int64), np.zeros((0, 3), np.int64)
    a, b = f.ravel(), f[:, [1, 2, 0]].ravel()
    edges, _, inverse = unique_pairs(np.minimum(a, b), np.maximum(a, b))
    return edges, inverse.reshape(-1, 3)


def red_green_closure(marked: np.ndarray, face_edges: np.ndarray) -> np.ndarray:
    """(e,) bool ``marked`` edges with the third side of every face that has two marked added,
    until none has: each face then has none, one or three sides to split
    (:func:`split_triangles`)."""
    marked = marked.copy()
    while True:
        two = marked[face_edges].sum(axis=1) == 2
        if not two.any():
            return marked
        marked[face_edges[two]] = True


def split_triangles(faces: np.ndarray, face_edges: np.ndarray, mid_vertex: np.ndarray):
    """Faces split at the midpoint vertices of their marked sides, red-green style: a face with
    one marked side in two, one with three in four (its corners' and the middle one), each in
    its place in the order of ``faces`` and with its orientation.

    Parameters
    ----------
    faces : (m, 3) int64
    face_edges : (m, 3) int64
        Edge of each face side (side k from corner k to corner k+1).
    mid_vertex : (e,) int64
        Midpoint vertex of each edge to split, -1 for the others; no face may have exactly two
        (:func:`red_green_closure`).

    Returns
    -------
    (m', 3) int64
    """
    mid = mid_vertex[face_edges]
    marked = mid >= 0
    count = marked.sum(axis=1)
    if (count == 2).any():
        raise ValueError("a face has two sides marked to split; close the marking first")
    pieces = np.choose(count, [1, 2, 0, 4])
    start = np.r_[0, np.cumsum(pieces)[:-1]]
    out = np.zeros((int(pieces.sum()), 3), np.int64)
    keep = count == 0
    out[start[keep]] = faces[keep]
    one = np.flatnonzero(count == 1)
    j = np.argmax(marked[one], axis=1)
    a, b, c = (faces[one, (j + k) % 3] for k in range(3))
    m = mid[one, j]
    out[start[one]] = np.stack([a, m, c], axis=1)
    out[start[one] + 1] = np.stack([m, b, c], axis=1)
    three = np.flatnonzero(count == 3)
    (a, b, c), (mab, mbc, mca) = faces[three].T, mid[three].T
    for k, tri in enumerate(((a, mab, mca), (mab, b, mbc), (mca, mbc, c), (mab, mbc, mca))):
        out[start[three] + k] = np.stack(tri, axis=1)
    return out


def unique_pairs(lo: np.ndarray, hi: np.ndarray):
    """Unique pairs ``(lo[i], hi[i])`` of a vertex and a few values each (its edges' other
    ends, its patches), like :func:`unique_rows` but by a counting sort on ``lo``, then a sort
    of each vertex's few ``hi``: a fifth of the time of one argsort of the pairs, which was a
    tenth of texturing a 400k-face mesh.

    Parameters
    ----------
    lo, hi : (h,) int
        ``lo`` non-negative.

    Returns
    -------
    pairs : (u, 2) int64
        Sorted unique pairs.
    first : (u,) int64
        Index of the first occurrence of each.
    inverse : (h,) int64
        Row of ``pairs`` for each input.
    """
    lo, hi = np.asarray(lo, np.int64), np.asarray(hi, np.int64)
    if len(lo) == 0:
        return np.zeros((0, 2), np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64)
    n = int(lo.max()) + 1
    start, slot = grouped(lo, n)
    return njit(_unique_pairs_kernel)(hi, start, slot, n)


def _unique_pairs_kernel(hi, start, slot, n):
    h = len(hi)
    pairs = np.zeros((h, 2), np.int64)
    first = np.zeros(h, np.int64)
    inverse = np.zeros(h, np.int64)
    key = hi[slot]  # gathered once: the sorts below then read it in order
    e = -1
    for v in range(n):
        s, t = start[v], start[v + 1]
        if t - s > 16:
            order = np.argsort(key[s:t], kind="mergesort")
            slot[s:t] = slot[s:t][order]
            key[s:t] = key[s:t][order]
        else:  # insertion sort: a vertex is the lower end of about three edges
            for j in range(s + 1, t):
                x, kx = slot[j], key[j]
                k = j - 1
                while k >= s and key[k] > kx:
                    slot[k + 1], key[k + 1] = slot[k], key[k]
                    k -= 1
                slot[k + 1], key[k + 1] = x, kx
        for j in range(s, t):
            if j == s or key[j] != key[j - 1]:
                e += 1
                pairs[e, 0] = v
                pairs[e, 1] = key[j]
                first[e] = slot[j]  # the sorts are stable: the group's lowest index
            inverse[slot[j]] = e
    return pairs[: e + 1].copy(), first[: e + 1].copy(), inverse


def index_of(keys: np.ndarray, queries: np.ndarray, *, presorted: bool = False) -> np.ndarray:
    """Position in ``keys`` of each of ``queries``, or -1 where it is not there.

    Parameters
    ----------
    keys : (k,) int
        Distinct keys.
    queries : (...) int
        Keys to look up, any shape.
    presorted : bool
        ``keys`` are sorted already (no sort is made).

    Returns
    -------
    (...) int64
        Shaped like ``queries``.
    """
    queries = np.asarray(queries)
    if len(keys) == 0:
        return np.full(queries.shape, -1, np.int64)
    order = None if presorted else np.argsort(keys)
    ordered = keys if order is None else keys[order]
    pos = np.minimum(np.searchsorted(ordered, queries), len(ordered) - 1)
    at = pos if order is None else order[pos]
    return np.where(ordered[pos] == queries, at, -1).astype(np.int64)


def grouped(keys: np.ndarray, n: int):
    """Indices of ``keys`` grouped by key, as a CSR layout: a stable counting sort.

    Parameters
    ----------
    keys : (k,) int
        In ``0 .. n-1``.
    n : int
        Number of groups.

    Returns
    -------
    ptr : (n + 1,) int64
        Group ``g`` is ``order[ptr[g]:ptr[g + 1]]``.
    order : (k,) int64
        The indices of ``keys``, by key, in increasing order within a key (what
        ``np.argsort(keys, kind="stable")`` gives, in a tenth of the time on millions).
    """
    return njit(_grouped_kernel)(np.asarray(keys, np.int64).ravel(), int(n))


def _grouped_kernel(keys, n):
    ptr = np.zeros(n + 1, np.int64)
    for i in range(len(keys)):
        ptr[keys[i] + 1] += 1
    for g in range(n):
        ptr[g + 1] += ptr[g]
    fill = ptr[:-1].copy()
    order = np.zeros(len(keys), np.int64)
    for i in range(len(keys)):
        order[fill[keys[i]]] = i
        fill[keys[i]] += 1
    return ptr, order


def csr_row_ids(ptr: np.ndarray) -> np.ndarray:
    """(k,) int64 the row of every entry of a CSR layout with offsets ``ptr`` ((r + 1,) int):
    the path of every path point, the group of every grouped index."""
    return np.repeat(np.arange(len(ptr) - 1), np.diff(ptr))


def csr_rows(ptr: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """(k,) int64 positions ``ptr[r]:ptr[r + 1]`` of every row ``r`` of ``rows`` ((q,) int),
    one row after another: the entries of those rows of a CSR layout with offsets ``ptr``."""
    start, count = ptr[rows], ptr[rows + 1] - ptr[rows]
    offset = np.repeat(start - np.r_[0, np.cumsum(count)[:-1]], count)
    return offset + np.arange(int(count.sum()))


def match_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(len(a),) int64 index of each row of ``a`` in ``b`` (both (., 2) int, rows of ``b``
    distinct), or -1."""
    n = int(max(a.max(initial=0), b.max(initial=0))) + 1
    return index_of(b[:, 0] * n + b[:, 1], a[:, 0] * n + a[:, 1])


def unique_rows(a: np.ndarray):
    """Unique rows of an integer array, like ``np.unique(a, axis=0, return_index=True,
    return_inverse=True)`` but through one argsort of packed keys (numpy's axis=0 path sorts a
    void view, which dominated mesh loading).

    Parameters
    ----------
    a : (n, c) int

    Returns
    -------
    uniq : (u, c)
        Sorted unique rows.
    first : (u,) int64
        Index in ``a`` of the first occurrence of each.
    inverse : (n,) int64
        Row of ``uniq`` for each row of ``a``.
    """
    a = np.asarray(a)
    if len(a) == 0:
        return a.copy(), np.zeros(0, np.int64), np.zeros(0, np.int64)
    key = _packed_keys(a)
    if key is None:  # rows too wide to pack: a lexsort, and compare whole rows
        order = np.lexsort(a.T[::-1])
        s = a[order]
        new = np.r_[True, (s[1:] != s[:-1]).any(axis=1)]
    else:  # the unstable argsort is 4x faster; ``first`` is taken as a minimum, so no matter
        order = np.argsort(key)
        k = key[order]
        new = np.r_[True, k[1:] != k[:-1]]
    group = np.cumsum(new) - 1
    inverse = np.zeros(len(a), np.int64)
    inverse[order] = group
    first = np.minimum.reduceat(order, np.flatnonzero(new)).astype(np.int64)
    return a[order[new]], first, inverse


def first_occurrence_rows(a: np.ndarray):
    """Equal rows of an integer array numbered in the order of their first occurrence, by a
    hash table (one pass: what ``unique_rows`` and a sort of its ``first`` give, without the
    sort of the rows, whose packed keys quantised coordinates overflow).

    Parameters
    ----------
    a : (n, c) int

    Returns
    -------
    labels : (n,) int64
        Group of each row, from 0, in the order of the groups' first rows.
    first : (u,) int64
        Index of the first row of each group, increasing.
    """
    a = np.ascontiguousarray(a, np.int64)
    if len(a) == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    return njit(_first_occurrence_kernel)(a)


def _first_occurrence_kernel(a):
    n, c = a.shape
    bits = 1
    while (1 << bits) < 2 * n:
        bits += 1
    mask = (1 << bits) - 1
    table = np.full(1 << bits, -1, np.int64)  # slot -> group
    labels = np.zeros(n, np.int64)
    first = np.zeros(n, np.int64)
    u = 0
    for i in range(n):
        h = np.uint64(0)
        for j in range(c):  # Fibonacci hashing of the row, column after column
            h = (h ^ np.uint64(a[i, j])) * np.uint64(0x9E3779B97F4A7C15)
        slot = np.int64(h >> np.uint64(64 - bits)) & mask
        while True:
            g = table[slot]
            if g < 0:
                table[slot] = u
                first[u] = i
                labels[i] = u
                u += 1
                break
            r = first[g]
            same = True
            for j in range(c):
                if a[r, j] != a[i, j]:
                    same = False
                    break
            if same:
                labels[i] = g
                break
            slot = (slot + 1) & mask
    return labels, first[:u].copy()


def _packed_keys(a: np.ndarray):
    """(n,) int64 keys ordering the rows of ``a`` lexicographically, or None when the rows do
    not fit in 62 bits (edges and faces fit; quantised coordinates may not)."""
    lo = a.min(axis=0).astype(np.int64)
    span = (a.max(axis=0).astype(np.int64) - lo + 1).astype(object)
    if int(np.prod(span)) >= 2**62:
        return None
    key = np.zeros(len(a), np.int64)
    for j in range(a.shape[1]):
        key = key * int(span[j]) + (a[:, j].astype(np.int64) - lo[j])
    return key
