"""Texture vertices collapsed where they crowd and added where they are sparse, next to
boundary loops (issue 2: thin parts of meshes with boundary).

The remesher keeps boundary vertices fixed and cannot collapse an edge into one, so a strip
narrower than L between two stretches of boundary (a jaw, a tail) keeps interior vertices with
short edges and slivers round them; the count calibration then lengthens every edge to bring the
count back, and the wide parts get edges of 1.4 L (docs/decisions.md, density). Rounds, among
the triangles with a corner on a boundary loop, of:

- collapsing each interior vertex with an edge under ``DensityOptions.short x L`` or a star triangle
  under 30 degrees into the neighbour that leaves the best minimum angle, where that raises
  the star's minimum angle or brings its edges nearer L and makes no edge over
  ``long x L`` (a strip then is a zigzag between its two sides);
- splitting each edge over ``long x L`` that is not a chord between two boundary
  vertices (that would put an interior vertex back into a strip) at its midpoint;

then regularising (flips, relaxation, boundary slides), until a round changes nothing. Holes
are left alone (see :func:`rebalanced_density`). Only
collapses that mend a triangle under 30 degrees may take the count below (1 -
``count_margin``) of ``area / (sqrt(3)/4 L^2)``, and splits stop at (1 + it). A round
whose relaxation folds a star round a limb is undone, and the rounds end. Each round's
regularisation is held to the band of ``band_rings`` rings along the outlines, which
keeps the step cheap on fine texture meshes.
"""

from __future__ import annotations

import numpy as np

from ...mesh.closest import closest_surface_points
from ...mesh.surface_point import surface_positions
from ...mesh.topology import edge_half_edges, edge_topology
from ...metrics.texture_mesh_quality import facing, triangle_angles_deg
from .conformal_relax import vertex_stars
from .draft import Draft
from .options import TextureMeshOptions
from .sideways import alive_star, collapse_move

_LOCAL = np.arange(12).reshape(4, 3)  # a split's four triangles, their corners laid out


