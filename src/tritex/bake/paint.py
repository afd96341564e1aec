"""Paint the texels of a UV layout: each texel's surface point located on the cut mesh and the
atlas read over its footprint, in one pass over the texels."""

from __future__ import annotations

import numpy as np

from .jit import pjit, prange
from .locate import closest_cut_face, gradient, locate_in
from .pairs import face_pairs, locate_pair
from .sample import level_read, sample_one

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
