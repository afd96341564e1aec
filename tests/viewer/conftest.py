"""Fixtures of the viewer tests: textured .glb files made once per session, and the checks
that Chromium, node and the built page are there (a failure when one is missing: `make test`
installs them)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from tests.conftest import REPO

VIEWER = REPO / "viewer"
PLAYWRIGHT = VIEWER / "node_modules" / "playwright-core"


def _missing(reason: str):
    pytest.fail(f"{reason}: run `make test`, which installs Chromium and builds the rest",
                pytrace=False)


@pytest.fixture(scope="session")
def built_page():
    """The built viewer page (``make`` runs viewer/build.mjs)."""
    from tritex.viewer import STATIC_DIR, ViewerUnavailable
    from tritex.viewer.server import check_static

    try:
        check_static()
        problem = None
    except ViewerUnavailable as exc:
        problem = f"viewer page not built ({exc})"
    if problem:  # outside the except: the failure is one sentence, not a chained traceback
        _missing(problem)
    return STATIC_DIR


@pytest.fixture(scope="session")
def chromium(built_page) -> str:
    """Path of the Chromium executable (Debian's ``chromium``)."""
    from tritex.viewer import ViewerUnavailable
    from tritex.viewer.screenshot import find_chromium

    try:
        return find_chromium()
    except ViewerUnavailable as exc:
        problem = f"no Chromium ({exc})"
    _missing(problem)


@pytest.fixture(scope="session")
def playwright(chromium) -> str:
    """The ``node`` executable, with playwright-core installed in viewer/node_modules."""
    node = shutil.which("node")
    if node is None or not PLAYWRIGHT.exists():
        _missing("node or viewer/node_modules/playwright-core missing (run `make test`)")
    return node


@pytest.fixture(scope="session")
def glbs(tmp_path_factory) -> dict[str, Path]:
    """``{"cells": spot.glb (+ spot.report.json beside it), "marble": spot-marble.glb}``,
    textured from data/spot.obj at scale 0.04."""
    from tritex.cli import main

    out = tmp_path_factory.mktemp("viewer-glb")
    cells, marble = out / "spot.glb", out / "spot-marble.glb"
    mesh = str(REPO / "data" / "spot.obj")
    assert main(["-q", "texture", mesh, "--scale", "0.04", "-o", str(cells),
                 "--report", str(out / "spot.report.json")]) == 0
    assert main(["-q", "texture", mesh, "--scale", "0.04", "--tiles", "marble",
                 "-o", str(marble)]) == 0
    return {"cells": cells, "marble": marble, "report": out / "spot.report.json"}
