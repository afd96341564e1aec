"""Run the outside checkers of ``shared/tools`` (they read our outputs by the contracts alone,
with no project code) and read the JSON line each prints."""

from __future__ import annotations

import json
import subprocess
import sys

from tests.conftest import SHARED_TOOLS, shared_file


def outside_tool(tool: str):
    """Path of ``shared/tools/<tool>`` (:func:`tests.conftest.shared_file`)."""
    return shared_file(SHARED_TOOLS / tool)


def outside_check(tool: str, *args) -> dict:
    """The figures ``shared/tools/<tool>`` prints for ``args``."""
    proc = subprocess.run([sys.executable, str(outside_tool(tool)), *map(str, args)],
                          capture_output=True, text=True, check=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def check_glb(path) -> dict:
    """``check_glb.py``: seam errors, distortion and flipped faces of a textured .glb."""
    return outside_check("check_glb.py", path)


def check_tileset(folder) -> dict:
    """``check_tileset.py``: completeness and continuity of a tile-set folder."""
    return outside_check("check_tileset.py", folder)
