"""Every knob of tritex in one tree of options, by stage: ``Options().uv.mips.sweeps``.

Each stage keeps its own options dataclass with its defaults (``surface/texture_mesh/options.py``
and so on); this one only gathers them. The command line sets any knob by its dotted name
(``--option uv.mips.sweeps=80``); ``tritex options`` lists them all with their defaults.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import ParameterError
from .options_fields import knob_values, stage, with_overrides
from .surface.tiling.options import SurfaceOptions
from .tiles.options import TileOptions


@dataclass(frozen=True)
class Options(SurfaceOptions):
    """The options of every stage: ``texture_mesh``, ``cut``, ``uv``, ``tiling`` and ``tiles``.

    Examples
    --------
    >>> from tritex import Options, UVOptions
    >>> Options(uv=UVOptions(method="geodesic")).uv.mips.sweeps
    60
    """

    tiles: TileOptions = stage(TileOptions)


def parsed_options(pairs, options: Options | None = None) -> Options:
    """``options`` (default :class:`Options`) with the ``KEY=VALUE`` strings of ``pairs`` set.

    Raises
    ------
    ParameterError
        A pair without ``=``, a key that names no knob, or a value out of its range.
    """
    overrides = {}
    for pair in pairs or ():
        key, sep, value = pair.partition("=")
        if not sep or not key.strip():
            raise ParameterError(f"parameter '--option' - value '{pair}' is not KEY=VALUE, "
                                 "for example uv.mips.sweeps=80 (tritex options lists the keys)")
        overrides[key.strip()] = value.strip()
    return with_overrides(options or Options(), overrides)


__all__ = ["Options", "knob_values", "parsed_options"]