def rebalanced_density(draft: Draft, length: float, regularise, hole_of,
                       options: TextureMeshOptions = TextureMeshOptions()) -> Draft:
    """Collapse crowded interior texture vertices and split long edges, in rounds.

    Parameters
    ----------
    draft : Draft
        On a component with boundary loops; its boundary vertices are never removed.
    length : float
        Target edge length ``L``.
    regularise : callable
        ``regularise(draft, band) -> Draft``, run after each round
        that changed something, ``band`` (k,) bool the vertices within ``band_rings``
        rings of an outline: only those need to move, and relaxing the whole of a fine texture
        mesh each round would cost more than the step itself.
    hole_of : callable
        ``hole_of(points (b, 3)) -> (b,) bool``: whether boundary points lie on a hole (the
        surface outside the loop). Only outlines are worked next to: the arcs round holes are
        sampled for the tiling (:mod:`~tritex.surface.texture_mesh.remesh`), and collapses
        next to small holes left crossing geodesics that the repair could not mend.
    options : TextureMeshOptions
        Its ``density``, and the poor angle and the facing bar of the steps.

    Returns
    -------
    Draft
        Vertices renumbered (the kept ones in order, the added ones after).
    """
    target = draft.part.area / (np.sqrt(3) / 4 * length * length)
    o = options.density
    margin = o.count_margin
    folds = _folded(draft)
    # Boundary vertices are neither removed nor added here, nor reordered, and slide along
    # their own loop: which of them lie on outlines is decided once.
    on_outline = ~hole_of(draft.positions[draft.on_boundary])

    def outline(on_b):
        out = on_b.copy()
        out[on_b] = on_outline
        return out

    for _ in range(o.rounds):
        before = draft
        room = int(max(len(draft.triangles) - (1 - margin) * target, 0) // 2)
        draft, collapsed = collapsed_crowded_vertices(draft, length, room,
                                                      outline(draft.on_boundary), options)
        room = int(max((1 + margin) * target - len(draft.triangles), 0) // 2)
        draft, split = split_long_texture_edges(draft, length, room, outline(draft.on_boundary),
                                                options)
        if not collapsed + split:
            break
        draft = regularise(draft, grown_rings(draft.triangles, outline(draft.on_boundary),
                                              o.band_rings))
        if _folded(draft) > folds:  # a relaxed star folded round a limb
            return before
    return draft


def grown_rings(triangles, seed, rings: int):
    """(k,) bool: ``seed`` (k,) bool grown by ``rings`` rings of triangles ``triangles``."""
    near = seed.copy()
    for _ in range(rings):
        near[triangles[near[triangles].any(axis=1)].ravel()] = True
    return near


def _folded(draft: Draft) -> int:
    """Texture triangles facing against the surface or at a right angle to it."""
    return int((facing(draft.positions, draft.triangles, draft.up) <= 0).sum())


def collapsed_crowded_vertices(draft: Draft, length: float, room: int, ends=None,
                               options: TextureMeshOptions = TextureMeshOptions()):
    """``(draft, n)``: ``draft`` with ``n`` crowded interior vertices collapsed into a
    neighbour (see the module docstring), at most one per star and at most ``room`` of those
    whose star has no triangle under 30 degrees, among the vertices of triangles with a corner
    among ``ends`` (k,) bool (the boundary vertices when not given)."""
    faces, bary, on_b = draft.host_face, draft.bary, draft.on_boundary
    x, up = draft.positions, draft.up
    triangles = np.array(draft.triangles, dtype=np.int64)
    start, star = vertex_stars(triangles, len(x))
    alive = np.ones(len(triangles), bool)
    keep = np.ones(len(x), bool)
    touched = np.zeros(len(x), bool)
    angle = triangle_angles_deg(x[triangles]).min(axis=1)
    for b in _crowded_first(x, triangles, on_b, on_b if ends is None else ends, angle, length,
                            options):
        if touched[b]:
            continue
        poor = angle[alive_star(start, star, alive, b)].min() < options.relax.poor_angle_deg
        if not poor and room <= 0:
            continue
        best = _best_collapse(x, triangles, up, on_b, (start, star, alive), angle, b, length,
                              options)
        if best is None:
            continue
        room -= not poor
        moved, rows, dead = best
        touched[np.unique(triangles[np.r_[moved, dead]])] = True
        triangles[moved] = rows
        alive[dead] = False
        keep[b] = False
    index = np.cumsum(keep) - 1
    return Draft(draft.part, faces[keep], bary[keep], index[triangles[alive]], on_b[keep]), \
        int((~keep).sum())


def _crowded_first(x, triangles, on_b, ends, angle, length, options):
    """Interior vertices of triangles with a corner among ``ends``, with an edge under
    ``short x L`` or a star triangle under 30 degrees, the most crowded (least of min
    angle / 60 and shortest edge / L) first."""
    tri_score = np.minimum(angle / 60.0, _edge_lengths(x, triangles).min(axis=1) / length)
    tri_score[(angle >= options.relax.poor_angle_deg)
              & (tri_score >= options.density.short)] = np.inf
    score = np.full(len(x), np.inf)
    np.minimum.at(score, triangles.ravel(), np.repeat(tri_score, 3))
    score[on_b | ~grown_rings(triangles, ends, 1)] = np.inf
    order = np.argsort(score, kind="stable")
    return order[np.isfinite(score[order])].tolist()


def _best_collapse(x, triangles, up, on_b, stars, angle, b, length, options):
    """The collapse of ``b`` (:func:`~tritex.surface.texture_mesh.sideways.collapse_move`) into the
    neighbour that leaves the largest minimum angle, among those that keep every edge under
    ``long x L``, the minimum angle at least min(what it was, 30 degrees), and raise it
    or bring the star's farthest edge from L nearer; None if there is none."""
    start, star, alive = stars
    tris = alive_star(start, star, alive, b)
    old_angle = angle[tris].min()
    old_off = np.abs(_edge_lengths(x, triangles[tris]) / length - 1.0).max()
    best, best_key = None, None
    for a in np.setdiff1d(np.unique(triangles[tris]), [b]).tolist():
        move = collapse_move(x, triangles, up, on_b, stars, a, b, options.sideways.fix_facing)
        if move is None:
            continue
        rows = move[1]
        lengths = _edge_lengths(x, rows) / length
        new_angle = triangle_angles_deg(x[rows]).min()
        new_off = np.abs(lengths - 1.0).max()
        if (lengths.max() >= options.density.long
                or new_angle < min(old_angle, options.relax.poor_angle_deg)
                or (new_angle <= old_angle and new_off >= old_off)):
            continue
        key = (new_angle, -new_off)
        if best_key is None or key > best_key:
            best, best_key = move, key
    return best


def split_long_texture_edges(draft: Draft, length: float, room: int, ends=None,
                             options: TextureMeshOptions = TextureMeshOptions()):
    """``(draft, n)``: ``draft`` with ``n`` (at most ``room``) edges over
    ``DensityOptions.long x L`` split at their midpoints on the surface, longest first, no
    triangle split twice, where the new triangles face the surface with a cosine over
    ``SidewaysOptions.fix_facing``. Only edges between vertices of triangles with a corner among
    ``ends`` (k,) bool (the boundary vertices when not given) are split, and not chords between
    two boundary vertices (that would put interior vertices back into a strip)."""
    part, faces, bary, triangles, on_b = (draft.part, draft.host_face, draft.bary, draft.triangles,
                                  draft.on_boundary)
    x = draft.positions
    edges, tri_edges = edge_topology(triangles)
    lengths = np.linalg.norm(x[edges[:, 0]] - x[edges[:, 1]], axis=1)
    half = edge_half_edges(tri_edges, len(edges))
    near = grown_rings(triangles, on_b if ends is None else ends, 1)[edges].all(axis=1)
    cand = np.flatnonzero((lengths > options.density.long * length) & (half[:, 1] >= 0) & near
                          & ~on_b[edges].all(axis=1))
    cand = cand[np.argsort(-lengths[cand], kind="stable")]
    if not len(cand) or room <= 0:
        return draft, 0
    mid_faces, mid_bary, _ = closest_surface_points(part, x[edges[cand]].mean(axis=1))
    mid = surface_positions(part, mid_faces, mid_bary)
    up = part.face_normals[faces]
    used = np.zeros(len(triangles), bool)
    dead, rows, kept = [], [], []
    for i, e in enumerate(cand.tolist()):
        pair = half[e] // 3
        if used[pair].any():
            continue
        k = len(x) + len(kept)
        new = _split_rows(triangles, pair, edges[e], k)
        # The four triangles alone, the new vertex at the midpoint.
        at = np.minimum(new, len(x) - 1)
        pts = np.where((new == k)[..., None], mid[i], x[at]).reshape(-1, 3)
        ups = np.where((new == k)[..., None], part.face_normals[mid_faces[i]], up[at])
        if (facing(pts, _LOCAL, ups.reshape(-1, 3)) <= options.sideways.fix_facing).any():
            continue
        used[pair] = True
        dead.extend(pair.tolist())
        rows.append(new)
        kept.append(i)
        if len(kept) == room:
            break
    if not kept:
        return draft, 0
    alive = np.ones(len(triangles), bool)
    alive[dead] = False
    return Draft(part, np.r_[faces, mid_faces[kept]], np.vstack([bary, mid_bary[kept]]),
                 np.vstack([triangles[alive], *rows]), np.r_[on_b, np.zeros(len(kept), bool)]), \
        len(kept)


def _split_rows(triangles, pair, edge, k):
    """(4, 3) int64: the two triangles ``pair`` on ``edge`` each split in two at new vertex
    ``k``, orientation kept."""
    a, b = int(edge[0]), int(edge[1])
    rows = []
    for t in pair.tolist():
        tri = triangles[t].tolist()
        j = next(i for i in range(3) if {tri[i], tri[(i + 1) % 3]} == {a, b})
        u, v, w = tri[j], tri[(j + 1) % 3], tri[(j + 2) % 3]
        rows += [[u, k, w], [k, v, w]]
    return np.asarray(rows, np.int64)


def _edge_lengths(x, rows):
    """(r, 3) float64 side lengths of triangles ``rows`` (r, 3) of points ``x``."""
    return np.linalg.norm(x[rows] - x[np.roll(rows, 1, axis=1)], axis=2)
