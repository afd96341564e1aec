"""Edge lengths evened out where their spread is over issue 2's figure (edge CV <= 0.15): the
vertex positions settled against the CV, and on small components a search over the
connectivity too.

On a flat strip a few L wide the remesh, the density step and the conformal relaxation leave
the CV over the bar, and minimising it over the positions alone stops short: the connectivity
holds it there (one row of interior vertices along the strip, long diagonals). So a greedy
search over the connectivity too -- flip, split or collapse an edge far from the mean length,
settle the positions round it, keep the move if the objective fell -- follows the settle
(docs/decisions.md, edge spread).

The objective is the squared edge CV plus penalties (weight ``penalty``) on corner
angles under ``angle_deg``, on triangles with less than ``min_area`` x L^2 of
area along the surface normal (turned against it), on boundary edges under ``hole_edge_min`` x
L, and on boundary edges whose arc along the outline is over ``max_arc_ratio`` x their
chord, or over what it was (sliding vertices otherwise walk off a tip and cut it off).
Interior vertices move in their tangent planes, boundary ones by arc length along the input
boundary. L-BFGS (:func:`_lbfgs`, numba) takes ``iterations`` steps at a time, and the
vertices are put back onto the surface after each: long runs in the tangent planes land worse
once projected onto a curved surface. A move is judged by the whole mesh's CV (the edges it does
not touch enter by their sums) and kept only if the count stays within
``count_margin`` of ``area / (sqrt(3)/4 L^2)`` (or comes nearer it), the topology is
kept, and no figure gets worse (:meth:`_Search._valid`).

The search is quadratic in the size (every move is judged on the whole mesh), so components of
more than ``max_triangles`` triangles are only settled, which brings them under the bar
at a small fraction of the search's time.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ...mesh.closest import closest_surface_points
from ...mesh.surface_point import surface_positions
from ...mesh.topology import boundary_loops, edge_topology, unique_rows
from ...metrics.texture_mesh_quality import triangle_angles_deg
from .boundary_slide import BoundaryPath
from .conformal_relax import tangent_frames
from .density import grown_rings
from .draft import Draft
from .options import TextureMeshOptions


def evened_edge_lengths(draft: Draft, length: float,
                        options: TextureMeshOptions = TextureMeshOptions()) -> Draft:
    """``draft`` with its edge-length spread lowered where its edge CV is over ``SpreadOptions.cv``:
    positions settled, and with at most ``max_triangles`` triangles the connectivity
    searched too; else as given.

    Parameters
    ----------
    draft : Draft
    length : float
        Target edge length ``L``.
    options : TextureMeshOptions
        Its ``spread``, and the bars the result must keep.

    Returns
    -------
    Draft
        After the search, renumbered; ``draft`` itself when the search found nothing better.
    """
    x = draft.positions
    if edge_cv(x, draft.triangles) <= options.spread.cv:
        return draft
    search = _Search(draft.part, x, draft.host_face, np.asarray(draft.triangles, np.int64),
                     draft.on_boundary, length, options)
    if not search.run():
        return draft
    f, b, _ = closest_surface_points(draft.part, search.x)
    return Draft(draft.part, f, b, search.triangles, search.on_b)


def edge_cv(x: np.ndarray, triangles: np.ndarray) -> float:
    """Coefficient of variation (std / mean) of the lengths of the edges of triangles ``triangles``
    (t, 3) int64 on vertices ``x`` (k, 3) float64."""
    e = edge_topology(triangles)[0]
    d = np.linalg.norm(x[e[:, 0]] - x[e[:, 1]], axis=1)
    return float(d.std() / d.mean())


class _Loops:
    """The input's boundary loops as segments with arc-length positions (the arrays of
    :class:`~tritex.surface.texture_mesh.boundary_slide.BoundaryPath`; empty on a closed
    component)."""

    def __init__(self, part, options):
        self.path = BoundaryPath(part, options=options) if part.boundary_loops else None
        names = ("a", "b", "seg_len", "seg_arc", "loop_len", "size", "first")
        # the path's dtypes, so that the kernels compiled for it serve closed components too
        empty = (np.zeros((0, 3)),) * 2 + (np.zeros(0),) * 3 + (np.zeros(0, np.int64),) * 2
        for name, blank in zip(names, empty, strict=True):
            setattr(self, name, blank if self.path is None else getattr(self.path, name))

    def locate(self, p):
        """For points ``p`` (b, 3) near the boundary: the first segment of the loop they are
        nearest (b,) int64, the arc length from its start (b,) and the boundary points there
        (b, 3)."""
        seg, along = self.path.locate(p)
        return self.first[seg], self.seg_arc[seg] + along, self.path.points(seg, along)


class _Search:
    """The state of the search, changed in place by :meth:`run`: vertex positions ``x``
    (k, 3), triangles ``triangles`` (t, 3), ``on_b`` (k,), the input face under each vertex
    ``under`` (k,), and for boundary vertices their loop's first segment ``first`` (k,) (-1
    inside) and arc length ``arc`` (k,) along it."""

    _FIELDS = ("x", "triangles", "on_b", "under", "first", "arc")

    def __init__(self, part, x, under, triangles, on_b, length, options):
        self.part, self.length, self.options = part, length, options
        self.loops = _Loops(part, self.options.slides)
        self.ideal = part.area / (np.sqrt(3) / 4 * length * length)
        self.x, self.under, self.triangles, self.on_b = x.copy(), under, triangles, on_b.copy()
        self.first = np.full(len(x), -1)
        self.arc = np.zeros(len(x))
        if on_b.any():
            self.first[on_b], self.arc[on_b], _ = self.loops.locate(x[on_b])
        self.euler = _euler(triangles, len(x))
        self.n_loops = len(boundary_loops(triangles))
        self.arc_allowance = self.arc_excess() + self.options.spread.arc_slack

    def state(self):
        return tuple(getattr(self, f) for f in self._FIELDS)

    def restore(self, state):
        for f, v in zip(self._FIELDS, state, strict=True):
            setattr(self, f, v)

    # -- objective -------------------------------------------------------------------------
    def _frame(self, free, whole=False):
        """Parameters and their maps for the vertices ``free`` (k,) bool (interior ones move in
        their tangent planes, boundary ones by arc length), and the edges and triangles they
        touch (all of them when ``whole``); the other edges enter the CV by their sums."""
        x, on_b, triangles = self.x, self.on_b, self.triangles
        inner = np.flatnonzero(free & ~on_b)
        rim = np.flatnonzero(free & on_b)
        e1, e2 = tangent_frames(self.part.face_normals[self.under[inner]])
        ends, side = edge_topology(triangles)
        rim_edges = ends[np.bincount(side.ravel(), minlength=len(ends)) == 1]
        if not whole:
            triangles = triangles[free[triangles].any(axis=1)]
            rim_edges = rim_edges[free[rim_edges].any(axis=1)]
        local = free[ends].any(axis=1) | whole
        fixed = np.linalg.norm(x[ends[~local, 0]] - x[ends[~local, 1]], axis=1)
        up = self.part.face_normals[self.under][triangles].sum(axis=1)
        up /= np.maximum(np.linalg.norm(up, axis=1, keepdims=True), 1e-300)
        slot = np.full(len(x), -1)
        slot[rim] = np.arange(len(rim))
        fr = dict(inner=inner, rim=rim, e=(e1, e2), base=x[inner].copy(), first=self.first[rim],
                  t0=self.arc[rim], ends=ends[local], triangles=triangles, up=up,
                  rim_edges=rim_edges, slot=slot,
                  sums=np.array([fixed.sum(), (fixed * fixed).sum(), len(ends)]))
        fr["arc_limit"] = np.maximum(self._arc_ratios(fr), self.options.slides.max_arc_ratio)
        return fr

    def _arc_ratios(self, fr):
        """(r,) float64 arc length along the outline over chord, of the boundary edges
        ``fr["rim_edges"]``."""
        i, j = fr["rim_edges"][:, 0], fr["rim_edges"][:, 1]
        ll = self.loops.loop_len[self.first[i]]
        arc = np.abs(np.mod(self.arc[j] - self.arc[i] + ll / 2, ll) - ll / 2)
        return arc / np.maximum(np.linalg.norm(self.x[j] - self.x[i], axis=1), 1e-300)

    def arc_excess(self, fr=None) -> float:
        """Sum over the boundary edges (of frame ``fr``, a whole one when not given) of their
        arc-over-chord ratio beyond ``max_arc_ratio``: it grows where an edge cuts off a
        tip."""
        ratio = self._arc_ratios(self._frame(self.on_b, whole=True) if fr is None else fr)
        return float(np.maximum(0.0, ratio - self.options.slides.max_arc_ratio).sum())

    def _args(self, fr):
        """The objective's arguments: the ``frame`` (positions, inner vertices, their bases and
        tangent axes), the boundary ``path`` (rim vertices, their loops and start arcs, the
        loops' segments), the ``shape`` (edges, triangles, normals, rim edges and arcs) and the
        ``weights`` (L, penalty weight, least angle's cosine, least area, least rim edge)."""
        p = self.loops
        frame = (self.x, fr["inner"], fr["base"], fr["e"][0], fr["e"][1])
        path = (fr["rim"], fr["first"], fr["t0"], p.a, p.b, p.seg_len, p.seg_arc, p.size,
                p.loop_len)
        shape = (fr["ends"], fr["sums"], fr["triangles"], fr["up"], fr["rim_edges"], fr["slot"],
                 self.arc, self.first, fr["arc_limit"])
        o = self.options
        weights = (float(self.length), float(o.spread.penalty),
                   float(np.cos(np.radians(o.spread.angle_deg))), float(o.spread.min_area),
                   float(o.boundary.hole_edge_min))
        return frame, path, shape, weights

    def settle(self, free, iterations):
        """Minimise the objective over the vertices ``free`` (k,) bool, put the interior ones
        back onto the surface; returns the objective there."""
        fr = self._frame(free)
        args = self._args(fr)
        z = _lbfgs(np.zeros(len(fr["rim"]) + 2 * len(fr["inner"])), iterations, args)
        x = _positions(z, args[0], args[1])
        inner, rim = fr["inner"], fr["rim"]
        moved = np.concatenate([inner, rim])
        if len(moved):
            f, b, _ = closest_surface_points(self.part, x[moved])
            x[inner] = surface_positions(self.part, f[:len(inner)], b[:len(inner)])
            self.under = self.under.copy()
            self.under[moved] = f
        self.arc = self.arc.copy()
        self.arc[rim] = np.mod(fr["t0"] + z[:len(rim)], self.loops.loop_len[fr["first"]])
        self.x = x
        return self.value()

    def settle_whole(self) -> float:
        """Settle every vertex, in up to ``settle_rounds`` rounds of at most
        ``iterations`` steps while they lower the objective; returns it. A vertex moved
        in its tangent plane and put back onto a curved surface can land worse: such a round
        is undone and tried again with half the steps."""
        best = self.value()
        steps = self.options.spread.iterations
        for _ in range(self.options.spread.settle_rounds):
            saved = self.state()
            value = self.settle(np.ones(len(self.x), bool), steps)
            if value > best - self.options.spread.min_gain:
                if value > best:
                    self.restore(saved)
                if steps == 1:
                    break
                steps //= 2
                continue
            best = value
        return best

    def value(self) -> float:
        """The objective over the whole mesh."""
        nothing = np.zeros(len(self.x), bool)
        return _objective(np.zeros(0), *self._args(self._frame(nothing, whole=True)))[0]

    # -- moves -----------------------------------------------------------------------------
    def run(self) -> bool:
        """Settle, then (on at most ``max_triangles`` triangles) keep the first move
        that lowers the objective until none does, at most ``max_moves``. Returns
        whether the edge CV fell with every figure kept."""
        start_cv = edge_cv(self.x, self.triangles)
        best = self.settle_whole()
        kept = 0
        spread = self.options.spread
        while kept < spread.max_moves and len(self.triangles) <= spread.max_triangles:
            found = False
            for move in self._moves():
                saved = self.state()
                near = self._apply(move)
                if near is None:
                    continue
                value = self.settle(near, self.options.spread.move_iterations)
                if value < best - self.options.spread.min_gain and self._valid():
                    best, found = value, True
                    kept += 1
                    break
                self.restore(saved)
            if not found:
                break
        if kept:
            self.settle_whole()
        return self._valid() and edge_cv(self.x, self.triangles) < start_cv

    def _moves(self):
        """Candidate moves on the edges more than ``min_deviation`` off the mean length,
        the farthest first: ``("flip", a, b)``, then ``("split", a, b)`` for a long edge or
        ``("collapse", a, b)`` (a into b) and ``("collapse", b, a)`` for a short one."""
        e = edge_topology(self.triangles)[0]
        d = np.linalg.norm(self.x[e[:, 0]] - self.x[e[:, 1]], axis=1)
        dev = d / d.mean() - 1
        order = np.argsort(-np.abs(dev), kind="stable")
        for i in order[np.abs(dev[order]) > self.options.spread.min_deviation]:
            a, b = e[i]
            yield ("flip", a, b)
            if dev[i] > 0:
                yield ("split", a, b)
            else:
                yield ("collapse", a, b)
                yield ("collapse", b, a)

    def _apply(self, move):
        """Apply ``move``; returns the vertices within two rings of it (k,) bool, or None
        (and changes nothing) where the move is not allowed."""
        kind, a, b = move
        triangles = self.triangles
        both = np.flatnonzero(((triangles == a) | (triangles == b)).sum(axis=1) == 2)
        if kind == "flip":
            if len(both) != 2:
                return None
            triangles = _flipped(triangles, both, a, b)
            moved = [a, b] + list(np.setdiff1d(triangles[both].ravel(), [a, b]))
            keep = None
        elif kind == "split":
            triangles = _split(triangles, both, a, b, len(self.x))
            moved = [a, b, len(self.x)]
            keep = None
        else:
            if self.on_b[a] and not (self.on_b[b] and len(both) == 1):
                return None
            triangles = np.delete(triangles, both, axis=0)
            triangles = np.where(triangles == a, b, triangles)
            keep = np.ones(len(self.x), bool)
            keep[a] = False
            index = np.cumsum(keep) - 1
            triangles = index[triangles]
            moved = [index[b]]
        on_b = self.on_b if keep is None else self.on_b[keep]
        if kind == "split":
            on_b = np.r_[on_b, len(both) == 1]
        off = abs(len(triangles) / self.ideal - 1)
        was = abs(len(self.triangles) / self.ideal - 1)
        if (off > self.options.density.count_margin and off >= was) or \
                not _topology_kept(triangles, on_b, len(on_b), self.euler, self.n_loops):
            return None
        if kind == "split":
            self._add_midpoint(a, b, on_b[-1])
        elif keep is not None:
            for f in ("x", "under", "first", "arc"):
                setattr(self, f, getattr(self, f)[keep])
        self.triangles, self.on_b = triangles, on_b
        near = np.zeros(len(on_b), bool)
        near[moved] = True
        return grown_rings(triangles, near, 2)

    def _add_midpoint(self, a, b, rim):
        m = (self.x[a] + self.x[b]) / 2
        if rim:
            first, t, m = self.loops.locate(m[None])
            f, t, m = first[0], t[0], m[0]
            under = closest_surface_points(self.part, m[None])[0][0]
        else:
            fc, bc, _ = closest_surface_points(self.part, m[None])
            m, f, t, under = surface_positions(self.part, fc, bc)[0], -1, 0.0, fc[0]
        self.x = np.vstack([self.x, m])
        self.under = np.r_[self.under, under]
        self.first = np.r_[self.first, f]
        self.arc = np.r_[self.arc, t]

    def _valid(self) -> bool:
        """The figures the search must keep: no angle under ``sliver_angle_deg``, at most
        ``max_poor`` under 30, no triangle against the surface, boundary edges of
        ``hole_edge_min`` x L or more, no more of the outline cut off."""
        angle = triangle_angles_deg(self.x[self.triangles]).min(axis=1)
        o = self.options
        if angle.min() < o.remesh.sliver_angle_deg or (angle < 30).mean() > o.spread.max_poor:
            return False
        fr = self._frame(self.on_b, whole=True)
        n = np.cross(self.x[self.triangles[:, 1]] - self.x[self.triangles[:, 0]],
                     self.x[self.triangles[:, 2]] - self.x[self.triangles[:, 0]])
        if ((n * fr["up"]).sum(axis=1) <= 0).any():
            return False
        if self.arc_excess(fr) > self.arc_allowance:
            return False
        r = fr["rim_edges"]
        return bool((np.linalg.norm(self.x[r[:, 0]] - self.x[r[:, 1]], axis=1)
                     >= self.options.boundary.hole_edge_min * self.length).all())


def _flipped(triangles, both, a, b):
    t1, t2 = triangles[both[0]], triangles[both[1]]
    c = next(v for v in t1 if v not in (a, b))
    d = next(v for v in t2 if v not in (a, b))
    r = list(t1).index(c)
    p, q = t1[(r + 1) % 3], t1[(r + 2) % 3]
    triangles = triangles.copy()
    triangles[both[0]] = (c, p, d)
    triangles[both[1]] = (c, d, q)
    return triangles


def _split(triangles, both, a, b, m):
    rows = [triangles[np.setdiff1d(np.arange(len(triangles)), both)]]
    for t in triangles[both]:
        r = next(r for r in range(3) if {t[r], t[(r + 1) % 3]} == {a, b})
        p, q, o = t[r], t[(r + 1) % 3], t[(r + 2) % 3]
        rows.append(np.array([[p, m, o], [m, q, o]]))
    return np.vstack(rows)


def _euler(triangles, k):
    return k - len(edge_topology(triangles)[0]) + len(triangles)


def _topology_kept(triangles, on_b, k, euler, n_loops) -> bool:
    """Whether ``triangles`` is a manifold triangulation of all ``k`` vertices with the given Euler
    characteristic and loop count, its boundary vertices exactly ``on_b``."""
    t0, t1, t2 = triangles.T
    if (t0 == t1).any() or (t1 == t2).any() or (t0 == t2).any():
        return False
    edges, side = edge_topology(triangles)
    count = np.bincount(side.ravel(), minlength=len(edges))
    if count.max() > 2 or len(unique_rows(np.sort(triangles, axis=1))[0]) < len(triangles):
        return False
    if len(np.unique(triangles)) != k:
        return False
    rim = np.zeros(k, bool)
    rim[edges[count == 1].ravel()] = True
    if (rim != on_b).any() or k - len(edges) + len(triangles) != euler:
        return False
    return len(boundary_loops(triangles)) == n_loops


@njit(cache=True)
def _positions(z, frame, path):
    """(k, 3) positions for parameters ``z``: arc-length offsets of the ``rim`` vertices, then
    tangent offsets of the ``inner`` ones (``frame`` and ``path`` as in :meth:`_Spread._args`)."""
    return _placed(z, frame, path)[0]


@njit(cache=True)
def _placed(z, frame, path):
    x, inner, base, e1, e2 = frame
    rim, first, t0, pa, pb, seg_len, seg_arc, size, loop_len = path
    x = x.copy()
    nr = len(rim)
    tangent = np.zeros((nr, 3))
    for r in range(nr):
        f = first[r]
        t = (t0[r] + z[r]) % loop_len[f]
        lo, hi = f, f + size[f] - 1
        while lo < hi:  # the last segment of the loop starting at or before t
            mid = (lo + hi + 1) // 2
            if seg_arc[mid] <= t:
                lo = mid
            else:
                hi = mid - 1
        d = (pb[lo] - pa[lo]) / max(seg_len[lo], 1e-300)
        x[rim[r]] = pa[lo] + d * (t - seg_arc[lo])
        tangent[r] = d
    for i in range(len(inner)):
        x[inner[i]] = base[i] + z[nr + 2 * i] * e1[i] + z[nr + 2 * i + 1] * e2[i]
    return x, tangent


@njit(cache=True)
def _objective(z, frame, path, shape, weights):
    """Objective over the edges and triangles of ``shape`` (the other edges' length sum,
    squared sum and the count of all in its ``sums``), its gradient in ``z`` and its (5,)
    terms (see the module docstring). ``shape`` and ``weights`` are as in
    :meth:`_Spread._args`."""
    x, tangent = _placed(z, frame, path)
    ends, sums, triangles, up, rim_edges, slot, arc, vertex_first, arc_limit = shape
    grad = np.zeros_like(x)
    grad_arc = np.zeros(len(path[0]))
    terms = np.zeros(5)
    terms[0] = _cv_term(x, grad, ends, sums)
    terms[1], terms[2] = _triangle_terms(x, grad, triangles, up, weights)
    terms[3] = _short_rim_term(x, grad, rim_edges, weights)
    terms[4] = _arc_term(z, x, grad, grad_arc, shape, path[8], weights[1])
    return terms.sum(), _parameter_gradient(z, grad, grad_arc, tangent, frame, path[0]), terms


@njit(cache=True)
def _cv_term(x, grad, ends, sums):
    """The squared edge CV over ``ends`` (e, 2) and the other edges' ``sums``; its gradient
    added to ``grad``."""
    n = sums[2]
    lens = np.zeros(len(ends))
    for e in range(len(ends)):
        lens[e] = _dist(x, ends[e, 0], ends[e, 1])
    mu = (sums[0] + lens.sum()) / n
    q = (sums[1] + (lens * lens).sum()) / n
    for e in range(len(ends)):
        _pull(grad, x, ends[e, 0], ends[e, 1],
              (2 * lens[e] / mu**2 - 2 * q / mu**3) / n / max(lens[e], 1e-300))
    return q / mu**2 - 1


@njit(cache=True)
def _triangle_terms(x, grad, triangles, up, weights):
    """Penalties on corner angles under the least angle (by their cosines) and on areas along
    the surface normal ``up`` (t, 3) under the least area; gradients added to ``grad``."""
    length, w8, cos_min, min_area = weights[0], weights[1], weights[2], weights[3]
    angles = 0.0
    areas = 0.0
    for t in range(len(triangles)):
        for r in range(3):
            i, j, k = triangles[t, r], triangles[t, (r + 1) % 3], triangles[t, (r + 2) % 3]
            nu, nv = max(_dist(x, j, i), 1e-300), max(_dist(x, k, i), 1e-300)
            uv = 0.0
            for c in range(3):
                uv += (x[j, c] - x[i, c]) * (x[k, c] - x[i, c])
            cos = uv / (nu * nv)
            over = cos - cos_min
            if over > 0:
                angles += w8 * over * over
                w = 2 * w8 * over
                for c in range(3):
                    u, v = x[j, c] - x[i, c], x[k, c] - x[i, c]
                    du = v / (nu * nv) - cos / nu**2 * u
                    dv = u / (nu * nv) - cos / nv**2 * v
                    grad[j, c] += w * du
                    grad[k, c] += w * dv
                    grad[i, c] -= w * (du + dv)
        # the derivative of up . (b - a) x (c - a) in a is (b - c) x up, in b (c - a) x up,
        # in c (a - b) x up
        a, b, c3 = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        area = 0.0
        for c in range(3):
            c1, c2 = (c + 1) % 3, (c + 2) % 3
            area += up[t, c] * ((x[b, c1] - x[a, c1]) * (x[c3, c2] - x[a, c2])
                                - (x[b, c2] - x[a, c2]) * (x[c3, c1] - x[a, c1]))
        under = min_area - area / length**2
        if under > 0:
            areas += w8 * under * under
            w = -2 * w8 * under / length**2
            for c in range(3):
                c1, c2 = (c + 1) % 3, (c + 2) % 3
                for v, p0, p1 in ((a, b, c3), (b, c3, a), (c3, a, b)):
                    grad[v, c] += w * ((x[p0, c1] - x[p1, c1]) * up[t, c2]
                                       - (x[p0, c2] - x[p1, c2]) * up[t, c1])
    return angles, areas


@njit(cache=True)
def _short_rim_term(x, grad, rim_edges, weights):
    """Penalty on boundary edges under the least boundary edge; gradient added to ``grad``."""
    length, w8, shortest = weights[0], weights[1], weights[4]
    total = 0.0
    for e in range(len(rim_edges)):
        i, j = rim_edges[e, 0], rim_edges[e, 1]
        le = max(_dist(x, i, j), 1e-300)
        under = shortest - le / length
        if under > 0:
            total += w8 * under * under
            _pull(grad, x, i, j, -2 * w8 * under / length / le)
    return total


@njit(cache=True)
def _arc_term(z, x, grad, grad_arc, shape, loop_len, w8):
    """Penalty on arcs along the outline over their limit times their chord (sliding vertices
    would cut off a tail's tip); gradients added to ``grad`` and ``grad_arc``."""
    rim_edges, slot, arc, vertex_first, arc_limit = shape[4], shape[5], shape[6], shape[7], shape[8]
    total = 0.0
    for e in range(len(rim_edges)):
        va, vb = rim_edges[e, 0], rim_edges[e, 1]
        i, j = slot[va], slot[vb]
        ta = arc[va] + (z[i] if i >= 0 else 0.0)
        tb = arc[vb] + (z[j] if j >= 0 else 0.0)
        ll = loop_len[vertex_first[va]]
        d = (tb - ta + ll / 2) % ll - ll / 2  # the shorter way round
        chord = max(_dist(x, vb, va), 1e-300)
        over = abs(d) / chord - arc_limit[e]
        if over > 0:
            total += w8 * over * over
            w = 2 * w8 * over
            sgn = 1.0 if d > 0 else -1.0
            if j >= 0:
                grad_arc[j] += w * sgn / chord
            if i >= 0:
                grad_arc[i] -= w * sgn / chord
            _pull(grad, x, vb, va, -w * abs(d) / chord**3)
    return total


@njit(cache=True)
def _parameter_gradient(z, grad, grad_arc, tangent, frame, rim):
    """(len(z),) gradient in the parameters from the positions' ``grad`` (k, 3)."""
    inner, e1, e2 = frame[1], frame[3], frame[4]
    nr = len(rim)
    gz = np.zeros(len(z))
    for r in range(nr):
        gz[r] = grad_arc[r] + (grad[rim[r]] * tangent[r]).sum()
    for i in range(len(inner)):
        gz[nr + 2 * i] = (grad[inner[i]] * e1[i]).sum()
        gz[nr + 2 * i + 1] = (grad[inner[i]] * e2[i]).sum()
    return gz


@njit(cache=True)
def _dist(x, i, j):
    return np.sqrt((x[i, 0] - x[j, 0])**2 + (x[i, 1] - x[j, 1])**2 + (x[i, 2] - x[j, 2])**2)


@njit(cache=True)
def _pull(grad, x, i, j, w):
    """Add ``w (x_i - x_j)`` to vertex i's gradient and its opposite to j's."""
    for c in range(3):
        d = w * (x[i, c] - x[j, c])
        grad[i, c] += d
        grad[j, c] -= d


@njit(cache=True)
def _lbfgs(z, iterations, args):
    """L-BFGS (memory 8, backtracking Armijo line search) on :func:`_objective` from ``z``."""
    m = 8
    n = len(z)
    S = np.zeros((m, n))
    Y = np.zeros((m, n))
    rho = np.zeros(m)
    alpha = np.zeros(m)
    f, gz, _ = _objective(z, *args)
    k = 0
    for _ in range(iterations):
        q = gz.copy()
        stored = min(k, m)
        for s in range(stored):
            i = (k - 1 - s) % m
            alpha[i] = rho[i] * (S[i] * q).sum()
            q -= alpha[i] * Y[i]
        if stored:
            i = (k - 1) % m
            q *= (S[i] * Y[i]).sum() / max((Y[i] * Y[i]).sum(), 1e-300)
        else:
            q *= 0.05 * _length_of(args) / max(np.sqrt((gz * gz).sum()), 1e-300)
        for s in range(stored - 1, -1, -1):
            i = (k - 1 - s) % m
            beta = rho[i] * (Y[i] * q).sum()
            q += (alpha[i] - beta) * S[i]
        slope = -(gz * q).sum()
        if slope >= 0:  # not a descent direction: restart from the gradient
            k = 0
            continue
        step = 1.0
        for _ in range(20):
            z_new = z - step * q
            f_new, g_new, _ = _objective(z_new, *args)
            if f_new <= f + 1e-4 * step * slope:
                break
            step *= 0.5
        else:
            break
        i = k % m
        S[i] = z_new - z
        Y[i] = g_new - gz
        sy = (S[i] * Y[i]).sum()
        if sy > 1e-300:
            rho[i] = 1.0 / sy
            k += 1
        if f - f_new < 1e-12 * max(abs(f), 1.0):
            z = z_new
            break
        z, f, gz = z_new, f_new, g_new
    return z


@njit(cache=True)
def _length_of(args):
    return args[3][0]
