"""Shared test helpers: where the shared data lives, and meshes loaded once per session.

CI runs a fresh clone with a copy of ``shared/`` beside it, so the data is found relative to
the repository, never by an absolute path.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
SHARED_MESHES = SHARED / "data" / "meshes"
SHARED_TOOLS = SHARED / "tools"
SHARED_TEXTURES = SHARED / "data" / "textures"
ALL_MESHES = ("spot", "woody", "alligator", "fandisk", "rocker-arm", "stanford-bunny", "armadillo")
CLOSED_MESHES = ("spot", "fandisk", "rocker-arm", "armadillo")
OPEN_MESHES = ("woody", "alligator", "stanford-bunny")


@cache
def shared_mesh(name: str):
    """The shared mesh ``name`` (e.g. ``"spot"``) loaded with :func:`tritex.load_mesh`, once."""
    from tritex import load_mesh

    path = SHARED_MESHES / f"{name}.obj"
    if not path.exists():
        pytest.skip(f"shared data not found at {path}")
    return load_mesh(path)


def photo_path(name: str) -> Path:
    """The shared photo ``name`` (``"brick"``, ``"grass"``, ``"gravel"``); skips if absent."""
    path = SHARED_TEXTURES / f"{name}.png"
    if not path.exists():
        pytest.skip(f"shared photo not found at {path}")
    return path
