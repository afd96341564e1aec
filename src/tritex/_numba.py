"""Lazy numba access: compiled kernels are cached on disk and built on first use."""

from functools import cache


@cache
def njit(fn):
    """Return ``fn`` compiled with ``numba.njit(cache=True)``, once per function."""
    import numba

    return numba.njit(cache=True)(fn)
