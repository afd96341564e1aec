"""Texture triangles laid sideways across a limb thinner than L, collapsed or split away.

At the tip of a finger or an ear thinner than the scale, the remesher can leave a triangle whose
three corners sit on different sides of the limb: its normal is at right angles to the surface
under its corners, or against it (issue 2 asks every triangle to face along the surface). Flips
do not help, its neighbours straddle the limb too. Three moves, the first that works:

- collapse one of its edges (the shortest allowed), which removes it and its neighbour across
  that edge (the star around the kept vertex then follows the finger);
- flip one of its edges (the longest whose two new triangles face along the surface): a
  triangle on three vertices of a small hole, none of which may be collapsed, spans the hole
  where its middle vertex dents in;
- split it in three toward the tip it cuts off (the input vertex farthest from it among those
  closest to it, within ``SIDEWAYS_TIP_REACH x`` its mean edge: a split at a far tip itself
  leaves three long edges).

Cases and figures: docs/decisions.md, sideways triangles.
"""

from __future__ import annotations

import numpy as np

from ...metrics.texture_mesh_quality import facing
from .conformal_relax import vertex_stars
from .draft import Draft
from .options import SidewaysOptions


def fix_sideways_triangles(draft: Draft,
                           options: SidewaysOptions = SidewaysOptions()) -> Draft:
    """Collapse, flip or split every texture triangle facing the surface at a right angle or
    against it, where the triangles that result all face along the surface (with a cosine over
    ``fix_facing`` for a collapse or a split, over 0 for a flip, which the
    regularisation after it then evens out); a triangle no move fixes stays.

    Parameters
    ----------
    draft : Draft
        Its boundary vertices are never removed.
    options : SidewaysOptions

    Returns
    -------
    Draft
        With the vertices collapsed away removed and the tip vertices appended, renumbered.
    """
    part, faces, bary, on_b = draft.part, draft.host_face, draft.bary, draft.on_boundary
    x, up = draft.positions, draft.up
    triangles = np.array(draft.triangles, dtype=np.int64)
    keep = np.ones(len(x), bool)
    alive = np.ones(len(triangles), bool)
    start, star = vertex_stars(triangles, len(x))
    touched = np.zeros(len(x), bool)
    splits = []
    for t in np.flatnonzero(facing(x, triangles, up) <= 0):
        if touched[triangles[t]].any():
            continue  # its neighbourhood changed: judged again on the next call
        for a, b in _edges_shortest_first(x, triangles[t]):
            move = collapse_move(x, triangles, up, on_b, (start, star, alive), a, b,
                                 options.fix_facing)
            if move is None:
                continue
            moved, rows, dead = move
            touched[np.unique(triangles[np.r_[moved, dead]])] = True
            triangles[moved] = rows
            alive[dead] = False
            keep[b] = False
            break
        else:
            flip = _flip_move(x, triangles, up, start, star, alive, t)
            if flip is not None:
                pair, rows = flip
                triangles[pair] = rows
            else:
                splits.append(t)
            touched[triangles[t]] = True
    new_faces, new_bary, rows = _tip_splits(part, x, triangles, up, alive,
                                            np.asarray(splits, np.int64), options)
    alive[np.asarray(splits, np.int64)[np.isin(splits, rows[:, 3])]] = False
    index = np.r_[np.cumsum(keep) - 1, keep.sum() + np.arange(len(new_faces))]
    triangles = np.vstack([triangles[alive], rows[:, :3]])
    return Draft(part, np.r_[faces[keep], new_faces], np.concatenate([bary[keep], new_bary]),
                 index[triangles], np.r_[on_b[keep], np.zeros(len(new_faces), bool)])


def _flip_move(x, triangles, up, start, star, alive, t):
    """``(the two triangles, their new rows)`` for flipping the longest edge of triangle ``t``
    that has a triangle across it, where the two new triangles face along the surface; or
    None. A triangle on three vertices of one small hole (a few L round) spans the hole
    where its middle vertex dents in: no vertex of it may be collapsed,
    and flipping its chord joins the dent to the surface beyond."""
    tri = triangles[t]
    for j in np.argsort(-np.linalg.norm(x[np.roll(tri, -1)] - x[tri], axis=1)):
        a, b, c = tri[j], tri[(j + 1) % 3], tri[(j + 2) % 3]
        across = set(alive_star(start, star, alive, a).tolist()) & set(
            alive_star(start, star, alive, b).tolist()) - {int(t)}
        if len(across) != 1:
            continue
        other = across.pop()
        d = int(np.setdiff1d(triangles[other], [a, b])[0])
        ring_c = triangles[alive_star(start, star, alive, c)].ravel()
        if d in ring_c:
            continue  # c and d already joined: the flip would double that edge
        rows = np.array([[a, d, c], [d, b, c]], np.int64)
        if (facing(x, rows, up) > 0).all():
            return np.array([t, other]), rows
    return None


