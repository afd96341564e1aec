"""Named looks: a kind of field (Worley or Perlin) with its parameters and colour ramp."""

from __future__ import annotations

from ..errors import ParameterError
from .perlin import PerlinStyle
from .ramps import hex_ramp
from .worley import WorleyStyle

PRESETS = {
    # The paper's liver cells (Figure 12): rounded pink cells with dark membranes.
    "cells": WorleyStyle(density=36, ramp=hex_ramp("#b8545a", "#d77a7a", "#e8a08e"),
                         edge_colour=(0.35, 0.08, 0.12), edge_width=0.05, edge_soft=0.22,
                         dome=0.35),
    # Reptile scales: domes shaded from a light centre to a dark rim and a soft seam.
    "scales": WorleyStyle(density=44, ramp=hex_ramp("#4f7a3a", "#7da24a", "#a9c46a"),
                          edge_colour=(0.12, 0.2, 0.08), edge_width=0.0, edge_soft=0.3,
                          dome=0.7),
    # Flagstones: large stones of varied greys and browns, soft mortar joints.
    "stone": WorleyStyle(density=20, ramp=hex_ramp("#6f6a62", "#8f877a", "#a39a8a", "#7d7468"),
                         edge_colour=(0.30, 0.28, 0.26), edge_width=0.07, edge_soft=0.12,
                         dome=0.25),
    # Dry mud: a light, slightly varied ground split by thin dark cracks.
    "cracks": WorleyStyle(density=26, ramp=hex_ramp("#b39b78", "#c4ab86", "#cdb792"),
                          edge_colour=(0.23, 0.17, 0.12), edge_width=0.06, edge_soft=0.2,
                          dome=0.12),
    # Perlin-type noise on the triangular lattice.
    # Fractal sum: soft clouds of earth tones.
    "fbm": PerlinStyle(frequency=5, octaves=5, ramp=hex_ramp("#3d5a3a", "#7f8f5a", "#c9c08a"),
                       mode="fbm", contrast=0.75),
    # Sum of absolute values: billowy, ridged rock.
    "turbulence": PerlinStyle(frequency=5, octaves=5,
                              ramp=hex_ramp("#2b2622", "#6b5d4f", "#b7a58c", "#e8dcc4"),
                              mode="turbulence", contrast=0.45),
    # Veins: a sine of the fractal sum through a white-grey ramp.
    "marble": PerlinStyle(frequency=5, octaves=5, ramp=hex_ramp("#4a4a52", "#c9c6c0", "#f4f1ea"),
                          mode="marble", contrast=0.45, veins=0.45),
    # Glowing cracks in dark crust: sharpened turbulence through a black-red-yellow ramp.
    "lava": PerlinStyle(frequency=5, octaves=5,
                        ramp=hex_ramp("#140a08", "#3a1408", "#b8300a", "#ff8c1a", "#ffe070"),
                        mode="lava", gain=0.55, contrast=0.35),
}

DEFAULT_PRESET = {"worley": "cells", "perlin": "fbm"}


def preset_kind(style) -> str:
    """``"worley"`` or ``"perlin"``: the kind of field a style drives."""
    return "worley" if isinstance(style, WorleyStyle) else "perlin"


def get_preset(name: str, kind=None):
    """The style named ``name``; ``kind`` (if given) must match it.

    Raises
    ------
    ParameterError
        An unknown name, or one of another kind.
    """
    if name not in PRESETS:
        raise ParameterError(
            f"parameter 'preset' - value '{name}' is not one of {', '.join(sorted(PRESETS))}"
        )
    style = PRESETS[name]
    if kind is not None and preset_kind(style) != kind:
        names = ", ".join(sorted(n for n, s in PRESETS.items() if preset_kind(s) == kind))
        raise ParameterError(
            f"parameter 'preset' - value '{name}' is a {preset_kind(style)} preset, not {kind} "
            f"(choose one of {names})"
        )
    return style
