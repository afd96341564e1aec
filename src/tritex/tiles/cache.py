"""Generated tile sets kept on disk, so that a run with the same preset, conditions, size and
seed reads its tiles instead of making them again.

An entry is keyed by the parameters, every knob of the tile options and a digest of the code
that makes tiles, so a changed generator or option never serves an old set. Entries hold the
arrays exactly (the atlas, and the corner positions unrounded), so a set read back gives the
same output bytes as the set it stood for.
Writes go to a private folder renamed into place: concurrent runs never see half an entry, and
the first to finish wins. A cache that cannot be written or read is skipped, never an error.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from functools import cache
from pathlib import Path

import numpy as np

from ..options_fields import knob_values
from .conditions import ConditionSet
from .options import TileOptions
from .tileset import TileSet

# Where entries go: this variable's folder if set ("off" disables the cache), else the user's
# cache folder (XDG_CACHE_HOME or ~/.cache) under tritex/tilesets.
CACHE_ENV = "TRITEX_CACHE_DIR"
_ARRAYS = ("atlas", "corners_px", "signatures", "corner_materials")


def cache_folder() -> Path | None:
    """The folder of cached tile sets, or None when the cache is off."""
    given = os.environ.get(CACHE_ENV)
    if given is not None:
        return None if given.strip().lower() in ("", "off", "0") else Path(given) / "tilesets"
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "tritex" / "tilesets"


def cached_tileset(params: dict, make, options: TileOptions | None = None) -> TileSet:
    """The tile set ``make()`` returns for ``params`` and ``options`` (together everything that
    decides it), read from the cache when an entry exists, else made and stored.

    Parameters
    ----------
    params : dict
        JSON-serialisable, e.g. ``{"preset": "cells", "conditions": 2, "tile_size": 256,
        "seed": 0}``.
    make : callable
        ``make() -> TileSet``, made with ``options``.
    options : TileOptions, optional
        The options ``make`` uses (default ``TileOptions()``): every knob is part of the key.

    Returns
    -------
    TileSet
    """
    folder = cache_folder()
    if folder is None:
        return make()
    entry = folder / cache_key(params, options)
    try:
        return _read(entry)
    except (OSError, ValueError, KeyError):  # no entry, or an unreadable one: make it
        pass
    tileset = make()
    try:
        _write(entry, tileset)
    except OSError:  # a read-only or full disk costs the cache, not the run
        pass
    return tileset


def cache_key(params: dict, options: TileOptions | None = None) -> str:
    """The entry name of ``params`` made with ``options`` (default ``TileOptions()``)."""
    knobs = knob_values(TileOptions() if options is None else options)
    text = json.dumps({"params": params, "options": knobs, "code": _code_digest()},
                      sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


@cache
def _code_digest() -> str:
    """SHA-256 of the sources that decide a tile set: this package and the tolerances (its
    graph-cut constant)."""
    here = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(here.glob("*.py")) + [here.parent / "tolerances.py"]:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def _read(entry: Path) -> TileSet:
    meta = json.loads((entry / "meta.json").read_text())
    with np.load(entry / "arrays.npz") as arrays:
        data = {name: arrays[name] for name in _ARRAYS}
    cs = ConditionSet.from_json(meta["conditions"], meta["materials"])
    return TileSet(cs, data["atlas"], data["corners_px"], data["signatures"],
                   data["corner_materials"], int(meta["tile_size_px"]), int(meta["gutter_px"]),
                   meta["generator"])


def _write(entry: Path, tileset: TileSet) -> None:
    entry.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=entry.parent, prefix=".partial-"))
    try:
        np.savez(tmp / "arrays.npz", **{name: getattr(tileset, name) for name in _ARRAYS})
        meta = {"conditions": tileset.conditions.to_json(),
                "materials": list(tileset.conditions.materials),
                "tile_size_px": int(tileset.tile_size_px), "gutter_px": int(tileset.gutter_px),
                "generator": tileset.generator}
        (tmp / "meta.json").write_text(json.dumps(meta))
        os.rename(tmp, entry)
    except OSError:
        shutil.rmtree(tmp, ignore_errors=True)
        if not entry.exists():  # lost to nothing but a failure of our own: say so
            raise
