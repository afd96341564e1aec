"""Shared test helpers: where the shared data lives, and meshes loaded once per session.

CI runs a fresh clone with a copy of ``shared/`` beside it, so the data is found relative to
the repository, never by an absolute path.
"""

from __future__ import annotations

import os
import tempfile
from functools import cache
from pathlib import Path

import pytest

# Generated tile sets are cached per test session (and for the CLI runs the tests start), never
# in the user's cache folder.
os.environ["TRITEX_CACHE_DIR"] = tempfile.mkdtemp(prefix="tritex-test-cache-")

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
SHARED_MESHES = SHARED / "data" / "meshes"
SHARED_TOOLS = SHARED / "tools"
SHARED_TEXTURES = SHARED / "data" / "textures"
ALL_MESHES = ("spot", "woody", "alligator", "fandisk", "rocker-arm", "stanford-bunny", "armadillo")
CLOSED_MESHES = ("spot", "fandisk", "rocker-arm", "armadillo")
OPEN_MESHES = ("woody", "alligator", "stanford-bunny")


def shared_file(path: Path) -> Path:
    """``path`` under ``shared/`` (beside the clone); its absence fails the test."""
    if not path.exists():
        pytest.fail(f"shared data not found at {path}: put shared/ beside the clone",
                    pytrace=False)
    return path


def shared_mesh_path(name: str) -> Path:
    """The shared mesh file ``name`` (e.g. ``"spot"``)."""
    return shared_file(SHARED_MESHES / f"{name}.obj")


@cache
def shared_mesh(name: str):
    """The shared mesh ``name`` (e.g. ``"spot"``) loaded with :func:`tritex.load_mesh`, once."""
    from tritex import load_mesh

    return load_mesh(shared_mesh_path(name))


def photo_path(name: str) -> Path:
    """The shared photo ``name`` (``"brick"``, ``"grass"``, ``"gravel"``)."""
    return shared_file(SHARED_TEXTURES / f"{name}.png")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Turn a skip (``pytest.skip``, ``skipif``, ``importorskip``) into a failure: a test that
    cannot run lacks something `make test` installs, and a skip would hide it."""
    outcome = yield
    report = outcome.get_result()
    if report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = f"{item.nodeid} may not skip ({reason}); run `make test` to install "\
            "what it needs."
