"""Run the Khronos glTF validator (npm ``gltf-validator``, installed in viewer/ by ``make``)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess

import pytest

from tests.conftest import REPO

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