def _tip_splits(part, x, triangles, up, alive, tris, options: SidewaysOptions):
    """The tip of each triangle of ``tris`` as a surface point, and the rows splitting it there:
    ``(faces (s,), bary (s, 3), rows (3s, 4))``, each row three corners (the ``i``-th tip
    numbered ``len(x) + i``) and the triangle it replaces; triangles whose split would not face
    along the surface are left out. The tip is the input vertex farthest from the triangle
    among those nearest to it (of the ``alive`` (t,) bool triangles) and within
    ``tip_reach`` times its mean edge."""
    import igl

    faces, bary, rows = [], [], []
    if len(tris):
        live = np.flatnonzero(alive)
        d2, nearest, _ = igl.point_mesh_squared_distance(part.vertices, x, triangles[live])
        nearest = live[nearest]
    for t in tris.tolist():
        sides = np.linalg.norm(x[triangles[t]] - x[np.roll(triangles[t], 1)], axis=1)
        reach = (options.tip_reach * sides.mean()) ** 2
        mine = np.flatnonzero((nearest == t) & (d2 <= reach))
        if not len(mine):
            continue
        v = int(mine[np.argmax(d2[mine])])
        face = int(np.flatnonzero((part.faces == v).any(axis=1))[0])
        pos = np.vstack([x[triangles[t]], part.vertices[v]])
        ups = np.vstack([up[triangles[t]], part.face_normals[face]])
        if (facing(pos, _FAN, ups) <= options.fix_facing).any():
            continue
        tip = len(x) + len(faces)
        corners = np.where(_FAN == 3, tip, triangles[t][np.minimum(_FAN, 2)])
        rows.append(np.c_[corners, np.full(3, t)])
        faces.append(face)
        bary.append((part.faces[face] == v).astype(np.float64))
    if not faces:
        return np.zeros(0, np.int64), np.zeros((0, 3)), np.zeros((0, 4), np.int64)
    return np.asarray(faces, np.int64), np.asarray(bary), np.vstack(rows)


_FAN = np.array([[0, 1, 3], [1, 2, 3], [2, 0, 3]])  # a triangle split at a fourth point


def _edges_shortest_first(x, tri):
    """``(kept, removed)`` vertex pairs of the triangle's edges, both ways, shortest first."""
    pairs = [(tri[j], tri[(j + 1) % 3]) for j in range(3)]
    pairs.sort(key=lambda p: float(np.linalg.norm(x[p[0]] - x[p[1]])))
    return [q for a, b in pairs for q in ((a, b), (b, a))]


def collapse_move(x, triangles, up, on_b, stars, a, b, fix_facing: float):
    """``(moved triangles, their new rows, deleted triangles)`` for collapsing ``b`` onto
    ``a``, or None if that is not allowed (the link condition, or a new triangle facing the
    surface with a cosine at most ``fix_facing``); ``stars`` is ``(start, star, alive)``."""
    start, star, alive = stars
    if on_b[b]:
        return None
    # Sets, not numpy's set routines: stars are a handful of triangles (4x faster).
    star_a = alive_star(start, star, alive, a)
    star_b = alive_star(start, star, alive, b)
    around_b = set(star_b.tolist())
    shared = set(star_a.tolist()) & around_b
    if len(shared) != 2:
        return None
    ring_a = set(triangles[star_a].ravel().tolist()) - {a}
    ring_b = set(triangles[star_b].ravel().tolist()) - {b}
    opposite = set(triangles[sorted(shared)].ravel().tolist()) - {a, b}
    if len(ring_a & ring_b) != len(opposite):  # link condition
        return None
    moved = np.array(sorted(around_b - shared), np.int64)
    shared = np.array(sorted(shared), np.int64)
    rows = np.where(triangles[moved] == b, a, triangles[moved])
    if (facing(x, rows, up) <= fix_facing).any():
        return None
    return moved, rows, shared


def alive_star(start, star, alive, v):
    tris = star[start[v]:start[v + 1]] // 3
    return tris[alive[tris]]
