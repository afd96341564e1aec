"""Numba kernels of the bake that run over every texel: compiled on first use, cached on disk,
their ``prange`` loops spread over the cores."""

_COMPILED = {}


def prange(*args):
    """``range`` until :func:`pjit` compiles the kernel that calls it (``numba.prange``)."""
    return range(*args)


def pjit(fn, *helpers):
    """``fn`` compiled with ``numba.njit(cache=True, parallel=True)``, once per function.

    Its module's ``prange`` becomes ``numba.prange``, and each function of ``helpers``
    (plain module-level functions that ``fn`` or an earlier helper calls, innermost first)
    is compiled with ``numba.njit(cache=True, inline="always")`` in its place (no call, no
    reference counting per texel), in its own module and in
    ``fn``'s.
    """
    if fn in _COMPILED:
        return _COMPILED[fn]
    import numba

    fn.__globals__["prange"] = numba.prange
    for helper in helpers:
        if isinstance(helper, numba.core.registry.CPUDispatcher):
            continue  # compiled for another kernel
        jitted = numba.njit(cache=True, inline="always")(helper)
        for names in (helper.__globals__, fn.__globals__):
            if names.get(helper.__name__) is helper:
                names[helper.__name__] = jitted
    _COMPILED[fn] = numba.njit(cache=True, parallel=True)(fn)
    return _COMPILED[fn]
