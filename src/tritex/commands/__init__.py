"""The ``tritex`` subcommands: each turns parsed arguments into library calls.

Options the user did not give are None and are left out of the calls (:func:`given`), so the
library's own defaults decide; help texts read those defaults (:func:`library_default`).
"""

from __future__ import annotations

import inspect


def given(args, *names: str) -> dict:
    """The options among ``names`` that the user gave (not None), as keyword arguments."""
    return {n: getattr(args, n) for n in names if getattr(args, n) is not None}


def library_default(func, name: str):
    """The default value of parameter ``name`` of the library function ``func``."""
    return inspect.signature(func).parameters[name].default
