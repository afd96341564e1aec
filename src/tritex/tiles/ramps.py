"""Colour ramps: piecewise-linear maps from [0, 1] to RGB."""

from __future__ import annotations

import colorsys
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError


@dataclass(frozen=True)
class Ramp:
    """A colour ramp.

    Attributes
    ----------
    stops : tuple of (float, (r, g, b))
        Positions in [0, 1], increasing, with colours in [0, 1].
    """

    stops: tuple

    def __post_init__(self):
        pos = [float(p) for p, _ in self.stops]
        if len(pos) < 2 or pos != sorted(pos) or pos[0] < 0 or pos[-1] > 1:
            raise ParameterError(
                f"parameter 'ramp' - positions {pos} must be at least two, increasing, in 0-1"
            )
        for _, c in self.stops:
            if len(c) != 3 or not all(0.0 <= float(v) <= 1.0 for v in c):
                raise ParameterError(f"parameter 'ramp' - colour {c} must be 3 values in 0-1")

    def __call__(self, t) -> np.ndarray:
        """(k, 3) float64 colours at (k,) positions (clipped to [0, 1])."""
        t = np.clip(np.asarray(t, dtype=np.float64), 0.0, 1.0)
        pos = np.array([p for p, _ in self.stops])
        col = np.array([c for _, c in self.stops], dtype=np.float64)
        return np.stack([np.interp(t, pos, col[:, j]) for j in range(3)], axis=-1)

    def hue_shifted(self, turns: float) -> Ramp:
        """The same ramp with every colour's hue turned by ``turns`` (1 = a full turn)."""
        out = []
        for p, c in self.stops:
            h, lum, s = colorsys.rgb_to_hls(*c)
            out.append((p, colorsys.hls_to_rgb((h + turns) % 1.0, lum, s)))
        return Ramp(tuple(out))

    @classmethod
    def parse(cls, text: str) -> Ramp:
        """A ramp from ``"#rrggbb,#rrggbb,..."`` (evenly spaced) or ``"0:#rrggbb,1:#rrggbb"``."""
        parts = [p.strip() for p in str(text).split(",") if p.strip()]
        stops = []
        for i, part in enumerate(parts):
            pos, _, colour = part.rpartition(":")
            try:
                t = float(pos) if pos else i / max(len(parts) - 1, 1)
                hexa = colour.lstrip("#")
                if len(hexa) != 6:
                    raise ValueError(colour)
                rgb = tuple(int(hexa[j:j + 2], 16) / 255.0 for j in (0, 2, 4))
            except ValueError:
                raise ParameterError(
                    f"parameter 'ramp' - value '{text}' is not a list of #rrggbb colours, "
                    "optionally as position:#rrggbb"
                ) from None
            stops.append((t, rgb))
        return cls(tuple(stops))


def hex_ramp(*colours: str) -> Ramp:
    """An evenly spaced ramp through ``#rrggbb`` colours."""
    return Ramp.parse(",".join(colours))
