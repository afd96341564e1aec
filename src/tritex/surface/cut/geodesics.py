"""Geodesic edges: each texture edge as a polyline on the input surface (paper section 3.1,
step 2; shared/DESIGN.md section 1, step 3).

Interior texture edges are potpourri3d edge-flip geodesics on the input refined by
:func:`~tritex.surface.cut.insert_points.insert_points`. Their points come back as positions only;
each is matched to the refined vertex or edge it lies on by walking along the path, then
expressed on the *input* mesh: an input vertex, a texture vertex, or a point on an input edge.
Points on the refined edges inside an input face are dropped (the path is straight across a
flat face). Texture edges on the boundary of the texture mesh follow the input's boundary
loop instead, so no sliver of surface is left outside every patch.
"""

from __future__ import annotations

import multiprocessing as mp
import os
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numba import njit

from ... import tolerances as tol
from ...errors import ParameterError
from ...mesh import Mesh
from ...mesh.topology import (
    boundary_loops,
    csr_row_ids,
    csr_rows,
    edge_topology,
    face_components,
    grouped,
    index_of,
    match_rows,
    split_nonmanifold_vertices,
)
from .face_triangulation import EDGE, ExtraNodes, edge_faces
from .insert_points import Insertion
from .options import GeodesicOptions


@dataclass(frozen=True, eq=False)
class GeodesicPaths:
    """Every texture edge as a path of nodes on the input mesh.

    Node ``i < n`` is input vertex ``i``; node ``n + j`` is ``nodes[j]``: the texture vertices'
    extra nodes first (as in :class:`Insertion`), then the points where paths cross input edges.

    Attributes
    ----------
    ptr : (e+1,) int64
        Path of texture edge ``i`` is ``node[ptr[i]:ptr[i+1]]``, from ``edges[i, 0]`` to
        ``edges[i, 1]`` (``TextureMesh.edges``).
    node : (p,) int64
        Node of each path point.
    nodes : ExtraNodes
        The extra nodes (texture vertices off the input vertices, then crossing points).
    length : (e,) float64
        Length of each path on the surface.
    on_boundary : (e,) bool
        Texture edges that follow the input's boundary rather than a geodesic.
    """

    ptr: np.ndarray
    node: np.ndarray
    nodes: ExtraNodes
    length: np.ndarray
    on_boundary: np.ndarray

    def path(self, i: int) -> np.ndarray:
        """(q,) int64 nodes of texture edge ``i``'s path, from its first end to its second."""
        return self.node[self.ptr[i]:self.ptr[i + 1]]


@dataclass(frozen=True, eq=False)
class TracedBefore:
    """The paths of an earlier round, to take over for texture edges whose ends did not move.

    Attributes
    ----------
    paths : GeodesicPaths
        That round's paths.
    edges : (e0, 2) int64
        That round's texture edges (vertex pairs).
    vertex_of_texture : (k0,) int64
        That round's refined vertex of each texture vertex (``Insertion.vertex_of_texture``).
    n_texture_nodes : int
        That round's number of texture-vertex extra nodes (``len(Insertion.nodes.kind)``).
    moved : (k0,) bool
        Texture vertices of that round that have moved since (new ones are appended after).
    """

    paths: GeodesicPaths
    edges: np.ndarray
    vertex_of_texture: np.ndarray
    n_texture_nodes: int
    moved: np.ndarray


