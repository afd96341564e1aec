"""Options of the UV maps: the solves, the shared sides, free sides and the MIPS refinement."""

from __future__ import annotations

from dataclasses import dataclass

from ...errors import ParameterError
from ...options_fields import CheckedOptions, knob, stage

UV_METHODS = ("harmonic", "geodesic")


@dataclass(frozen=True)
class MipsOptions(CheckedOptions):
    """MIPS refinement of each patch's UVs (:mod:`.mips`): Gauss-Seidel sweeps of one Newton
    step per point (or per shared side point, gliding)."""

    # Sweeps at most; the gain bar ends most runs.
    sweeps: int = knob(60, 0, 10_000)
    # Each step halved up to this many times.
    backtracks: int = knob(10, 0, 60)
    # No face of a moved point's star falls below this x its UV area at the sweep's start.
    area_floor: float = knob(0.2, 0.0, 1.0)
    # A point stops when Newton's predicted decrease is below this x its star's energy.
    decrement: float = knob(1e-6, 0.0, 1.0)
    # A point moves only with a face of distortion above this around it...
    active: float = knob(1.2, 1.0, 100.0)
    # ... in a patch with a face above this (the other patches are not set up).
    patch_active: float = knob(1.5, 1.0, 100.0)
    # Sweeps end when one lowers the energy by under this fraction of it.
    sweep_gain: float = knob(1e-4, 0.0, 1.0)


@dataclass(frozen=True)
class UVOptions(CheckedOptions):
    """Every knob of the UV maps."""

    # Interior parameterisation of each patch: "harmonic" (mean-value) or "geodesic".
    method: str = "harmonic"
    # Solves run over whole patches of about this many unknowns, one factorisation each...
    block_unknowns: int = knob(50_000, 1, 10**12)
    # ... this many at a time.
    solve_threads: int = knob(2, 1, 256)
    # Free input-boundary sides: solves at most while a free point lies outside the tile.
    free_side_solves: int = knob(5, 1, 100)
    # Reparameterised shared sides step at least this x their arc-length step (monotone).
    side_min_step: float = knob(0.3, 0.01, 1.0)
    # Only patches whose flat triangle has conformal distortion above this, or area more than
    # side_reparam_area off it, get the sliding map.
    side_reparam_shape: float = knob(1.2, 1.0, 100.0)
    side_reparam_area: float = knob(0.2, 0.0, 10.0)
    mips: MipsOptions = stage(MipsOptions)

    def __post_init__(self):
        super().__post_init__()
        if self.method not in UV_METHODS:
            raise ParameterError(f"parameter 'UVOptions.method' - value '{self.method}' is not "
                                 f"one of {', '.join(UV_METHODS)}")
