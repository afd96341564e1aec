"""Exceptions raised for bad input. Each message is one sentence naming the input, the problem
and the fix; the CLI prints it on stderr and exits with status 2, with no traceback."""


class TritexError(Exception):
    """Base class of every error tritex raises for bad input or an impossible request."""


class MeshError(TritexError):
    """A mesh file or mesh arrays that cannot be textured (unreadable, empty, non-manifold...)."""


class TilingError(TritexError):
    """A texture mesh that does not tile the surface: its geodesic edges still cross or touch
    after every repair round, or its patches smear their tiles (too coarse for the surface
    somewhere: a thin limb, a torn hole)."""


class TileSetError(TritexError):
    """A tile set that is malformed or incomplete for the requested conditions."""


class ParameterError(TritexError, ValueError):
    """A parameter outside its range; the message names the parameter, its value and the range."""


def check_range(name: str, value, low=None, high=None, *, integer: bool = False):
    """Return ``value`` if it is a finite number in ``[low, high]``, else raise ParameterError.

    Parameters
    ----------
    name : str
        The parameter's name as the user wrote it (``"scale"``, ``"--tile-size"``).
    value : int or float
        The value to check.
    low, high : float or None
        Inclusive bounds; None means unbounded.
    integer : bool
        Require an integer (bools are refused).
    """
    import math
    import numbers

    kind = numbers.Integral if integer else numbers.Real
    if isinstance(value, bool) or not isinstance(value, kind) or not math.isfinite(value):
        want = "an integer" if integer else "a finite number"
        raise ParameterError(f"parameter '{name}' - value '{value}' is not {want}")
    if (low is not None and value < low) or (high is not None and value > high):
        lo = "-inf" if low is None else low
        hi = "inf" if high is None else high
        raise ParameterError(
            f"parameter '{name}' - value '{value}' is outside the range of {lo}-{hi}"
        )
    return value
