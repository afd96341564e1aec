"""Where the texture vertices of an outer boundary loop go: points along the input's boundary
polyline chosen together, by dynamic programming over the loop, for chords near ``L``, arcs
that do not bulge out beyond their chords, and corners that split into near-60-degree angles.

A boundary texture edge is the side of one patch only and follows the input's boundary, not its
chord. Where that boundary bulges out beyond the chord (toes, a snout), the patch's free side
must still be mapped inside its tile (:mod:`~tritex.surface.uv.free_side`), which squeezes the
bulge; where it dips in towards the patch the map can follow it. And a boundary vertex whose
triangles share a corner that is no multiple of 60 degrees has distorted triangles however the
interior settles. Both hold much of the distortion's tail (docs/decisions.md, boundary
sampling).

Each edge costs ``(chord / L - 1)^2``, plus ``BOUNDARY_OUT_WEIGHT x (bulge out / L)^2``, plus
``BOUNDARY_IN_WEIGHT x`` the square of its inward bulge past ``BOUNDARY_BULGE_MAX`` of the
chord over ``L``; each vertex costs ``BOUNDARY_ANGLE_WEIGHT x ((a / k - 60) / 60)^2`` for its
corner ``a`` split into ``k = round(a / 60)`` triangles. No arc may run longer than
``BOUNDARY_ARC_REACH`` times the longest chord: a chord may not skip a slit (a mouth) or the
notch between two toes. Candidates are points every ``BOUNDARY_CANDIDATE_STEP x
L`` and the polyline's vertices (so that tips are candidates), at most one of those per half
step; a shortest path over (previous, current) candidate pairs gives the cheapest closed chain,
from the best of ``BOUNDARY_STARTS`` starting points.

Holes keep the phase-walked equal chords
(:func:`~tritex.surface.texture_mesh.remesh.equal_chord_parameters`): on a hole a few L round
this sampler can leave a short chord that breaks the tiling.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .options import BoundaryOptions


def boundary_sample_parameters(p: np.ndarray, s: np.ndarray, normals: np.ndarray,
                               length: float, phase: float,
                               options: BoundaryOptions = BoundaryOptions()) -> np.ndarray:
    """Arc-length parameters of the texture vertices of a loop the surface lies inside.

    Parameters
    ----------
    p : (k, 3) float64
        The loop's polyline vertices in order, the surface on its left.
    s : (k + 1,) float64
        Cumulative arc length, ``s[0] = 0``, ``s[k]`` the perimeter.
    normals : (k, 3) float64
        Unit surface normal at each polyline vertex.
    length : float
        Target chord ``L``.
    phase : float
        In [0, 1): offset of the candidates and the starting points, as a fraction of their
        spacing (the draw's randomness).
    options : BoundaryOptions

    Returns
    -------
    (n,) float64
        Increasing parameters in [0, perimeter), ``n >= 3``; evenly spaced thirds when no
        chain keeps its chords within ``BOUNDARY_CHORD_RANGE`` (a loop under about 2 L).
    """
    total = float(s[-1])
    cand = _candidates(s, options.candidate_step * length, phase)
    first = (phase + np.arange(options.starts)) * length / options.starts
    ext_p, ext_s = extended_loop(p, s)
    ext = (ext_p, ext_s, extended_loop(normals, s)[0])
    best, best_cost = None, np.inf
    for t0 in np.unique(cand[np.searchsorted(cand, first) % len(cand)]):
        rolled = np.r_[cand[cand >= t0], cand[cand < t0] + total, t0 + total]
        chain, cost = _cheapest_chain(ext, length, rolled, options)
        if len(chain) >= 3 and cost < best_cost:
            best, best_cost = rolled[chain], cost
    if best is None:
        return total / 3.0 * np.arange(3)
    return np.sort(best % total)


def _candidates(s: np.ndarray, step: float, phase: float) -> np.ndarray:
    """(c,) increasing arc lengths: every ``step`` from ``phase x step``, and the polyline's
    vertices (its tips), at most one per half step (a dense scan boundary would otherwise make
    the search quadratic in its vertices)."""
    total = float(s[-1])
    grid = (phase + np.arange(int(np.ceil(total / step)))) * step
    _, first = np.unique(np.floor(s[:-1] / (0.5 * step)), return_index=True)
    return np.unique(np.r_[grid[grid < total], s[:-1][first]])


def extended_loop(p: np.ndarray, s: np.ndarray):
    """The closed polyline ``p`` (k, d) run twice, (2k + 1, d), with its arc lengths
    (2k + 1,) from the cumulative ones ``s`` (k + 1,): a walk round it from any start stays in
    one array."""
    total = s[-1]
    return np.vstack([p, p, p[:1]]), np.r_[s[:-1], s[:-1] + total, 2 * total]


def _cheapest_chain(ext, length, t, o: BoundaryOptions):
    """Indices into ``t`` (c,) of the cheapest chain from its first candidate to its last (the
    first again, a perimeter on), without the last, and the chain's cost; an empty chain if
    there is none. ``ext``: the loop's positions, arc lengths and normals run twice
    (:func:`extended_loop`)."""
    return _chain_kernel(*ext, t, float(length), *o.chord_range, o.arc_reach, o.out_weight,
                         o.in_weight, o.bulge_max, o.angle_weight)


@njit(cache=True)
def _chain_kernel(ext_p, ext_s, ext_n, t, length, lo, hi, arc_reach, out_weight, in_weight,
                  bulge_max, angle_weight):
    """Shortest path over states (previous, current candidate): edge costs between chords of
    ``lo`` and ``hi`` x ``length``, corner costs at each current candidate (the first one's from
    the chain's last and second candidates)."""
    c = len(t)
    q, nq, seg = _candidate_points(ext_p, ext_s, ext_n, t)
    reach = arc_reach * hi * length  # no longer arc between two chosen points
    w_max = 1
    for i in range(c):
        j = i + 1
        while j < c and t[j] - t[i] <= reach:
            j += 1
        w_max = max(w_max, j - i - 1)
    edge = np.full((c, w_max), np.inf)  # edge[i, w]: from candidate i to i + 1 + w
    for i in range(c - 1):
        for w in range(min(w_max, c - 1 - i)):
            j = i + 1 + w
            if t[j] - t[i] > reach:
                break
            edge[i, w] = _edge_cost(ext_p, ext_n, q, seg, i, j, length, lo, hi, out_weight,
                                    in_weight, bulge_max)
    cost = np.full((c, w_max), np.inf)  # cost[a, w]: cheapest chain ending a -> a + 1 + w
    prev = -np.ones((c, w_max), np.int64)
    second = -np.ones((c, w_max), np.int64)  # the chain's second candidate
    cost[0] = edge[0]
    second[0] = np.arange(1, w_max + 1)
    last = c - 1
    best, best_a, best_w = np.inf, -1, -1
    for a in range(c - 1):
        for w in range(w_max):
            here = cost[a, w]
            if not np.isfinite(here):
                continue
            b = a + 1 + w
            if b == last:
                if a > 0:
                    close = here + _corner_cost(q, nq, a, 0, second[a, w], angle_weight)
                    if close < best:
                        best, best_a, best_w = close, a, w
                continue
            for w2 in range(min(w_max, last - b)):
                e = edge[b, w2]
                if not np.isfinite(e):
                    continue
                total = here + e + _corner_cost(q, nq, a, b, b + 1 + w2, angle_weight)
                if total < cost[b, w2]:
                    cost[b, w2] = total
                    prev[b, w2] = a
                    second[b, w2] = second[a, w]
    if best_a < 0:
        return np.zeros(0, np.int64), np.inf
    chain = [best_a]
    a, w = best_a, best_w
    while a != 0:
        pa = prev[a, w]
        a, w = pa, a - pa - 1
        chain.append(a)
    return np.array(chain[::-1], np.int64), best


@njit(cache=True)
def _candidate_points(ext_p, ext_s, ext_n, t):
    """Positions (c, 3), unit normals (c, 3) and polyline segments (c,) of candidates ``t``."""
    c = len(t)
    seg = np.searchsorted(ext_s, t, side="right") - 1
    q, nq = np.zeros((c, 3)), np.zeros((c, 3))
    for i in range(c):
        a = seg[i]
        w = (t[i] - ext_s[a]) / max(ext_s[a + 1] - ext_s[a], 1e-300)
        q[i] = ext_p[a] + w * (ext_p[a + 1] - ext_p[a])
        n = (1.0 - w) * ext_n[a] + w * ext_n[a + 1]
        nq[i] = n / max(np.sqrt((n * n).sum()), 1e-300)
    return q, nq, seg


@njit(cache=True)
def _edge_cost(ext_p, ext_n, q, seg, i, j, length, lo, hi, out_weight, in_weight, bulge_max):
    """Cost of the boundary texture edge from candidate ``i`` to ``j``; inf outside the chord
    range. Bulges are measured across the chord in the plane of the arc's mean normal."""
    d = q[j] - q[i]
    chord = np.sqrt((d * d).sum())
    if chord < lo * length or chord > hi * length:
        return np.inf
    d = d / chord
    n = np.zeros(3)
    for k in range(seg[i] + 1, seg[j] + 1):
        n += ext_n[k]
    left = np.array([n[1] * d[2] - n[2] * d[1], n[2] * d[0] - n[0] * d[2],
                     n[0] * d[1] - n[1] * d[0]])  # into the surface
    norm = np.sqrt((left * left).sum())
    out = inward = 0.0
    if norm > 0.0:
        for k in range(seg[i] + 1, seg[j] + 1):
            h = ((ext_p[k] - q[i]) * left).sum() / norm
            out = max(out, -h)
            inward = max(inward, h)
    e = (chord / length - 1.0) ** 2 + out_weight * (out / length) ** 2
    if inward > bulge_max * chord:
        e += in_weight * ((inward - bulge_max * chord) / length) ** 2
    return e


@njit(cache=True)
def _corner_cost(q, nq, a, b, c, angle_weight):
    """Cost of the corner at candidate ``b`` between its chords to ``a`` (before) and ``c``
    (after), the surface on the left: how far its split into 60-degree triangles is off."""
    dc, da = q[c] - q[b], q[a] - q[b]
    n = nq[b]
    cross = (n[0] * (dc[1] * da[2] - dc[2] * da[1]) + n[1] * (dc[2] * da[0] - dc[0] * da[2])
             + n[2] * (dc[0] * da[1] - dc[1] * da[0]))
    angle = np.degrees(np.arctan2(cross, (dc * da).sum())) % 360.0
    k = max(1.0, np.floor(angle / 60.0 + 0.5))
    return angle_weight * ((angle / k - 60.0) / 60.0) ** 2
