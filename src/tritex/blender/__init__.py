"""The Blender add-on: its source (``addon/``, package data, run by Blender, never imported by
tritex) and :func:`write_addon`, which zips it for Blender's preferences."""

from .package import ADDON_MODULE, write_addon

__all__ = ["ADDON_MODULE", "write_addon"]
