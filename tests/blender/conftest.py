"""Blender (``bpy`` from PyPI) runs in the test process, once, with its user folders in a
temporary directory so that installing the add-on never touches the user's Blender."""

import os
import sys
import tempfile
from pathlib import Path

import pytest

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="tritex-blender-user-"))

ADDON = "tritex_blender"
HERE = Path(__file__).resolve().parent


def pytest_collection_modifyitems(config, items):
    """Blender's module (``bpy``) exists for CPython 3.11 only: say so once, not per test."""
    import importlib.util

    if importlib.util.find_spec("bpy") is None and any("blender" in i.nodeid for i in items):
        raise pytest.UsageError(
            "tests/blender need Blender's bpy module, built for CPython 3.11 only: make the "
            "environment with it (rm -rf .venv; make PYTHON=python3.11 test)")


def tritex_executable() -> Path:
    """The ``tritex`` console script of the environment running the tests."""
    exe = Path(sys.executable).with_name("tritex")
    if not exe.exists():
        pytest.fail(f"no tritex executable beside {sys.executable}: run `make` (pip install -e)",
                    pytrace=False)
    return exe


def fake_tritex(folder: Path) -> Path:
    """An executable that runs ``fake_tritex.py`` (a ``tritex`` that offers ``bake``)."""
    exe = folder / "fake-tritex"
    exe.write_text(f"#!/bin/sh\nexec '{sys.executable}' '{HERE / 'fake_tritex.py'}' \"$@\"\n")
    exe.chmod(0o755)
    return exe


def load_runner():
    """The add-on's ``runner`` module (stdlib only), loaded without Blender."""
    import importlib.util

    from tritex.blender.package import SOURCE

    spec = importlib.util.spec_from_file_location("tritex_blender_runner", SOURCE / "runner.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
