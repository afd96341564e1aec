"""The bake's knobs, with their defaults, in one place (shared/STYLE.md item 7)."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ParameterError, check_range

UV_MODES = ("existing", "auto")


@dataclass(frozen=True)
class BakeOptions:
    """How :func:`tritex.bake` fills the user's texture.

    Attributes
    ----------
    size : int
        Edge of the square baked image in texels (``--size``); with ``uv="auto"``, the image
        the unwrap packs into.
    padding : int
        Texels of dilation around every chart (``--padding``), so that bilinear filtering and
        mipmaps do not bleed the background into the charts.
    samples : int
        Supersamples per texel along each axis (``samples**2`` in all), each read from the
        atlas's mip level for its share of the texel's footprint (1: one trilinear read at
        the texel's footprint, as a GPU filters).
    filter_px : float
        Width of the texel's filter in texels: 1 is a box over the texel, wider a tent.
    rim_px : float
        Texels whose centre lies outside every UV triangle but within this distance (texels)
        of one get that triangle's colour, extrapolated in its plane: the chart edge then
        filters like its interior.
    max_lod : int
        Coarsest atlas mip level read. Past level 3 the atlas's 8-pixel gutters are under a
        texel and neighbouring tiles mix, so a coarser footprint takes more supersamples
        instead (up to ``max_samples`` per axis).
    max_samples : int
        Cap on the supersamples per axis that a coarse footprint asks for.
    match_rel : float
        A user face is matched to the tiled copy's face under its centroid when they are this
        close (fraction of the bounding-box diagonal) and nearly parallel; otherwise each of its
        texels is located by a closest-point query on the cut mesh.
    auto_density : float
        With ``uv="auto"``: texels per tile edge over the tile atlas's pixels per tile edge
        (1: features as sharp as in the atlas), lowered to what fits in ``size``.
    erase_seams : bool
        Make the bilinear reads on the two sides of every UV seam agree
        (:mod:`tritex.bake.seam_erasure`).
    seam_points : float
        Constraint points per texel of seam length.
    seam_weight : float
        Weight that keeps a texel the seams read near its baked value, against 1 for each
        point's mismatch: smaller erases the seams more exactly and changes the texels more.
    seam_rim_weight : float
        The same for texels whose centre lies outside every chart (only the seams read them).
    """

    size: int = 2048  # texels per image edge
    padding: int = 8  # texels of dilation around charts
    samples: int = 1  # supersamples per axis
    filter_px: float = 1.0  # filter width in texels
    rim_px: float = 1.5  # texels beyond chart edges evaluated exactly
    max_lod: int = 3  # coarsest mip level sampled
    max_samples: int = 8  # supersample cap per axis for coarse footprints
    match_rel: float = 1e-5  # user face -> tiled face match distance (of the diagonal)
    auto_density: float = 1.0  # auto unwrap: texel density over the atlas's
    erase_seams: bool = True  # seam erasure on
    seam_points: float = 2.0  # constraint points per texel of seam
    seam_weight: float = 1e-2  # data term inside charts
    seam_rim_weight: float = 1e-2  # data term outside charts

    def __post_init__(self):
        check_range("size", self.size, 16, 16384, integer=True)
        check_range("padding", self.padding, 0, 256, integer=True)
        check_range("samples", self.samples, 1, 16, integer=True)
        check_range("filter_px", self.filter_px, 0.5, 8.0)
        check_range("rim_px", self.rim_px, 0.0, 8.0)
        check_range("max_lod", self.max_lod, 0, 16, integer=True)
        check_range("max_samples", self.max_samples, self.samples, 64, integer=True)
        check_range("match_rel", self.match_rel, 0.0, 0.1)
        check_range("auto_density", self.auto_density, 0.01, 4.0)
        if not isinstance(self.erase_seams, bool):
            raise ParameterError(f"parameter 'erase_seams' - value '{self.erase_seams!r}' is "
                                 "not True or False")
        check_range("seam_points", self.seam_points, 0.5, 16.0)
        check_range("seam_weight", self.seam_weight, 1e-12, 1e3)
        check_range("seam_rim_weight", self.seam_rim_weight, 1e-12, 1e3)


def check_uv_mode(uv) -> None:
    """Refuse a ``uv`` that is not None, ``"existing"`` or ``"auto"``."""
    if uv is not None and uv not in UV_MODES:
        raise ParameterError(
            f"parameter 'uv' - value '{uv}' is not one of {', '.join(UV_MODES)}"
        )
