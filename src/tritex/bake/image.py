"""Fill the user's UV layout with the tiled texture: every texel centre in a UV triangle (and
a rim around the charts) takes the colour of its surface point, filtered over its footprint in
the atlas; the rest is padded."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dilate import dilate
from .locate import CutFaces, match_faces, uv_frames
from .paint import paint_texels
from .raster import rasterize
from .sample import mip_pyramid
from .seam_erasure import erase_seams
from .seams import seam_edges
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
        pixels per texel), and the seam erasure's (:class:`~.seam_erasure.ErasedSeams`).
    """

    image: np.ndarray
    figures: dict


def bake_image(result, positions, triangles, uv, options, name: str = "<mesh>") -> BakedImage:
    """Bake ``result``'s texture into the layout ``uv`` of a mesh that lies on ``result.mesh``.

    Texels are painted, the seams erased (:mod:`.seam_erasure`), then the charts padded
    around everything painted or solved.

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
    texels = np.flatnonzero(raster.owner >= 0)
    image = np.zeros((size * size, 3), np.float32)
    foot, painted = paint_texels(CutFaces.of(result), uv_frames(positions, triangles, uv_px),
                                 source, mip_pyramid(result.textured.atlas, options.max_lod),
                                 raster, texels, (options.samples, options.max_samples,
                                                  options.filter_px), image)
    written = np.zeros(size * size, bool)
    written[texels[painted]] = True
    seam_figures = {}
    if options.erase_seams:
        erased = erase_seams(image.reshape(size, size, 3), written,
                             seam_edges(positions, triangles, uv, size, size), raster.inside,
                             (options.seam_weight, options.seam_rim_weight),
                             options.seam_points)
        image[erased.texels] = erased.values
        written[erased.texels] = True  # the padding keeps what the seams read
        seam_figures = erased.figures
    image = dilate(image.reshape(size, size, 3), written.reshape(size, size), options.padding)
    np.clip(image, 0, 255, out=image)
    inside = raster.inside[texels]
    figures = {
        "texels": int(inside.sum()),
        "rim_texels": int((~inside).sum()),
        "unwritten_texels": int((inside & ~painted).sum()),
        "texels_by_closest_point": int((source[raster.owner[texels]] < 0).sum()),
        "unmatched_faces": int((source < 0).sum()),
        "shells": shells.count,
        "mirrored_shells": int(shells.mirrored.sum()),
        "overlapping_shells": int(raster.shell_overlaps.sum()),
        "shared_texels": raster.overlap_texels,
        **_footprint_figures(foot[inside]),
        **seam_figures,
    }
    return BakedImage(np.rint(image, out=image).astype(np.uint8), figures)


def _footprint_figures(foot) -> dict:
    if not len(foot):
        return {"footprint_px_p50": 0.0, "footprint_px_p95": 0.0}
    p50, p95 = np.percentile(foot, [50, 95])
    return {"footprint_px_p50": round(float(p50), 3), "footprint_px_p95": round(float(p95), 3)}
