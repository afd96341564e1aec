"""Valence-driven edge flips of a texture mesh: interior vertices towards 6 edges, boundary ones
towards one triangle per 60 degrees of their corner (Botsch & Kobbelt 2004, with the boundary
target taken from the corner's angle)."""

from __future__ import annotations

import numpy as np

from ...mesh.topology import index_of
from ...metrics.texture_mesh_quality import facing, triangle_angles_deg
from .conformal_relax import mips_energy
from .options import FlipOptions


def flip_valence(x: np.ndarray, triangles: np.ndarray, up: np.ndarray, on_b: np.ndarray,
                 movable: np.ndarray | None = None, options: FlipOptions = FlipOptions()):
    """Flip interior edges where that brings vertex valences closer to their targets.

    The target is 6 edges at an interior vertex and ``round(angle / 60 deg) + 1`` at a boundary
    vertex whose triangles' angles there sum to ``angle``. Rounds of flips sharing no vertex,
    until none lowers the summed squared deviation (``boundary_weight`` times heavier at
    boundary vertices, which relaxation cannot move); a flip must leave both new triangles facing
    along ``up`` and must not raise the pair's largest MIPS energy above
    ``max(old, valence_max_mips)`` (:class:`FlipOptions`).

    Parameters
    ----------
    x : (k, 3) float64
    triangles : (t, 3) int64
    up : (k, 3) float64
    on_b : (k,) bool
    movable : (k,) bool, optional
        Only edges of quads with every corner movable are flipped; all when not given.
    options : FlipOptions

    Returns
    -------
    (t, 3) int64 triangles after the flips.
    """
    triangles = triangles.copy()
    angle = np.bincount(triangles.ravel(), triangle_angles_deg(x[triangles]).ravel(),
                        minlength=len(x))
    target = np.where(on_b, np.round(angle / 60.0) + 1, 6.0)
    weight = np.where(on_b, options.boundary_weight, 1.0)  # boundary vertices cannot move
    n = len(x)
    for _ in range(options.rounds):
        valence = np.bincount(triangles.ravel(), minlength=n) + on_b
        dev = valence - target
        f, h, a, b, c, d = _interior_quads(triangles, n)
        if movable is not None:
            inside = movable[a] & movable[b] & movable[c] & movable[d]
            f, h, a, b, c, d = (v[inside] for v in (f, h, a, b, c, d))
        up_one, down_one = weight * (2 * dev + 1), weight * (1 - 2 * dev)
        change = down_one[a] + down_one[b] + up_one[c] + up_one[d]
        old = np.stack([np.stack([a, b, c], 1), np.stack([b, a, d], 1)])
        new = np.stack([np.stack([a, d, c], 1), np.stack([d, b, c], 1)])
        worst_old = np.maximum(mips_energy(x, old[0]), mips_energy(x, old[1]))
        worst_new = np.maximum(mips_energy(x, new[0]), mips_energy(x, new[1]))
        ok = (change < 0) & (facing(x, new[0], up) > 0) & (facing(x, new[1], up) > 0)
        ok &= worst_new <= np.maximum(worst_old, options.valence_max_mips)
        ok &= ~_is_edge(triangles, c, d, n)
        order = np.flatnonzero(ok)[np.argsort(change[ok], kind="stable")]
        chosen = _non_conflicting(order, np.stack([a, b, c, d], 1), None, n)
        if len(chosen) == 0:
            break
        triangles[f[chosen]], triangles[h[chosen]] = new[0][chosen], new[1][chosen]
    return triangles


def _interior_quads(triangles: np.ndarray, n: int):
    """Each interior edge as its two triangles ``f``, ``h`` and corners: ``(a, b)`` the edge as
    ``f`` runs it, ``c`` opposite in ``f``, ``d`` opposite in ``h``; all (e,) int64."""
    tri = np.repeat(np.arange(len(triangles)), 3)
    k = np.tile(np.arange(3), len(triangles))
    a, b, c = triangles[tri, k], triangles[tri, (k + 1) % 3], triangles[tri, (k + 2) % 3]
    twin = index_of(a * n + b, b * n + a)
    has = (twin >= 0) & (a < b)
    i, j = np.flatnonzero(has), twin[has]
    return tri[i], tri[j], a[i], b[i], c[i], c[j]


def _is_edge(triangles, c, d, n):
    """(e,) bool: whether ``c``-``d`` is already an edge of ``triangles``."""
    sides = np.sort(triangles[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    return np.isin(np.minimum(c, d) * n + np.maximum(c, d), sides[:, 0] * n + sides[:, 1])


def _non_conflicting(candidates, owners, new_key, size):
    """Greedy subset of ``candidates`` (in order) whose ``owners`` rows (triangles or vertices,
    ids below ``size``) are disjoint and, if ``new_key`` is given, whose new edges differ."""
    used = np.zeros(size, bool)
    keys = set()
    chosen = []
    for e in candidates.tolist():
        row = owners[e]
        if used[row].any() or (new_key is not None and new_key[e] in keys):
            continue
        used[row] = True
        if new_key is not None:
            keys.add(int(new_key[e]))
        chosen.append(e)
    return np.array(chosen, np.int64)
