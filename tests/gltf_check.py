"""Run the Khronos glTF validator (npm ``gltf-validator``, installed in viewer/ by ``make``) and
the outside checker ``shared/tools/check_glb.py`` on a written .glb."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import pytest

from tests.conftest import REPO, SHARED_TOOLS

VALIDATOR = REPO / "viewer" / "scripts" / "validate-gltf.mjs"
MODULE = REPO / "viewer" / "node_modules" / "gltf-validator"


def validate_gltf(path) -> dict:
    """The validator's summary of ``path``: ``errors``, ``warnings``, ``infos``, ``messages``.

    Skips the test when node or the npm packages are missing outside CI (``make test``
    installs them); in CI their absence is a failure.
    """
    if shutil.which("node") is None or not MODULE.exists():
        if os.environ.get("CI"):
            pytest.fail("the glTF validator is not installed: run `make test`")
        pytest.skip("glTF validator not installed (run `make test` to install viewer/ packages)")
    proc = subprocess.run(["node", str(VALIDATOR), str(path)], capture_output=True, text=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def check_glb(path) -> dict:
    """The outside checker's figures of ``path`` (seam errors, distortion, flipped faces)."""
    proc = subprocess.run([sys.executable, str(SHARED_TOOLS / "check_glb.py"), str(path)],
                          capture_output=True, text=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])
