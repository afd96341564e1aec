"""Options of the tiling loop (repair rounds, geodesic relaxation, draws and failure bars), and
of every surface stage together (:class:`SurfaceOptions`), which the loop runs."""

from __future__ import annotations

from dataclasses import dataclass

from ...options_fields import CheckedOptions, knob, stage
from ..cut.options import CutOptions
from ..texture_mesh.options import TextureMeshOptions
from ..uv.options import UVOptions


@dataclass(frozen=True)
class RepairOptions(CheckedOptions):
    """Local repair of texture edges whose geodesics cross (:mod:`.repair`)."""

    # Rounds (slides, flips, bisections) before the tiling gives up: a slit tip takes three.
    max_rounds: int = knob(12, 0, 100)
    # A defective edge shorter than this x L is not bisected again (three halvings of L).
    min_bisect: float = knob(0.125, 0.001, 1.0)
    # A bisection too near another vertex splits its geodesic at these fractions instead.
    off_middle: tuple = knob((0.35, 0.65), 0.0, 1.0)
    # A flip needs each corner its new edge joins under this intrinsic angle (degrees).
    flip_max_corner_deg: float = knob(175.0, 90.0, 180.0)


@dataclass(frozen=True)
class GeodesicRelaxOptions(CheckedOptions):
    """Geodesic relaxation of the texture mesh after tiling (:mod:`.geodesic_relax`)."""

    # Run when the geodesic shape p95 of the triangles is above this...
    above_p95: float = knob(1.45, 1.0, 100.0)
    # ... moving the interior vertices of triangles distorted past this ...
    distortion: float = knob(1.2, 1.0, 100.0)
    # ... by this fraction of a step ...
    step: float = knob(0.8, 0.0, 1.0)
    # ... for up to this many rounds ...
    rounds: int = knob(3, 0, 20)
    # ... each lowering the UV map's conformal p95 by this.
    min_gain: float = knob(0.003, 0.0, 1.0)
    # A vertex whose edges then cross is put back, up to this many cuts a round.
    settle_tries: int = knob(3, 1, 20)


@dataclass(frozen=True)
class TilingOptions(CheckedOptions):
    """Every knob of the tiling loop."""

    repair: RepairOptions = stage(RepairOptions)
    relax: GeodesicRelaxOptions = stage(GeodesicRelaxOptions)
    # A tiling with broken_area of its surface or more mapped with conformal distortion over
    # broken_distortion smears its tiles: it fails like crossing geodesics.
    broken_distortion: float = knob(10.0, 1.0, 1e6)
    broken_area: float = knob(0.02, 0.0, 1.0)
    # A failed tiling suggests an edge length this many times the one it had.
    finer_hint: float = knob(0.7, 0.1, 1.0)
    # A draw that does not tile is followed by seed_tries - 1 other seeds, then the same at
    # finer lengths, at most finer_tries times.
    seed_tries: int = knob(3, 1, 100)
    finer_tries: int = knob(2, 0, 20)
    # Cut-off tips are refined only where patches of more than tip_wrapped_ratio times their
    # flat triangle's area cover tip_wrapped_area of the surface or more.
    tip_wrapped_ratio: float = knob(3.0, 1.0, 100.0)
    tip_wrapped_area: float = knob(0.01, 0.0, 1.0)


@dataclass(frozen=True)
class SurfaceOptions(CheckedOptions):
    """Every knob of the surface stages, by stage (``options.uv.mips.sweeps`` and so on;
    :class:`tritex.Options` adds the tiles)."""

    texture_mesh: TextureMeshOptions = stage(TextureMeshOptions)
    cut: CutOptions = stage(CutOptions)
    uv: UVOptions = stage(UVOptions)
    tiling: TilingOptions = stage(TilingOptions)
