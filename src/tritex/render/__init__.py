"""Offscreen renders: the patch debugging picture (numpy + numba software rasteriser)."""
