"""Local repair of a texture mesh whose geodesic edges do not tile the surface (issue 3).

Three moves, applied to the defective texture edges only (those crossing or touching another
geodesic, running through a texture vertex, or bounding a patch that is not a disk):

- a boundary texture vertex whose interior edge's geodesic runs along the input boundary
  before leaving it (the vertex sits behind a reflex boundary vertex: a scan's torn, sawtooth
  edge) slides along its boundary loop to the point where that geodesic leaves the boundary;
  the geodesic from there is the rest of the old one, and no longer shares the loop with the
  boundary edges' paths;
- a defective edge that is not intrinsically Delaunay (its two opposite angles, from the
  geodesic side lengths, sum past 180 degrees; an edge whose geodesic runs through the
  opposite corner has an angle of 180 there) is flipped to the other diagonal of its quad;
- when no such flip is left and defective edges lie on a thin part of a closed component (a
  finger or an ear thinner than a few L, where the triangles straddle the limb), the component
  is remeshed denser there (:func:`~tritex.surface.texture_mesh.remesh.refine_thin_parts_near`):
  splitting those edges is no cure, the halves still straddle the limb and the defects
  multiply with each bisection;
- otherwise the defective edges are bisected at their geodesic midpoints, with the triangles
  around them split red-green style: shorter edges follow the surface more closely.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ...mesh.surface_point import surface_positions
from ...mesh.topology import match_rows, red_green_closure, split_triangles
from ..cut.face_triangulation import EDGE, edge_faces
from ..cut.geodesics import GeodesicPaths
from ..cut.patches import left_triangles
from ..texture_mesh import refine_thin_parts_near
from ..texture_mesh.triangulation import TextureMesh, apart_from_vertices
from .options import SurfaceOptions


def repair_texture_mesh(tm: TextureMesh, paths: GeodesicPaths, bad_edges: np.ndarray,
                        visited: frozenset = frozenset(),
                        options: SurfaceOptions = SurfaceOptions()):
    """A texture mesh with boundary vertices slid, or defective edges flipped or bisected.

    Parameters
    ----------
    tm : TextureMesh
    paths : GeodesicPaths
        Its geodesic edges (their lengths give the triangles' intrinsic angles).
    bad_edges : (b,) int64
        Texture edges to repair (the defects the cut and the patch checks found).
    visited : frozenset of tuple
        ``(texture vertex, place)`` pairs of earlier rounds' slides (from the previous call).
        A vertex asked to slide back to a place it left (it sits at a slit's tip, where each
        side sees only its own lip) stays, and the boundary edge is split at the place
        instead. Also ``("edge", a, b)`` for edges flipped away or bisected in earlier rounds:
        no flip brings one back (a bisected edge's geodesic runs through its midpoint vertex,
        and bisecting it again would put a second vertex there).
    options : SurfaceOptions
        Its ``tiling.repair``, and the texture mesh's for a remesh of thin parts.

    Returns
    -------
    TextureMesh or None
        Same vertices first (new ones appended), new triangles; or, after a thin part was
        remeshed, new vertices and triangles (``refined_near`` has more rows); None when
        nothing is left to do (every defective edge to bisect is shorter than
        ``RepairOptions.min_bisect x L``).
    visited : frozenset of tuple
        ``visited`` with this round's slides, flips and bisections added (empty after a
        remesh).
    """
    o = options.tiling.repair
    vertex, node = _boundary_slides(tm, paths, bad_edges)
    faces, bary = _node_surface_points(tm.mesh, paths.nodes, node)
    apart = apart_from_vertices(tm, surface_positions(tm.mesh, faces, bary), vertex)
    vertex, node, faces, bary = vertex[apart], node[apart], faces[apart], bary[apart]
    target = [(v, _place(f, b)) for v, f, b in zip(vertex.tolist(), faces, bary, strict=True)]
    back = np.array([t in visited for t in target], bool)
    if back.any():
        split = _boundary_edge_holding(tm, paths, vertex[back], node[back])
        return _split_boundary_edges(tm, split, faces[back], bary[back]), visited
    moved = np.isin(tm.edges[bad_edges], vertex).any(axis=1)
    removed = {x for x in visited if x[0] == "edge"}
    triangles, flipped = _flip_non_delaunay(tm, paths.length, bad_edges[~moved], removed,
                                            o.flip_max_corner_deg)
    if len(vertex) or len(flipped):
        here = {(v, _place(tm.host_face[v], tm.bary[v])) for v in vertex.tolist()}
        here |= {("edge", *tm.edges[e].tolist()) for e in flipped.tolist()}
        new_faces, new_bary = tm.host_face.copy(), tm.bary.copy()
        new_faces[vertex], new_bary[vertex] = faces, bary
        return _with(tm, new_faces, new_bary, triangles, tm.on_boundary), visited | here
    refined = refine_thin_parts_near(tm, tm.positions[np.unique(tm.edges[bad_edges])],
                                     options.texture_mesh)
    if refined is not None:
        return refined, frozenset()
    sides = _longest_bad_sides(tm, paths.length, bad_edges)
    sides = sides[paths.length[sides] >= o.min_bisect * tm.edge_length]
    if len(sides) == 0:
        return None, visited
    new_tm, split = _bisect(tm, paths, triangles, sides, o.off_middle)
    return new_tm, visited | {("edge", *e) for e in split.tolist()}


def _longest_bad_sides(tm: TextureMesh, length: np.ndarray, bad_edges: np.ndarray):
    """(m,) int64 the longest defective side of each triangle with two or more defective sides
    (longest-edge bisection keeps the triangles' shape, where splitting every defective edge
    piles new vertices around one and its geodesics cross again), or all of ``bad_edges``
    where no triangle has two."""
    bad = np.zeros(len(tm.edges), bool)
    bad[bad_edges] = True
    te = tm.triangle_edges
    rows = np.flatnonzero(bad[te].sum(axis=1) >= 2)
    if len(rows) == 0:
        return bad_edges
    side_length = np.where(bad[te[rows]], length[te[rows]], -1.0)
    return np.unique(te[rows, np.argmax(side_length, axis=1)])


def _place(face, bary) -> tuple:
    """A hashable key of a surface point."""
    return (int(face), *np.round(bary, 12).tolist())


def _boundary_edge_holding(tm: TextureMesh, paths: GeodesicPaths, vertex, node) -> np.ndarray:
    """(m,) int64 the boundary texture edge at ``vertex[i]`` whose path runs through
    ``node[i]``."""
    out = []
    for v, x in zip(vertex.tolist(), node.tolist(), strict=True):
        at = np.flatnonzero(paths.on_boundary & (tm.edges == v).any(axis=1))
        out.append(next(int(e) for e in at if x in paths.path(e)[1:-1]))
    return np.asarray(out, np.int64)


def _boundary_slides(tm: TextureMesh, paths: GeodesicPaths, candidates: np.ndarray):
    """Boundary texture vertices to slide, and the path node each slides to.

    For each candidate interior edge with an end ``a`` on the input boundary, the last node of
    its path (counted from ``a``) that lies strictly inside one of ``a``'s two boundary edges'
    paths (on the loop between ``a`` and its neighbours there): the geodesic touches the loop
    there after hugging it, and the rest of it, a geodesic too, starts there. Where one vertex
    has several, the one farthest along its path wins.

    Returns
    -------
    vertex : (m,) int64
        Texture vertices to move (sorted).
    node : (m,) int64
        Path node each moves to (an input vertex or a point on a boundary edge).
    """
    loop_nodes = {}  # texture vertex -> inner nodes of its boundary edges' paths
    for e in np.flatnonzero(paths.on_boundary).tolist():
        inner = paths.path(e)[1:-1].tolist()
        for v in tm.edges[e].tolist():
            loop_nodes.setdefault(v, set()).update(inner)
    best = {}
    for e in candidates[~paths.on_boundary[candidates]].tolist():
        p = paths.path(e)
        for end, seq in ((int(tm.edges[e, 0]), p), (int(tm.edges[e, 1]), p[::-1])):
            arc = loop_nodes.get(end, set())
            hits = [k for k, x in enumerate(seq[1:-1].tolist(), 1) if x in arc]
            if hits and hits[-1] > best.get(end, (0, -1))[0]:
                best[end] = (hits[-1], int(seq[hits[-1]]))
    vertex = np.array(sorted(best), np.int64)
    return vertex, np.array([best[v][1] for v in vertex.tolist()], np.int64)


def _boundary_nodes(mesh, nodes) -> np.ndarray:
    """(n + k,) bool path nodes on the input boundary: input vertices on a loop, and extra
    nodes on a boundary edge."""
    n = len(mesh.vertices)
    out = np.zeros(n + len(nodes.kind), bool)
    for loop in mesh.boundary_loops:
        out[loop] = True
    on_edge = nodes.kind == EDGE
    out[n:][on_edge] = mesh.edge_face_count[nodes.element[on_edge]] == 1
    return out


def _node_surface_points(mesh, nodes, node: np.ndarray):
    """``(faces (m,) int64, bary (m, 3) float64)`` of path nodes that are input vertices or
    points on input edges."""
    n = len(mesh.vertices)
    faces = np.zeros(len(node), np.int64)
    bary = np.zeros((len(node), 3))
    ef = edge_faces(mesh)
    vf = np.zeros(n, np.int64)
    vf[mesh.faces.ravel()] = np.repeat(np.arange(len(mesh.faces)), 3)
    for i, x in enumerate(node.tolist()):
        if x < n:
            faces[i] = vf[x]
            bary[i, mesh.faces[vf[x]] == x] = 1.0
            continue
        e = int(nodes.element[x - n])
        if nodes.kind[x - n] != EDGE:
            raise ValueError(f"node {x} lies inside a face, not on an edge")
        faces[i] = ef[e, 0]
        t = nodes.t[x - n]
        corners = mesh.faces[faces[i]]
        bary[i, corners == mesh.edges[e, 0]] = 1.0 - t
        bary[i, corners == mesh.edges[e, 1]] = t
    return faces, bary


def _with(tm, faces, bary, triangles, on_boundary):
    """``tm`` with new vertices and triangles (what it says of refinements kept)."""
    return replace(tm, host_face=faces, bary=bary, triangles=triangles,
                   on_boundary=on_boundary)


def _flip_non_delaunay(tm: TextureMesh, length: np.ndarray, candidates: np.ndarray,
                       removed: frozenset, max_corner_deg: float):
    """Flip candidate edges whose opposite intrinsic angles sum past 180 degrees.

    Angles come from the geodesic lengths of the triangles' sides (law of cosines), so an edge
    whose geodesic runs through the opposite corner (angle 180) is always flipped. Worst
    first; only across a strictly convex quad (corners under ``max_corner_deg``: the new
    diagonal must not run through a corner); a triangle takes part in one flip per round; a
    flip that would duplicate an edge
    is skipped, and so is one that would bring back an edge in ``removed`` (``("edge", a, b)``
    with ``a < b``: flipped away in an earlier round, where flips went round in circles).
    Returns ``(triangles, flipped edges)``.
    """
    triangles = tm.triangles.copy()
    left = left_triangles(tm.triangles, tm.triangle_edges, tm.edges)
    angle = _corner_angles(length[tm.triangle_edges])  # (t, 3): angle at corner j
    inner = candidates[(left[candidates] >= 0).all(axis=1)]
    ta, tb = left[inner, 0], left[inner, 1]
    # Corner opposite side j is corner j + 2.
    ja = np.argmax(tm.triangle_edges[ta] == inner[:, None], axis=1)
    jb = np.argmax(tm.triangle_edges[tb] == inner[:, None], axis=1)
    opposite = angle[ta, (ja + 2) % 3] + angle[tb, (jb + 2) % 3]
    # The quad's angles at u and w: the new diagonal must pass strictly between them.
    convex = np.maximum(angle[ta, ja] + angle[tb, (jb + 1) % 3],
                        angle[ta, (ja + 1) % 3] + angle[tb, jb])
    convex = convex < np.deg2rad(max_corner_deg)
    order = np.argsort(-opposite, kind="stable")
    existing = {tuple(e) for e in tm.edges.tolist()}
    touched = np.zeros(len(triangles), bool)
    flipped = []
    for i in order.tolist():
        if opposite[i] <= np.pi or not convex[i] or touched[ta[i]] or touched[tb[i]]:
            continue
        u, w = tm.edges[inner[i]]
        x = int(tm.triangles[ta[i], (ja[i] + 2) % 3])
        y = int(tm.triangles[tb[i], (jb[i] + 2) % 3])
        new = (min(x, y), max(x, y))
        if x == y or new in existing or ("edge", *new) in removed:
            continue
        # ta = (u, w, x) counter-clockwise, tb = (w, u, y): the quad is u, y, w, x.
        triangles[ta[i]] = (u, y, x)
        triangles[tb[i]] = (y, w, x)
        touched[[ta[i], tb[i]]] = True
        existing.add((min(x, y), max(x, y)))
        flipped.append(int(inner[i]))
    return triangles, np.asarray(flipped, np.int64)


def _corner_angles(sides: np.ndarray) -> np.ndarray:
    """(t, 3) float64 angle at corner j of triangles with side lengths ``sides[:, j]``
    (side j from corner j to j+1); the corner is between sides j and j-1."""
    a = sides
    out = np.zeros_like(a)
    for j in range(3):
        adj1, adj2, opp = a[:, j], a[:, (j + 2) % 3], a[:, (j + 1) % 3]
        cos = (adj1**2 + adj2**2 - opp**2) / (2 * adj1 * adj2)
        out[:, j] = np.arccos(np.clip(cos, -1.0, 1.0))
    return out


def _split_boundary_edges(tm: TextureMesh, edges: np.ndarray, faces: np.ndarray,
                          bary: np.ndarray) -> TextureMesh:
    """Split boundary edges ``edges`` at surface points ``(faces, bary)``, and their one
    triangle in two; a triangle with two such edges takes the first this round."""
    left = left_triangles(tm.triangles, tm.triangle_edges, tm.edges).max(axis=1)
    _, first = np.unique(left[edges], return_index=True)
    first = np.sort(first)
    edges = edges[first]
    mid_vertex = np.full(len(tm.edges), -1, np.int64)
    mid_vertex[edges] = len(tm.host_face) + np.arange(len(edges))
    return _with(
        tm, np.r_[tm.host_face, faces[first]], np.concatenate([tm.bary, bary[first]]),
        split_triangles(tm.triangles, tm.triangle_edges, mid_vertex),
        np.r_[tm.on_boundary, np.ones(len(edges), bool)],
    )


def _bisect(tm: TextureMesh, paths: GeodesicPaths, triangles: np.ndarray, edges_to_split,
            off_middle: tuple):
    """Split the given edges at their geodesic midpoints, closing red-green style; where a
    midpoint falls on a vertex, at the fractions ``off_middle`` instead.

    Returns ``(texture mesh, (s, 2) int64 the edges split, rows sorted)``.
    """
    import igl

    # Edges of the (possibly flipped) triangles, and the closure of the marked set.
    directed = triangles[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    edges, inverse = np.unique(np.sort(directed, axis=1), axis=0, return_inverse=True)
    tri_edges = inverse.reshape(-1, 3)
    old_index = match_rows(edges, tm.edges)
    split = np.flatnonzero(red_green_closure(np.isin(old_index, edges_to_split), tri_edges))
    # Midpoints: halfway along the old edge's geodesic (new edges from flips: the chord).
    mesh = tm.mesh
    positions = tm.positions
    mid = 0.5 * (positions[edges[split, 0]] + positions[edges[split, 1]])
    has_path = old_index[split] >= 0
    pos = _node_positions(mesh, paths)
    mid[has_path] = [_path_point(pos, paths.path(e)) for e in old_index[split][has_path]]
    # A midpoint on a texture vertex (the geodesic of an edge flipped back runs through the
    # vertex that bisected it) or on another midpoint would make two vertices one: split there
    # off the middle instead.
    for frac in off_middle:
        near = np.flatnonzero(has_path & ~apart_from_vertices(tm, mid, np.zeros(0, np.int64)))
        if not len(near):
            break
        mid[near] = [_path_point(pos, paths.path(e), frac) for e in old_index[split][near]]
    _, face, closest = igl.point_mesh_squared_distance(mid, mesh.vertices, mesh.faces)
    c = mesh.vertices[mesh.faces[face]]
    bary = np.asarray(igl.barycentric_coordinates(closest, c[:, 0], c[:, 1], c[:, 2]))
    bary = np.clip(bary, 0.0, None)
    bary /= bary.sum(axis=1, keepdims=True)
    face = face.astype(np.int64)
    k = len(tm.host_face)
    mid_vertex = np.full(len(edges), -1, np.int64)
    mid_vertex[split] = k + np.arange(len(split))
    boundary_edge = np.bincount(tri_edges.ravel(), minlength=len(edges)) == 1
    new_triangles = split_triangles(triangles, tri_edges, mid_vertex)
    return _with(
        tm, np.r_[tm.host_face, face], np.concatenate([tm.bary, bary]),
        new_triangles, np.r_[tm.on_boundary, boundary_edge[split]],
    ), edges[split]


def _node_positions(mesh, paths: GeodesicPaths):
    return np.concatenate([mesh.vertices, paths.nodes.positions(mesh)])


def _path_point(pos, path, frac: float = 0.5):
    """(3,) float64 the point at ``frac`` of the polyline ``pos[path]``'s length."""
    p = pos[path]
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    cum = np.r_[0.0, np.cumsum(seg)]
    at = frac * cum[-1]
    i = min(int(np.searchsorted(cum, at)) - 1, len(seg) - 1)
    i = max(i, 0)
    a = (at - cum[i]) / seg[i] if seg[i] > 0 else 0.0
    return p[i] + a * (p[i + 1] - p[i])
