"""The web viewer: the page built from ``viewer/`` (three.js) into ``static/``, the local
server that shows .glb files in it (:mod:`.server`), and headless screenshots through
Chromium (:mod:`.screenshot`). ``tritex view`` (:mod:`tritex.commands.view`) ties them up."""

from .server import STATIC_DIR, ViewerModel, ViewerServer, ViewerUnavailable, find_report

__all__ = ["STATIC_DIR", "ViewerModel", "ViewerServer", "ViewerUnavailable", "find_report"]
