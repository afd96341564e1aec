"""Fill the user's UV layout with the tiled texture: every texel centre in a UV triangle (and
a rim around the charts) takes the colour of its surface point, filtered over its footprint in
the atlas; the rest is padded."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dilate import dilate
from .locate import CutFaces, locate_texels, match_faces
from .raster import rasterize
from .sample import mip_pyramid, sample_footprints
from .shells import uv_shells


@dataclass(frozen=True, eq=False)
class BakedImage:
    """The baked texture and what it took.

    Attributes
    ----------
    image : (size, size, 3) uint8
        Row 0 at the top (glTF v = 0).
    figures : dict
        ``texels`` (centres inside a UV triangle), ``rim_texels``, ``unwritten_texels`` (inside
        a chart but with no colour), ``texels_by_closest_point`` (of user faces with no match
        in the tiled copy), ``unmatched_faces``, ``shells``, ``mirrored_shells``,
        ``overlapping_shells``, ``shared_texels``, ``footprint_px_p50`` / ``_p95`` (atlas
        pixels per texel).
    """

    image: np.ndarray
    figures: dict


def bake_image(result, positions, triangles, uv, options, name: str = "<mesh>") -> BakedImage:
    """Bake ``result``'s texture into the layout ``uv`` of a mesh that lies on ``result.mesh``.

    Parameters
    ----------
    result : Result
        From :func:`tritex.texture` on this mesh.
    positions : (n, 3) float64
    triangles : (m, 3) int64
    uv : (n, 2) float64
        glTF convention (v down).
    options : BakeOptions
    name : str
        Named in messages.

    Returns
    -------
    BakedImage
    """
    size = options.size
    shells = uv_shells(positions, triangles, uv)
    uv_px = uv[triangles] * float(size)
    raster = rasterize(uv_px, shells.label, shells.count, size, size, options.rim_px, name)
    source = match_faces(positions, triangles, result.mesh, options.match_rel)
    cut = CutFaces.of(result)
    pyramid = mip_pyramid(result.textured.atlas, options.max_lod)
    frame = _uv_frames(positions, triangles, uv_px)
    texels = np.flatnonzero(raster.owner >= 0)
    colour = np.zeros((len(texels), 3), np.float32)
    foot = np.zeros(len(texels), np.float32)
    for lo in range(0, len(texels), options.chunk):
        k = texels[lo:lo + options.chunk]
        face = raster.owner[k].astype(np.int64)
        b = raster.bary[k].astype(np.float64)
        origin, e1, e2, dpdx, dpdy = (a[face] for a in frame)
        point = origin + e1 * b[:, :1] + e2 * b[:, 1:]
        centre, jac = locate_texels(cut, point, dpdx, dpdy, source[face])
        colour[lo:lo + len(k)] = sample_footprints(pyramid, centre, jac, options.samples,
                                                   options.max_samples, options.filter_px)
        foot[lo:lo + len(k)] = np.maximum(np.linalg.norm(jac[:, :, 0], axis=1),
                                          np.linalg.norm(jac[:, :, 1], axis=1))
    finite = np.isfinite(colour).all(axis=1)
    image = np.zeros((size * size, 3), np.float32)
    image[texels[finite]] = colour[finite]
    written = np.zeros(size * size, bool)
    written[texels[finite]] = True
    import os
    if os.environ.get("SEAMS", "1") == "1":
        from .seams import seam_edges
        from .seam_erasure import erase_seams
        se = seam_edges(positions, triangles, uv, size, size)
        pre = dilate(image.reshape(size, size, 3), written.reshape(size, size), max(options.padding, 2))
        if os.environ.get("DUMP"):
            np.savez(os.environ["DUMP"], pre=pre, inside=raster.inside, a0=se.a0, a1=se.a1, b0=se.b0, b1=se.b1)
        wgt = np.where(raster.inside, float(os.environ.get("DW", "1e-3")), float(os.environ.get("RW", "1e-6")))
        import time; t0 = time.perf_counter()
        er = erase_seams(pre, se, wgt, float(os.environ.get("PT", "3")))
        print("erase", time.perf_counter() - t0, er.figures)
        image = pre.reshape(-1, 3).copy()
        image[er.texels] = er.values
        written = written.copy()
        written[er.texels] = True
    image = dilate(image.reshape(size, size, 3), written.reshape(size, size), options.padding)
    inside = raster.inside[texels]
    by_closest = source[raster.owner[texels]] < 0
    figures = {
        "texels": int(inside.sum()),
        "rim_texels": int((~inside).sum()),
        "unwritten_texels": int((inside & ~finite).sum()),
        "texels_by_closest_point": int(by_closest.sum()),
        "unmatched_faces": int((source < 0).sum()),
        "shells": shells.count,
        "mirrored_shells": int(shells.mirrored.sum()),
        "overlapping_shells": int(raster.shell_overlaps.sum()),
        "shared_texels": raster.overlap_texels,
        "footprint_px_p50": round(float(np.median(foot[inside])), 3) if inside.any() else 0.0,
        "footprint_px_p95": round(float(np.percentile(foot[inside], 95)), 3)
        if inside.any() else 0.0,
    }
    return BakedImage(np.clip(np.rint(image), 0, 255).astype(np.uint8), figures)


def _uv_frames(positions, triangles, uv_px):
    """Per user triangle: corner 0, edges 1 and 2 (each (m, 3)), and the surface motion per
    texel step right and down (each (m, 3)); zero where the UV triangle is degenerate."""
    p = positions[triangles]
    origin, e1, e2 = p[:, 0], p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    a, b = uv_px[:, 1] - uv_px[:, 0], uv_px[:, 2] - uv_px[:, 0]
    det = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    inv_det = np.divide(1.0, det, out=np.zeros_like(det), where=np.abs(det) > 1e-12)
    # (b1, b2) = M^-1 (x - x0) with M = [a b] (columns): M^-1 = [[b_y, -b_x], [-a_y, a_x]] / det.
    db1 = np.stack([b[:, 1], -b[:, 0]], axis=1) * inv_det[:, None]  # d b1 / d(x, y)
    db2 = np.stack([-a[:, 1], a[:, 0]], axis=1) * inv_det[:, None]  # d b2 / d(x, y)
    dpdx = e1 * db1[:, :1] + e2 * db2[:, :1]
    dpdy = e1 * db1[:, 1:] + e2 * db2[:, 1:]
    return origin, e1, e2, dpdx, dpdy
