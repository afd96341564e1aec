"""Paint the texels of a UV layout: each texel's surface point located on the cut mesh and the
atlas read over its footprint, in one pass over the texels.

The kernel and the per-texel helpers it inlines live in this one file: numba's disk cache
checks only the file of the function it compiled, so a helper edited elsewhere would leave a
stale kernel behind.
"""

from __future__ import annotations

import numpy as np

from .jit import pjit, prange
from .locate import closest_cut_face
from .pairs import face_pairs

# Texels per parallel block (each block has its own hint).
_BLOCK = 4096


def paint_texels(cut, frames, source, pyramid, raster, texels, filt, image):
    """Write the colour of each texel of ``texels`` into ``image``.

    Parameters
    ----------
    cut : CutFaces
    frames : UVFrames
        Of the user's triangles.
    source : (m,) int64
        Validated face of each user triangle, -1 for none (its texels are located by a
        closest-point query on the cut mesh).
    pyramid : Pyramid
        The atlas (RGB).
    raster : Raster
        Owner and barycentric coordinates of every texel.
    texels : (k,) int64
        Flat indices of the texels to paint (all with an owner).
    filt : tuple
        ``(samples, max_samples, filter_px)`` (:class:`BakeOptions`).
    image : (h * w, 3) float32
        Written in place.

    Returns
    -------
    foot : (k,) float32
        Each texel's footprint: atlas pixels per texel step, the longer axis.
    painted : (k,) bool
        False where no cut face could be found (the texel is left as it was).
    """
    if pyramid.channels != 3:
        raise ValueError(f"the atlas has {pyramid.channels} channels; the bake reads RGB")
    pairs = face_pairs(cut, frames, source)
    owner = raster.owner
    forced = np.zeros(0, np.int64)  # texel -> cut face, for triangles without candidates
    if (pairs.start[1:] == pairs.start[:-1]).any():
        forced = np.full(len(texels), -1, np.int64)
        lost = np.flatnonzero(pairs.start[owner[texels] + 1] == pairs.start[owner[texels]])
        forced[lost] = closest_cut_face(cut, frames.point(owner[texels[lost]],
                                                          raster.bary[texels[lost]]
                                                          .astype(np.float64)))
    kernel = pjit(_paint_kernel, gradient, locate_in, locate_pair, level_read, sample_one)
    foot = np.zeros(len(texels), np.float32)
    painted = np.zeros(len(texels), np.bool_)
    kernel(texels, owner, raster.bary, forced,
           (pairs.start, pairs.bary, pairs.atlas, pairs.jac),
           (frames.origin, frames.e1, frames.e2, frames.dpdx, frames.dpdy),
           (cut.origin, cut.e1, cut.e2, cut.gram_inv, cut.atlas),
           (int(filt[0]), int(filt[1]), float(filt[2])), (pyramid.data, pyramid.levels),
           image, foot, painted)
    return foot, painted


