"""What every options dataclass shares: fields with a default and an allowed range, checked when
the options are made, and overrides by dotted name (``uv.mips.sweeps=80``) from the command line.
"""

from __future__ import annotations

import re
from dataclasses import field, fields, is_dataclass, replace

from .errors import ParameterError, check_range


def knob(default, low=None, high=None):
    """A field of an options dataclass: its default and its inclusive range (None: unbounded).

    Integer defaults make integer knobs; a tuple default has every element in the range.
    """
    return field(default=default, metadata={"range": (low, high)})


def stage(options_type):
    """A field holding a nested options dataclass, defaulting to its defaults."""
    return field(default_factory=options_type)


class CheckedOptions:
    """Mixin of the frozen options dataclasses: every knob is checked against its range."""

    def __post_init__(self):
        for f in fields(self):
            if "range" not in f.metadata:
                continue
            low, high = f.metadata["range"]
            value = getattr(self, f.name)
            integer = isinstance(f.default, int) or (
                isinstance(f.default, tuple) and all(isinstance(x, int) for x in f.default))
            for item in value if isinstance(value, tuple) else (value,):
                check_range(f"{type(self).__name__}.{f.name}", item, low, high, integer=integer)


def with_overrides(options, overrides: dict[str, str]):
    """``options`` with the knobs named by dotted keys set from their text values.

    Parameters
    ----------
    options : a frozen options dataclass
    overrides : dict of str to str
        ``{"uv.mips.sweeps": "80", "texture_mesh.density.long": "1.5"}``.

    Raises
    ------
    ParameterError
        For a key that names no knob (the message lists the names at that level) or a value
        of the wrong type or outside its range.
    """
    for key, text in overrides.items():
        options = _overridden(options, key.split("."), text, key)
    return options


def knob_values(options, prefix: str = "") -> dict[str, object]:
    """Every knob of ``options`` by dotted name, with its value: ``{"uv.mips.sweeps": 60}``."""
    out = {}
    for f in fields(options):
        value = getattr(options, f.name)
        if is_dataclass(value):
            out.update(knob_values(value, f"{prefix}{f.name}."))
        else:
            out[f"{prefix}{f.name}"] = value
    return out


def _overridden(options, path: list[str], text: str, key: str):
    names = [f.name for f in fields(options)]
    if path[0] not in names:
        raise ParameterError(
            f"parameter '--option' - value '{key}' names no option; at "
            f"'{'.'.join(key.split('.')[:-len(path)] or ['the top'])}' they are: "
            f"{', '.join(names)}")
    current = getattr(options, path[0])
    if is_dataclass(current):
        if len(path) == 1:
            raise ParameterError(
                f"parameter '--option' - value '{key}' names a group of options; name one of "
                f"{', '.join(f'{key}.{f.name}' for f in fields(current))}")
        return replace(options, **{path[0]: _overridden(current, path[1:], text, key)})
    if len(path) > 1:
        raise ParameterError(f"parameter '--option' - value '{key}': '{path[0]}' is a single "
                             f"option, not a group")
    value = _parsed(text, current, key)
    try:
        return replace(options, **{path[0]: value})
    except ParameterError as e:  # named as the user wrote it, not by its class
        raise ParameterError(re.sub(r"^parameter '[^']*'", f"parameter '--option {key}'",
                                    str(e))) from None


def _parsed(text: str, like, key: str):
    kind = type(like)
    try:
        if isinstance(like, tuple):
            parts = [s for s in text.replace("(", "").replace(")", "").split(",") if s.strip()]
            if len(parts) != len(like):
                raise ValueError
            return tuple(type(x)(p) for x, p in zip(like, parts, strict=True))
        if isinstance(like, bool):
            if text.lower() not in ("true", "false", "1", "0"):
                raise ValueError
            return text.lower() in ("true", "1")
        return kind(text)
    except ValueError:
        want = f"{len(like)} comma-separated numbers" if isinstance(like, tuple) else kind.__name__
        raise ParameterError(f"parameter '--option' - value '{key}={text}' is not {want}, "
                             f"like the default {like!r}") from None


__all__ = ["CheckedOptions", "knob", "stage", "with_overrides", "knob_values"]
