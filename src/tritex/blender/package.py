"""Zip the add-on for Blender: one folder ``tritex_blender/`` holding ``blender_manifest.toml``
(the 4.2+ extension install) and ``__init__.py`` with ``bl_info`` (the legacy install)."""

from __future__ import annotations

import zipfile
from pathlib import Path

from ..io_atomic import atomic_path

#: The add-on's module name in Blender.
ADDON_MODULE = "tritex_blender"
SOURCE = Path(__file__).with_name("addon")
#: Fixed timestamps so the same add-on source gives the same zip bytes.
_DATE = (2024, 7, 16, 0, 0, 0)


def addon_files() -> list[Path]:
    """The add-on's source files (Python modules and the manifest), sorted."""
    return sorted(p for p in SOURCE.iterdir() if p.suffix in (".py", ".toml"))


def write_addon(path) -> Path:
    """Write the add-on as a zip at ``path`` (atomically); returns the path.

    Parameters
    ----------
    path : str or Path
        Output file; should end in ``.zip`` (Blender's installers look for it).
    """
    path = Path(path)
    with atomic_path(path) as tmp, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
        for src in addon_files():
            info = zipfile.ZipInfo(f"{ADDON_MODULE}/{src.name}", date_time=_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, src.read_bytes())
    return path