def geodesic_paths(mesh: Mesh, insertion: Insertion, texture_edges: np.ndarray,
                   boundary_edges: np.ndarray, left_of_edge: np.ndarray,
                   before: TracedBefore | None = None,
                   options: GeodesicOptions = GeodesicOptions()) -> GeodesicPaths:
    """Trace every texture edge on the input.

    Parameters
    ----------
    mesh : Mesh
        The input.
    insertion : Insertion
        The input refined with the texture vertices.
    texture_edges : (e, 2) int64
        Texture edges as texture vertex pairs (``TextureMesh.edges``).
    boundary_edges : (e,) bool
        Texture edges on the boundary of the texture mesh (one triangle).
    left_of_edge : (e,) bool
        For boundary edges: whether their triangle lies on the left of ``edges[i, 0] -> [i, 1]``.
    before : TracedBefore, optional
        An earlier round's paths: interior edges with both ends unmoved keep theirs.
    options : GeodesicOptions
        How the tracing is split into regions and processes.

    Returns
    -------
    GeodesicPaths
    """

    refined = Mesh(_unit_frame(insertion.vertices), insertion.faces)
    ends = insertion.vertex_of_texture[texture_edges]
    reused = _reusable(before, texture_edges, boundary_edges)
    trace = np.flatnonzero(~boundary_edges & (reused < 0))
    traced, kind, elem, s, err = _trace(refined, ends, trace, len(texture_edges),
                                        before is not None, options)
    worst = float(err.max()) if len(err) else 0.0
    if worst > tol.PATH_POINT_OFF_REL * refined.diagonal:
        raise RuntimeError(f"a geodesic path point lies {worst:g} off the refined mesh's edges")
    ptr = np.r_[0, np.cumsum(_path_counts(traced, trace, len(texture_edges)))]
    node_ptr, node, key = _to_input_nodes(mesh, insertion, refined, ptr, kind, elem, s)
    if before is not None:
        node_ptr, node, key = _take_over(before, reused, insertion, node_ptr, node, key,
                                         len(mesh.vertices))
    node, crossings = _number_crossings(node, key, len(mesh.vertices) + len(insertion.nodes.kind))
    node_ptr, node = _splice_boundary_paths(
        refined, insertion, node_ptr, node, ends, np.flatnonzero(boundary_edges), left_of_edge
    )
    all_nodes = _concat_nodes(insertion.nodes, crossings)
    pos = np.concatenate([mesh.vertices, all_nodes.positions(mesh)])
    seg = np.linalg.norm(pos[node[1:]] - pos[node[:-1]], axis=1)
    cum = np.r_[0.0, np.cumsum(seg)]
    length = cum[node_ptr[1:] - 1] - cum[node_ptr[:-1]]
    if not (np.array_equal(node[node_ptr[:-1]], ends[:, 0])
            and np.array_equal(node[node_ptr[1:] - 1], ends[:, 1])):
        raise RuntimeError("a geodesic path does not join the two ends of its texture edge")
    return GeodesicPaths(
        ptr=node_ptr, node=node, nodes=all_nodes, length=length,
        on_boundary=boundary_edges.copy(),
    )


def _unit_frame(vertices: np.ndarray) -> np.ndarray:
    """(v, 3) float64 ``vertices`` moved to the origin and scaled to a unit bounding-box
    diagonal: geometry-central's tolerances are absolute, and on a mesh far from the origin
    or a thousandth of a unit across its paths came out up to a tenth of an edge off it."""
    low = vertices.min(axis=0)
    size = float(np.linalg.norm(vertices.max(axis=0) - low))
    return (vertices - low) / (size if size > 0 else 1.0)


def _path_counts(traced, trace, n_edges):
    """(n_edges,) int64 points per path (0 for edges not traced, or not yet: None)."""
    counts = np.zeros(n_edges, np.int64)
    counts[trace] = [0 if p is None else len(p) for p in traced]
    return counts


def _recover_paths(refined: Mesh, traced, ends, trace, n_edges, skip=None):
    """:func:`_recover` of the paths ``traced`` of the texture edges ``trace`` (but ``skip``)."""
    done = [p for p in traced if p is not None]
    points = np.concatenate(done) if done else np.zeros((0, 3))
    ptr = np.r_[0, np.cumsum(_path_counts(traced, trace, n_edges))]
    return _recover(refined, points, ptr, ends[:, 0], trace if skip is None else trace[~skip])


