"""Texture mesh and tiling together, with other draws where the first does not tile.

The texture mesh is a random draw (the phase of each boundary loop's samples, the remesher's
start), and its repair (:mod:`~tritex.surface.tiling.repair`) is local: on a scan whose holes have
torn, sawtooth rims, or on limbs about as thin as the scale, some draws leave geodesic edges
that still cross after every round while the next draw tiles (docs/decisions.md, draws). A draw
whose patches smear their tiles over parts thinner than the scale fails too (see
``loop._refuse_smeared``). So a draw
that does not tile is followed by ``TilingOptions.seed_tries - 1`` others at the same scale (seeds
``seed + 1, ...``), then by the same at lengths ``RemeshOptions.refine_factor`` times finer, at
most ``finer_tries`` times; the result says which draws failed and why. Deterministic given
the seed.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

from ...errors import TilingError
from ..texture_mesh.build import resolve_edge_length, texture_mesh
from ..texture_mesh.triangulation import TextureMesh
from .loop import FINER_SCALE, Tiling, tile_surface
from .options import SurfaceOptions


@dataclass(frozen=True)
class TilingAttempt:
    """A texture mesh draw that did not tile."""

    seed: int  # the texture mesh's seed
    edge_length: float  # its target edge length, mesh units
    reason: str  # the tiling's error message


@dataclass(frozen=True, eq=False)
class TiledSurface:
    """A tiling and the draws it took.

    Attributes
    ----------
    texture_mesh : TextureMesh
        The texture mesh as drawn, before the tiling's repairs (``tiling.texture_mesh`` is the
        one the patches follow).
    tiling : Tiling
    seed : int
        The texture mesh seed that tiled.
    failed : tuple of TilingAttempt
        Earlier draws that did not tile, in the order tried (empty for most meshes).
    """

    texture_mesh: TextureMesh
    tiling: Tiling
    seed: int
    failed: tuple = ()

    def notes(self) -> list[str]:
        """One sentence per thing the user should know: a finer scale or another seed used."""
        if not self.failed:
            return []
        first = self.failed[0]
        used = self.texture_mesh.edge_length
        finer = used < first.edge_length
        what = (f"edge length {used:.4g} instead of {first.edge_length:.4g}" if finer
                else f"seed {self.seed} instead of {first.seed}")
        why = first.reason.split(": ", 1)[-1].split(f"; {FINER_SCALE}")[0]
        return [f"the texture mesh was drawn {len(self.failed) + 1} times ({what}): the first "
                f"did not tile ({why})"]


def tiled_surface(mesh, *, edge_length=None, scale=None, patches=None, seed: int = 0,
                  options: SurfaceOptions | None = None, stages=None) -> TiledSurface:
    """Lay a texture mesh on ``mesh`` and tile it (:func:`~tritex.surface.texture_mesh`, then
    :func:`~tritex.surface.tile_surface`), drawing again where a draw does not tile.

    Parameters
    ----------
    mesh : Mesh
    edge_length, scale, patches :
        Exactly one size control; see :func:`~tritex.surface.texture_mesh`.
    seed : int
        The first draw's seed.
    options : SurfaceOptions, optional
        Every surface stage's knobs (defaults when not given).
    stages : Stages, optional
        Times the ``texture_mesh`` and ``tiling`` stages (summed over draws).

    Returns
    -------
    TiledSurface

    Raises
    ------
    TilingError
        No draw tiled; the message is the last draw's (it names a finer scale).
    ParameterError, MeshError
        As :func:`~tritex.surface.texture_mesh` and :func:`~tritex.surface.tile_surface`.
    """

    options = options or SurfaceOptions()
    o = options.tiling
    length = resolve_edge_length(mesh, edge_length=edge_length, scale=scale, patches=patches)
    stage = stages.stage if stages is not None else (lambda *a: contextlib.nullcontext())
    failed = []
    for _ in range(o.finer_tries + 1):
        for k in range(o.seed_tries):
            draw = (seed + k) % 2**32
            with stage("texture_mesh", "texture mesh"):
                tm = texture_mesh(mesh, edge_length=length, seed=draw,
                                  options=options.texture_mesh)
            try:
                with stage("tiling", "geodesics, cut, UV"):
                    tiling = tile_surface(mesh, tm, options=options)
            except TilingError as err:
                failed.append(TilingAttempt(draw, float(length), str(err)))
                continue
            return TiledSurface(tm, tiling, draw, tuple(failed))
        length /= options.texture_mesh.remesh.refine_factor
    raise TilingError(f"{failed[-1].reason}; {len(failed)} texture meshes were drawn, at edge "
                      f"lengths {failed[0].edge_length:.4g} to {failed[-1].edge_length:.4g}")
