"""Seam erasure (Liu, Ferguson & Jacobson, "Seamless", SIGGRAPH Asia 2017): change the texels
that bilinear lookups along the UV seams read, as little as possible, so that the lookup
through one side of each seam edge equals the lookup through the other.

Both sides of a seam reconstruct the texture from their own texel grid, so even a perfect
bake disagrees there by about gradient x texel. Along each seam edge pair, points at a few
texels' spacing give one row each, ``bilinear(T, a(t)) - bilinear(T, b(t)) = 0``; a data
term keeps every texel involved near its baked value, weakly where its centre is outside
every chart (only the seam lookups read it). The least-squares problem over those texels is
sparse (8 texels a row) and solved for the three channels with one factorisation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .seams import SeamEdges


@dataclass(frozen=True, eq=False)
class ErasedSeams:
    """What :func:`erase_seams` changed.

    Attributes
    ----------
    texels : (k,) int64
        Flat indices (row-major) of the texels the solve set: the padding must keep them.
    values : (k, c) float64
        Their new values.
    figures : dict
        ``seam_edges``, ``seam_points`` (constraint rows), ``seam_texels`` (unknowns),
        ``seam_error_before`` / ``seam_error_after`` (mean |A - B| over the points and
        channels, before rounding to 8 bits).
    """

    texels: np.ndarray
    values: np.ndarray
    figures: dict


def bilinear_taps(points: np.ndarray, width: int, height: int):
    """The four texels a bilinear lookup reads at each point, and their weights.

    Pixel centres at +0.5, coordinates wrapped (glTF's default REPEAT sampler), as
    ``shared/tools/check_glb.py`` and a GPU read level 0.

    Parameters
    ----------
    points : (p, 2) float64
        Texel units, x right, y down.
    width, height : int

    Returns
    -------
    index : (p, 4) int64
        Flat texel indices (row-major).
    weight : (p, 4) float64
        Summing to 1 per point.
    """
    u, v = points[:, 0] - 0.5, points[:, 1] - 0.5
    x0, y0 = np.floor(u), np.floor(v)
    fx, fy = u - x0, v - y0
    x0, y0 = x0.astype(np.int64), y0.astype(np.int64)
    xa, xb = x0 % width, (x0 + 1) % width
    ya, yb = (y0 % height) * width, ((y0 + 1) % height) * width
    index = np.stack([ya + xa, ya + xb, yb + xa, yb + xb], axis=1)
    weight = np.stack([(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy], axis=1)
    return index, weight


def seam_points(seams: SeamEdges, per_texel: float):
    """Points along every seam edge, on both sides: ``(a, b)``, each (p, 2) float64.

    An edge of length ``L`` texels (the longer side) gets ``max(3, ceil(per_texel * L))``
    points at the middles of equal steps.
    """
    length = np.maximum(np.linalg.norm(seams.a1 - seams.a0, axis=1),
                        np.linalg.norm(seams.b1 - seams.b0, axis=1))
    n = np.maximum(3, np.ceil(per_texel * length)).astype(np.int64)
    edge = np.repeat(np.arange(seams.count), n)
    first = np.cumsum(n) - n
    t = ((np.arange(len(edge)) - first[edge]) + 0.5) / n[edge]
    t = t[:, None]
    a = seams.a0[edge] * (1 - t) + seams.a1[edge] * t
    b = seams.b0[edge] * (1 - t) + seams.b1[edge] * t
    return a, b


def erase_seams(image: np.ndarray, written: np.ndarray, seams: SeamEdges, inside: np.ndarray,
                weights: tuple, per_texel: float) -> ErasedSeams:
    """Texel values that make the two sides of every seam read alike.

    Minimises ``sum over points |bilinear(T, a) - bilinear(T, b)|^2
    + sum over texels w_i |T_i - T0_i|^2`` over the texels the points read; the residual
    along the seams shrinks with the weights (to 0 as they go to 0).

    Parameters
    ----------
    image : (h, w, c) float32
        The baked texels ``T0``.
    written : (h * w,) bool
        The texels baked; a texel the seams read beyond them starts from the mean of its
        written neighbours.
    seams : SeamEdges
    inside : (h * w,) bool
        Texels whose centre lies in a chart.
    weights : (float, float)
        ``w_i`` inside a chart and outside, positive.
    per_texel : float
        Constraint points per texel of seam length.

    Returns
    -------
    ErasedSeams
    """
    from scipy.sparse import coo_matrix, diags, identity
    from scipy.sparse.linalg import splu

    h, w, c = image.shape
    flat = image.reshape(h * w, c)
    if seams.count == 0:
        return ErasedSeams(np.zeros(0, np.int64), np.zeros((0, c)),
                           _figures(seams, 0, 0, 0.0, 0.0))
    a, b = seam_points(seams, per_texel)
    ia, wa = bilinear_taps(a, w, h)
    ib, wb = bilinear_taps(b, w, h)
    texels, column = np.unique(np.hstack([ia, ib]), return_inverse=True)
    rows = np.repeat(np.arange(len(a)), 8)
    C = coo_matrix((np.hstack([wa, -wb]).ravel(), (rows, column.ravel())),
                   shape=(len(a), len(texels))).tocsr()
    x0 = _start(flat, written, texels, w, h)
    inv = 1.0 / np.where(inside[texels], float(weights[0]), float(weights[1]))
    # The normal equations (C^T C + W) x = W x0 over the texels, solved through their dual
    # (C W^-1 C^T + I) y = C x0, x = x0 - W^-1 C^T y (Woodbury): the points lie in chains
    # along the seams, so the dual factorises with little fill.
    dual = (C @ diags(inv) @ C.T + identity(len(a))).tocsc()
    r0 = C @ x0
    y = splu(dual, permc_spec="MMD_AT_PLUS_A").solve(r0)
    x = x0 - inv[:, None] * (C.T @ y)
    return ErasedSeams(texels.astype(np.int64), x,
                       _figures(seams, len(a), len(texels), float(np.abs(r0).mean()),
                                float(np.abs(y).mean())))


def _start(flat, written, texels, w, h):
    """(k, c) float64 starting values of ``texels``: baked, or the mean of the written ones
    among their 8 neighbours (of every written texel when none is)."""
    x0 = flat[texels].astype(np.float64)
    missing = np.flatnonzero(~written[texels])
    if len(missing):
        y, x = np.divmod(texels[missing], w)
        total, count = np.zeros((len(missing), flat.shape[1])), np.zeros(len(missing))
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                k = ((y + dy) % h) * w + (x + dx) % w
                ok = written[k]
                total[ok] += flat[k[ok]]
                count += ok
        fallback = x0[written[texels]].mean(axis=0) if written[texels].any() else 0.0
        x0[missing] = np.where(count[:, None] > 0, total / np.maximum(count, 1)[:, None],
                               fallback)
    return x0


def _figures(seams, points, texels, before, after) -> dict:
    return {"seam_edges": int(seams.count), "seam_points": int(points),
            "seam_texels": int(texels), "seam_error_before": round(before, 4),
            "seam_error_after": round(after, 4)}
