"""Options of the cut: tracing the texture edges as geodesics and opening flat faces."""

from __future__ import annotations

from dataclasses import dataclass

from ...options_fields import CheckedOptions, knob, stage


@dataclass(frozen=True)
class GeodesicOptions(CheckedOptions):
    """Tracing texture edges as geodesics (:mod:`.geodesics`)."""

    # Repair rounds trace their few new edges on the faces within this many chord lengths of
    # each edge's midpoint, not on the whole mesh...
    region: float = knob(2.0, 0.01, 100.0)
    # ... up to this many edges a round (more are traced by boxes or one solver).
    local_max_edges: int = knob(500, 0, 10**6)
    # A refined mesh of this many faces or more is traced box by box in worker processes...
    chunked_faces: int = knob(300_000, 1000, 10**9)
    # ... each box holding about this many faces.
    chunk_faces: int = knob(60_000, 1000, 10**9)
    # A region holds the cells of its texture vertices and of those this many edges away.
    cell_rings: int = knob(2, 0, 20)
    # Processes tracing those boxes at once (no more than the machine's cores).
    workers: int = knob(2, 1, 256)


@dataclass(frozen=True)
class CutOptions(CheckedOptions):
    """Every knob of the cut."""

    geodesics: GeodesicOptions = stage(GeodesicOptions)
    # Passes splitting faces with all three corners on one patch side (flat in UV).
    flat_face_passes: int = knob(4, 0, 64)