def _trace(refined: Mesh, ends, trace, n_edges: int, repair_round: bool,
           options: GeodesicOptions):
    """Geodesic paths of the texture edges ``trace`` on ``refined``, and their recovery.

    A large mesh is traced region by region, a repair round on the faces around its few edges,
    a small mesh with one solver over all of it (:func:`_regions`); a path its region cannot
    hold or that reaches the region's rim is traced again around itself, then over the whole
    mesh.

    Returns
    -------
    traced : list of (q, 3) float64
        Path points of each edge of ``trace``.
    kind, elem, s, err
        From :func:`_recover`.
    """
    import potpourri3d as pp3d

    pairs = ends[trace]
    traced = _traced_in_regions(refined, pairs,
                                _regions(refined, pairs, repair_round, options), options.workers)
    missing = np.flatnonzero([p is None for p in traced])
    if not repair_round and 0 < len(missing) < len(traced):  # reached a region's rim
        again = _traced_in_regions(refined, pairs[missing],
                                   _regions(refined, pairs[missing], True, options),
                                   options.workers)
        for i, path in zip(missing.tolist(), again, strict=True):
            traced[i] = path
        missing = np.flatnonzero([p is None for p in traced])
    if len(missing):
        solver = pp3d.EdgeFlipGeodesicSolver(refined.vertices, refined.faces)
        for i in missing.tolist():
            traced[i] = _end_repeated(solver.find_geodesic_path(int(pairs[i, 0]),
                                                                int(pairs[i, 1])))
    for path, end in zip(traced, pairs[:, 1].tolist(), strict=True):
        path[-1] = refined.vertices[end]  # the copy :func:`_end_repeated` made, exactly there
    return (traced, *_recover_paths(refined, traced, ends, trace, len(ends)))


def _traced_in_regions(refined: Mesh, pairs: np.ndarray, regions, workers: int) -> list:
    """Path points of each row of ``pairs`` traced in its region (by up to ``workers``
    processes); None where there is none, the region was refused or the path reached the
    region's rim."""
    traced = [None] * len(pairs)
    for (sel, _), paths in zip(regions, _map_regions(refined, regions, pairs, workers),
                              strict=True):
        if paths is not None:
            for i, path in zip(sel.tolist(), paths, strict=True):
                traced[i] = path
    return traced


