"""Run the outside checkers of ``shared/tools`` (they read our outputs by the contracts alone,
with no project code) and read the JSON line each prints."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from tests.conftest import SHARED_TOOLS


def outside_check(tool: str, *args) -> dict:
    """The figures ``shared/tools/<tool>`` prints for ``args``.

    Skips the test when the tool is missing outside CI; in CI its absence is a failure.
    """
    path = SHARED_TOOLS / tool
    if not path.exists():
        if os.environ.get("CI"):
            pytest.fail(f"{path} not found: the shared tools come with the shared data")
        pytest.skip(f"{path} not found")
    proc = subprocess.run([sys.executable, str(path), *map(str, args)], capture_output=True,
                          text=True, check=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def check_glb(path) -> dict:
    """``check_glb.py``: seam errors, distortion and flipped faces of a textured .glb."""
    return outside_check("check_glb.py", path)


def check_tileset(folder) -> dict:
    """``check_tileset.py``: completeness and continuity of a tile-set folder."""
    return outside_check("check_tileset.py", folder)
