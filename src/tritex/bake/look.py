"""What the tiling of a bake looks like: the arguments of :func:`tritex.texture` that decide
it, gathered so that :func:`tritex.bake` passes them on as one."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ..errors import ParameterError


@dataclass(frozen=True)
class Look:
    """The look of the tiled texture, as :func:`tritex.texture` takes it; None leaves its
    default.

    Attributes
    ----------
    scale, edge_length, patches : float, float, int or None
        At most one size control (``texture``'s default: ``scale=0.03``).
    conditions : int or None
        Boundary-condition labels of generated tiles.
    tile_size : int or None
        Generated tile edge in atlas pixels.
    seed : int or None
    materials : dict of str to str, optional
        ``{material: preset or photo}``.
    material_map : MaterialMap, str, os.PathLike or MaterialRule, optional
    options : tritex.Options, optional
        The stages' knobs.

    Example
    -------
    >>> Look(scale=0.05, seed=3).texture_arguments()
    {'scale': 0.05, 'seed': 3}
    """

    scale: float | None = None
    edge_length: float | None = None
    patches: int | None = None
    conditions: int | None = None
    tile_size: int | None = None
    seed: int | None = None
    materials: dict | None = None
    material_map: object = None
    options: object = None

    def texture_arguments(self) -> dict:
        """The keyword arguments for :func:`tritex.texture` that are set."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
                if getattr(self, f.name) is not None}


def checked_look(look, **overrides) -> Look:
    """``look`` (None: the defaults) with the ``overrides`` that are not None.

    Raises
    ------
    ParameterError
        ``look`` is not a :class:`Look`.
    """
    if look is None:
        look = Look()
    if not isinstance(look, Look):
        raise ParameterError(f"parameter 'look' - value '{look!r}' is not a tritex.bake.Look")
    changes = {k: v for k, v in overrides.items() if v is not None}
    return dataclasses.replace(look, **changes) if changes else look