def _regions(refined: Mesh, pairs: np.ndarray, repair_round: bool, options: GeodesicOptions):
    """``(sel, used)`` per region: rows of ``pairs`` traced there and the refined faces it holds.

    In a repair round of at most ``local_max_edges`` edges, one region: the faces
    with a corner within ``region x |ab|`` of each edge's midpoint (a path of length
    ``l`` stays within ``l / 2`` of it, so this holds every path up to twice that long). Else,
    on a mesh of ``chunked_faces`` faces or more, about one region per
    ``chunk_faces`` faces (:func:`_cell_regions`). Otherwise none.
    """
    from scipy.spatial import cKDTree

    v, f = refined.vertices, refined.faces
    if len(pairs) == 0:
        return []
    if repair_round and len(pairs) <= options.local_max_edges:
        a, b = v[pairs[:, 0]], v[pairs[:, 1]]
        chord = np.linalg.norm(b - a, axis=1)
        near = np.zeros(len(v), bool)
        for idx in cKDTree(v).query_ball_point(0.5 * (a + b), options.region * chord):
            near[idx] = True
        return [(np.arange(len(pairs)), np.flatnonzero(near[f].any(axis=1)))]
    if len(f) < options.chunked_faces:
        return []
    return _cell_regions(refined, pairs, -(-len(f) // options.chunk_faces), options.cell_rings)


def _cell_regions(refined: Mesh, pairs: np.ndarray, k: int, rings: int):
    """``k`` regions of the edges ``pairs`` of a large mesh: the texture vertices split into
    ``k`` groups of nearby ones, each edge traced with its first end's group, on the faces with
    a corner closer to the group's vertices, or to those ``rings`` texture edges
    from them, than to any other texture vertex (a box round the group would also hold every
    limb passing through it)."""
    from scipy.spatial import cKDTree

    v, f = refined.vertices, refined.faces
    texture = np.unique(pairs)
    cell = cKDTree(v[texture]).query(v)[1]  # nearest texture vertex of every refined vertex
    a, b = np.searchsorted(texture, pairs[:, 0]), np.searchsorted(texture, pairs[:, 1])
    n = len(texture)
    ring = sp.coo_matrix((np.ones(2 * len(a) + n), (np.r_[a, b, np.arange(n)],
                                                    np.r_[b, a, np.arange(n)])), shape=(n, n))
    ring = ring.tocsr()
    # The faces with a corner in each cell, as rows of a CSR (each region gathers its cells'
    # rows instead of testing every face, once per region).
    ptr, order = grouped(cell[f], n)
    face_of = order // 3
    out = []
    for group in _boxes(v[texture], np.arange(n), k):
        mine = np.zeros(n, bool)
        mine[group] = True
        sel = np.flatnonzero(mine[a])
        reach = mine.astype(np.float64)
        for _ in range(rings):
            reach = ring @ reach
        used = np.zeros(len(f), bool)
        used[face_of[csr_rows(ptr, np.flatnonzero(reach > 0))]] = True
        out.append((sel, np.flatnonzero(used)))
    return [(sel, used) for sel, used in out if len(sel)]


def _boxes(points: np.ndarray, idx: np.ndarray, k: int) -> list[np.ndarray]:
    """``idx`` split into ``k`` groups of nearby ``points`` (recursive halving of the longest
    side of their bounding box, in proportion to ``k``)."""
    if k <= 1 or len(idx) <= 1:
        return [idx]
    p = points[idx]
    axis = int(np.argmax(p.max(axis=0) - p.min(axis=0)))
    order = idx[np.argsort(p[:, axis], kind="stable")]
    cut = len(idx) * (k // 2) // k
    return _boxes(points, order[:cut], k // 2) + _boxes(points, order[cut:], k - k // 2)


def _region_mesh(refined: Mesh, used: np.ndarray, pairs: np.ndarray):
    """The refined faces ``used`` as a mesh geometry-central takes, with the refined vertex
    pairs ``pairs`` (``(k, 2) int64``) in its numbering: -1 for a pair it cannot hold (an end
    missing, or the two ends in different pieces: geometry-central runs out of memory there).

    Returns
    -------
    vertices : (n', 3) float64
    faces : (m', 3) int64
        The faces, with a vertex per fan at a bow-tie.
    ends : (k, 2) int64
        ``pairs`` in that numbering, or -1.
    source : (n',) int64
        Refined vertex of each.
    """

    v = refined.vertices
    part = refined.faces[used]
    edges, face_edges = edge_topology(part)
    split, source = split_nonmanifold_vertices(part, face_edges, len(edges))
    local = np.full(len(v), len(source), np.int64)
    np.minimum.at(local, source, np.arange(len(source)))  # the first copy of each vertex
    local[local == len(source)] = -1
    ends = local[pairs]
    split_edges, split_face_edges = edge_topology(split)
    piece = np.zeros(len(source), np.int64)
    piece[split.ravel()] = np.repeat(face_components(split, split_face_edges, len(split_edges)), 3)
    ok = (ends >= 0).all(axis=1)
    ok[ok] = piece[ends[ok, 0]] == piece[ends[ok, 1]]
    return v[source], split, np.where(ok[:, None], ends, -1), source


def _paths_on(vertices, faces, ends):
    """Edge-flip geodesics between the vertex pairs ``ends`` (None for a pair of -1), or None
    if geometry-central refuses the mesh."""
    import potpourri3d as pp3d

    try:
        solver = pp3d.EdgeFlipGeodesicSolver(vertices, faces)
        return [_end_repeated(solver.find_geodesic_path(int(p), int(q))) if p >= 0 else None
                for p, q in ends.tolist()]
    except (RuntimeError, ValueError):
        return None


def _end_repeated(path: np.ndarray) -> np.ndarray:
    """(q + 1, 3) ``path`` with its last point twice. Recovery drops the copy where the end
    was matched to its vertex; where it was matched to an edge through the end (a sliver face
    with the end vertex on its far side), the copy, put exactly on the vertex by
    :func:`_trace`, reaches the vertex from there (potpourri3d's last point can lie slightly
    off it on slivers)."""
    return np.vstack([path, path[-1:]])


_SHARED_REFINED = None  # the refined mesh, for forked workers to read without a copy


def _region_paths(job):
    """The paths of one region ``job = (used, pairs)`` of the refined mesh, None for those it
    cannot hold or that reach its rim (an edge inside the refined mesh on the region's boundary,
    or its ends); None for all if geometry-central refuses it (run in worker processes too)."""
    used, pairs = job
    refined = _SHARED_REFINED
    vertices, faces, ends, source = _region_mesh(refined, used, pairs)
    paths = _paths_on(vertices, faces, ends)
    if paths is None:
        return None
    local = Mesh(vertices, faces)
    every = np.arange(len(paths))
    kind, elem, _, _ = _recover_paths(local, paths, ends, every, len(paths),
                                      skip=np.array([p is None for p in paths], bool))
    counts = _path_counts(paths, every, len(paths))
    rim_edge = local.edge_face_count == 1
    rim_edge[rim_edge] = _interior_refined_edges(refined, source[local.edges[rim_edge]])
    rim_vertex = np.zeros(len(vertices), bool)
    rim_vertex[local.edges[rim_edge].ravel()] = True
    hit = ((kind == 0) & rim_vertex[np.where(kind == 0, elem, 0)]) | (
        (kind == 1) & rim_edge[np.where(kind == 1, elem, 0)])
    touching = np.zeros(len(paths), bool)
    touching[np.repeat(every, counts)[hit]] = True
    return [None if t else p for p, t in zip(paths, touching.tolist(), strict=True)]


def _interior_refined_edges(refined: Mesh, pairs: np.ndarray) -> np.ndarray:
    """(k,) bool: whether each vertex pair is an edge of ``refined`` with two faces."""
    n = len(refined.vertices)
    pairs = np.sort(pairs, axis=1)
    at = index_of(refined.edges[:, 0] * n + refined.edges[:, 1], pairs[:, 0] * n + pairs[:, 1],
                  presorted=True)  # edges are sorted rows
    return (at >= 0) & (refined.edge_face_count[np.maximum(at, 0)] == 2)


def _map_regions(refined: Mesh, regions, pairs, workers: int):
    """:func:`_region_paths` of each region: in up to ``workers`` processes when there are
    several (the solver holds the GIL), in order, so the result does not depend on them.

    The workers are forked: spawned ones would run the caller's main module again, which a
    script without a ``__main__`` guard cannot take; they run numpy and geometry-central only.
    """

    global _SHARED_REFINED
    jobs = [(used, pairs[sel]) for sel, used in regions]
    workers = min(workers, os.cpu_count() or 1, len(jobs))
    _ = refined.edge_face_count  # with the face edges: computed once, before any fork
    _SHARED_REFINED = refined
    try:
        if workers <= 1 or mp.parent_process() is not None:  # a batch worker: no nested pool
            return [_region_paths(job) for job in jobs]
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(workers, mp_context=mp.get_context("fork")) as pool:
            return list(pool.map(_region_paths, jobs))
    finally:
        _SHARED_REFINED = None


def _concat_nodes(a: ExtraNodes, b: ExtraNodes) -> ExtraNodes:
    return ExtraNodes(
        kind=np.r_[a.kind, b.kind], element=np.r_[a.element, b.element],
        t=np.r_[a.t, b.t], bary=np.concatenate([a.bary, b.bary]),
    )


def _recover(refined: Mesh, points, ptr, starts, interior):
    """Match each path point to a refined vertex (kind 0) or edge (kind 1, parameter s)."""
    faces = refined.faces
    vf_ptr, order = grouped(faces, len(refined.vertices))
    vf_face = order // 3
    return _recover_kernel(
        refined.vertices, faces, refined.face_edges, refined.edges, edge_faces(refined),
        vf_ptr, vf_face,
        points, ptr, starts, interior, tol.PATH_POINT_REL * refined.diagonal,
    )


@njit(cache=True)
def _recover_kernel(V, F, FE, E, EF, vf_ptr, vf_face, P, ptr, starts, paths, vtol):
    n = len(P)
    kind = np.full(n, -1, np.int64)  # -1: a repeated point, dropped
    elem = np.zeros(n, np.int64)
    s = np.zeros(n)
    err = np.zeros(n)
    for p in paths:
        i0, i1 = ptr[p], ptr[p + 1]
        ck, cid = 0, starts[p]
        kind[i0], elem[i0] = 0, cid
        for i in range(i0 + 1, i1):
            x = P[i]
            best_vd, best_v = np.inf, -1
            best_ed, best_e, best_t = np.inf, -1, 0.0
            nf = vf_ptr[cid + 1] - vf_ptr[cid] if ck == 0 else 2
            for r in range(nf):
                f = vf_face[vf_ptr[cid] + r] if ck == 0 else EF[cid, r]
                if f < 0:
                    continue
                for j in range(3):
                    v = F[f, j]
                    d = np.sqrt(((x - V[v]) ** 2).sum())
                    if d < best_vd:
                        best_vd, best_v = d, v
                    e = FE[f, j]
                    if ck == 1 and e == cid:
                        continue
                    a, b = V[E[e, 0]], V[E[e, 1]]
                    ab = b - a
                    t = min(1.0, max(0.0, ((x - a) * ab).sum() / (ab * ab).sum()))
                    d = np.sqrt(((x - a - t * ab) ** 2).sum())
                    if d < best_ed:
                        best_ed, best_e, best_t = d, e, t
            if best_vd <= vtol:
                if ck == 0 and best_v == cid:
                    continue
                ck, cid = 0, best_v
                kind[i], elem[i], err[i] = 0, best_v, best_vd
            else:
                ck, cid = 1, best_e
                kind[i], elem[i], s[i], err[i] = 1, best_e, best_t, best_ed
    return kind, elem, s, err


def _to_input_nodes(mesh: Mesh, insertion: Insertion, refined: Mesh, ptr, kind, elem, s):
    """Express recovered points as input nodes: ``(node_ptr, node, key)``, crossing points of
    input edges as placeholders ``-1 - i`` for ``key[i]`` (input edge, parameter)."""
    split = insertion.split
    # Input edge under each refined edge (-1 inside an input face) and its ends' parameters.
    under = np.full(len(refined.edges), -1, np.int64)
    on = split.face_side >= 0
    fi, j = np.nonzero(on)
    input_edge = mesh.face_edges[split.face_source[fi], split.face_side[fi, j]]
    under[refined.face_edges[fi, j]] = input_edge
    keep = (kind == 0) | ((kind == 1) & (under[np.maximum(elem, 0)] >= 0))
    keep &= kind >= 0
    is_edge = keep & (kind == 1)
    e_ref = elem[is_edge]
    e_in = under[e_ref]
    ta = _param_on_edge(mesh, insertion, refined.edges[e_ref, 0], e_in)
    tb = _param_on_edge(mesh, insertion, refined.edges[e_ref, 1], e_in)
    t = ta + s[is_edge] * (tb - ta)
    node = elem.copy()
    node[is_edge] = -1 - np.arange(int(is_edge.sum()))
    path_id = csr_row_ids(ptr)
    node, path_id = node[keep], path_id[keep]
    node_ptr = np.r_[0, np.cumsum(np.bincount(path_id, minlength=len(ptr) - 1))]
    return node_ptr, node, np.c_[e_in.astype(np.float64), t]


def _number_crossings(node, key, first):
    """Number the crossing points (``node == -1 - i`` stands for ``key[i]``, an input edge and
    its parameter) from ``first`` on, one number per distinct point; ``(node, crossings)``."""
    uniq, inverse = np.unique(key, axis=0, return_inverse=True)
    node = node.copy()
    placeholder = node < 0
    node[placeholder] = first + inverse.ravel()[-1 - node[placeholder]]
    crossings = ExtraNodes(
        kind=np.full(len(uniq), EDGE, np.int8), element=uniq[:, 0].astype(np.int64),
        t=uniq[:, 1].copy(), bary=np.zeros((len(uniq), 3)),
    )
    return node, crossings


def _reusable(before: TracedBefore | None, texture_edges, boundary_edges) -> np.ndarray:
    """(e,) int64 the earlier round's index of each interior texture edge whose two ends did
    not move (its path is taken over), or -1."""
    out = np.full(len(texture_edges), -1, np.int64)
    if before is None:
        return out
    new = np.sort(texture_edges, axis=1)
    at = match_rows(new, np.sort(before.edges, axis=1))
    hit = (at >= 0) & ~boundary_edges & (new < len(before.moved)).all(axis=1)
    hit[hit] &= ~before.moved[new[hit]].any(axis=1)
    out[hit] = at[hit]
    return out


def _take_over(before: TracedBefore, reused, insertion, node_ptr, node, key, n):
    """Splice the earlier round's paths of the ``reused`` edges into the traced ones, their
    texture-vertex nodes renumbered for this round's insertion and their crossing points
    turned back into keys (placeholders after this round's)."""
    old = before.paths
    texture_of_node = np.full(n + before.n_texture_nodes, -1, np.int64)
    texture_of_node[before.vertex_of_texture] = np.arange(len(before.vertex_of_texture))
    take = np.flatnonzero(reused >= 0)
    src = reused[take]
    lengths = old.ptr[src + 1] - old.ptr[src]
    old_node = old.node[csr_rows(old.ptr, src)]
    mapped = old_node.copy()
    tex = (old_node >= n) & (old_node < n + before.n_texture_nodes)
    mapped[tex] = insertion.vertex_of_texture[texture_of_node[old_node[tex]]]
    cross = old_node >= n + before.n_texture_nodes
    c = old_node[cross] - n
    mapped[cross] = -1 - len(key) - np.arange(int(cross.sum()))
    key = np.concatenate([key, np.c_[old.nodes.element[c].astype(np.float64), old.nodes.t[c]]])
    counts = np.diff(node_ptr)
    counts[take] = lengths
    new_ptr = np.r_[0, np.cumsum(counts)]
    out = np.zeros(new_ptr[-1], np.int64)
    fresh = np.ones(len(counts), bool)
    fresh[take] = False
    fresh_at = np.repeat(new_ptr[:-1][fresh] - node_ptr[:-1][fresh], np.diff(node_ptr)[fresh])
    out[np.arange(len(node)) + fresh_at] = node
    out[csr_rows(new_ptr, take)] = mapped
    return new_ptr, out, key


def _param_on_edge(mesh: Mesh, insertion: Insertion, vertex, edge):
    """(k,) parameter along input ``edge`` of refined ``vertex`` lying on it."""
    n = len(mesh.vertices)
    extra = vertex >= n
    t = np.where(vertex == mesh.edges[edge, 0], 0.0, 1.0)
    t[extra] = insertion.nodes.t[vertex[extra] - n]
    return t


def _splice_boundary_paths(refined, insertion, ptr, node, ends, boundary, left_of_edge):
    """Insert the boundary-following paths of the boundary texture edges."""
    if len(boundary) == 0:
        return ptr, node
    loops = boundary_loops(refined.faces)
    where = {}
    for li, loop in enumerate(loops):
        for k, v in enumerate(loop.tolist()):
            where[v] = (li, k)
    pieces = []
    for e in boundary.tolist():
        a, b = int(ends[e, 0]), int(ends[e, 1])
        if not left_of_edge[e]:
            a, b = b, a
        if a not in where or b not in where or where[a][0] != where[b][0]:
            raise ParameterError(
                f"parameter 'texture_mesh' - boundary texture edge {e} joins texture vertices "
                "that are not on one boundary loop of the input; the texture mesh must conform "
                "to the input's boundary"
            )
        loop = loops[where[a][0]]
        ka, kb = where[a][1], where[b][1]
        run = np.r_[loop[ka:], loop[:ka]][: (kb - ka) % len(loop) + 1]
        pieces.append((e, run if left_of_edge[e] else run[::-1]))
    counts = np.diff(ptr)
    for e, run in pieces:
        counts[e] = len(run)
    chunks = [node[ptr[i]:ptr[i + 1]] for i in range(len(ptr) - 1)]
    for e, run in pieces:
        chunks[e] = run
    return np.r_[0, np.cumsum(counts)], np.concatenate(chunks)