def _paint_kernel(texels, owner, bary, forced, pairs, frames, cut, filt, pyramid, image, foot,
                  painted):
    k = texels.shape[0]
    jac = pairs[3]
    for block in prange((k + _BLOCK - 1) // _BLOCK):
        hint = -1
        for t in range(block * _BLOCK, min(k, (block + 1) * _BLOCK)):
            q = texels[t]
            f, b1, b2 = owner[q], np.float64(bary[q, 0]), np.float64(bary[q, 1])
            if forced.shape[0] and forced[t] >= 0:
                ok, cx, cy, jxx, jxy, jyx, jyy = locate_in(f, b1, b2, forced[t], frames, cut)
                if not ok:
                    continue
            else:
                p = locate_pair(f, b1, b2, hint, pairs)
                if p < 0:
                    continue
                hint = p
                a = pairs[2]
                cx = a[p, 0, 0] + a[p, 0, 1] * b1 + a[p, 0, 2] * b2
                cy = a[p, 1, 0] + a[p, 1, 1] * b1 + a[p, 1, 2] * b2
                jxx, jxy, jyx, jyy = jac[p, 0, 0], jac[p, 0, 1], jac[p, 1, 0], jac[p, 1, 1]
            painted[t] = True
            image[q, 0], image[q, 1], image[q, 2] = sample_one(cx, cy, jxx, jxy, jyx, jyy, filt,
                                                               pyramid)
            foot[t] = max(np.sqrt(jxx * jxx + jyx * jyx), np.sqrt(jxy * jxy + jyy * jyy))


def locate_pair(f, b1, b2, hint, pairs):
    """Numba helper: the pair of user triangle ``f`` whose cut face holds the texel at
    ``(b1, b2)`` best (largest smallest barycentric coordinate), or -1 when it has none.

    ``pairs`` is ``(start, bary, atlas, jac)`` of :class:`FacePairs`; a pair ``hint`` (the
    previous texel's, or -1) of the same triangle that holds the point is taken at once.
    """
    start, bary = pairs[0], pairs[1]
    lo, hi = start[f], start[f + 1]
    if lo <= hint < hi:
        s1 = bary[hint, 0, 0] + bary[hint, 0, 1] * b1 + bary[hint, 0, 2] * b2
        s2 = bary[hint, 1, 0] + bary[hint, 1, 1] * b1 + bary[hint, 1, 2] * b2
        if min(1.0 - s1 - s2, min(s1, s2)) >= 0.0:
            return hint
    best, best_score = -1, -np.inf
    for p in range(lo, hi):
        s1 = bary[p, 0, 0] + bary[p, 0, 1] * b1 + bary[p, 0, 2] * b2
        s2 = bary[p, 1, 0] + bary[p, 1, 1] * b1 + bary[p, 1, 2] * b2
        score = min(1.0 - s1 - s2, min(s1, s2))
        if score > best_score:
            best, best_score = p, score
    return best


def locate_in(f, b1, b2, o, frames, cut):
    """Numba helper: the texel at barycentric ``(b1, b2)`` of user triangle ``f`` projected
    into cut face ``o`` (the nearest to it, for texels whose triangle has no validated face).

    ``frames`` is ``(origin, e1, e2, dpdx, dpdy)`` of :class:`UVFrames`, ``cut`` is
    ``(origin, e1, e2, gram_inv, atlas)`` of :class:`CutFaces`. Returns
    ``(ok, cx, cy, jxx, jxy, jyx, jyy)``: the atlas position and the atlas pixels per texel
    step (right: ``(jxx, jyx)``, down: ``(jxy, jyy)``); ``ok`` False for a degenerate face.
    """
    f_origin, f_e1, f_e2, f_dx, f_dy = frames
    origin, e1, e2, ginv, atlas = cut
    if ginv[o, 0, 0] == 0.0 and ginv[o, 1, 1] == 0.0:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    r0 = f_origin[f, 0] + f_e1[f, 0] * b1 + f_e2[f, 0] * b2 - origin[o, 0]
    r1 = f_origin[f, 1] + f_e1[f, 1] * b1 + f_e2[f, 1] * b2 - origin[o, 1]
    r2 = f_origin[f, 2] + f_e1[f, 2] * b1 + f_e2[f, 2] * b2 - origin[o, 2]
    a = r0 * e1[o, 0] + r1 * e1[o, 1] + r2 * e1[o, 2]
    b = r0 * e2[o, 0] + r1 * e2[o, 1] + r2 * e2[o, 2]
    s1 = ginv[o, 0, 0] * a + ginv[o, 0, 1] * b
    s2 = ginv[o, 1, 0] * a + ginv[o, 1, 1] * b
    ds = gradient(f_dx, f, o, e1, e2, ginv) + gradient(f_dy, f, o, e1, e2, ginv)
    ax1, ax2 = atlas[o, 1, 0] - atlas[o, 0, 0], atlas[o, 2, 0] - atlas[o, 0, 0]
    ay1, ay2 = atlas[o, 1, 1] - atlas[o, 0, 1], atlas[o, 2, 1] - atlas[o, 0, 1]
    return (True, atlas[o, 0, 0] + ax1 * s1 + ax2 * s2, atlas[o, 0, 1] + ay1 * s1 + ay2 * s2,
            ax1 * ds[0] + ax2 * ds[1], ax1 * ds[2] + ax2 * ds[3],
            ay1 * ds[0] + ay2 * ds[1], ay1 * ds[2] + ay2 * ds[3])


def gradient(step, f, o, e1, e2, ginv):
    """Numba helper: the change of cut face ``o``'s barycentric coordinates 1 and 2 per
    surface motion ``step[f]`` (3,)."""
    a = step[f, 0] * e1[o, 0] + step[f, 1] * e1[o, 1] + step[f, 2] * e1[o, 2]
    b = step[f, 0] * e2[o, 0] + step[f, 1] * e2[o, 1] + step[f, 2] * e2[o, 2]
    return ginv[o, 0, 0] * a + ginv[o, 0, 1] * b, ginv[o, 1, 0] * a + ginv[o, 1, 1] * b


def sample_one(cx, cy, jxx, jxy, jyx, jyy, filt, pyramid):
    """Numba helper: the mean RGB colour over one texel's footprint in the atlas.

    ``(cx, cy)`` is the atlas pixel position of the texel centre (x right, y down, pixel
    centres at +0.5); ``(jxx, jyx)`` and ``(jxy, jyy)`` the atlas pixels per texel step right
    and down. ``filt`` is ``(samples, max_samples, width)``: ``n x n`` stratified samples
    (``n = samples``, more up to ``max_samples`` where the footprint is wider than the
    coarsest level's pixel) over ``width`` texels (1: a box over the texel; wider: a tent),
    each read trilinearly at the mip level of its ``width / n`` share of the footprint.
    ``pyramid`` is ``(data, levels)`` of a 3-channel :class:`Pyramid`. Returns ``(r, g, b)``.
    """
    samples, max_samples, width = filt
    data, levels = pyramid
    top = levels.shape[0] - 1
    coarse = float(1 << top)  # level-0 pixels per pixel of the coarsest level
    foot = np.sqrt(max(jxx * jxx + jyx * jyx, jxy * jxy + jyy * jyy)) * width
    n = samples
    if foot > n * coarse:
        n = min(max_samples, int(np.ceil(foot / coarse)))
    lod = min(max(np.log2(max(foot / n, 1e-30)), 0.0), float(top))
    l0 = min(int(lod), top)
    l1 = min(l0 + 1, top)
    frac = lod - l0
    r = g = b = total = 0.0
    for i in range(n):
        ox = ((i + 0.5) / n - 0.5) * width
        for j in range(n):
            oy = ((j + 0.5) / n - 0.5) * width
            w = 1.0
            if width > 1.0:  # a tent over the width
                w = (1.0 - abs(ox) / (0.5 * width)) * (1.0 - abs(oy) / (0.5 * width))
            total += w
            x, y = cx + jxx * ox + jxy * oy, cy + jyx * ox + jyy * oy
            r0, g0, b0 = level_read(data, levels, l0, x, y)
            r1, g1, b1 = level_read(data, levels, l1, x, y) if frac > 0.0 else (r0, g0, b0)
            r += w * (r0 + (r1 - r0) * frac)
            g += w * (g0 + (g1 - g0) * frac)
            b += w * (b0 + (b1 - b0) * frac)
    return r / total, g / total, b / total


def level_read(data, levels, lvl, x, y):
    """Numba helper: the bilinear RGB read of mip level ``lvl`` at level-0 pixel position
    ``(x, y)``, clamped to the edge."""
    offset, h, wd = levels[lvl, 0], levels[lvl, 1], levels[lvl, 2]
    scale = 1.0 / (1 << lvl)
    u = min(max(x * scale - 0.5, 0.0), wd - 1.0)
    v = min(max(y * scale - 0.5, 0.0), h - 1.0)
    x0, y0 = min(int(u), max(wd - 2, 0)), min(int(v), max(h - 2, 0))
    x1, y1 = min(x0 + 1, wd - 1), min(y0 + 1, h - 1)
    gx, gy = u - x0, v - y0
    p00, p01 = offset + (y0 * wd + x0) * 3, offset + (y0 * wd + x1) * 3
    p10, p11 = offset + (y1 * wd + x0) * 3, offset + (y1 * wd + x1) * 3
    w00, w01, w10, w11 = (1 - gx) * (1 - gy), gx * (1 - gy), (1 - gx) * gy, gx * gy
    return (w00 * data[p00] + w01 * data[p01] + w10 * data[p10] + w11 * data[p11],
            w00 * data[p00 + 1] + w01 * data[p01 + 1] + w10 * data[p10 + 1]
            + w11 * data[p11 + 1],
            w00 * data[p00 + 2] + w01 * data[p01 + 2] + w10 * data[p10 + 2]
            + w11 * data[p11 + 2])
