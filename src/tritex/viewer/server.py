"""The local server behind ``tritex view``: the built page from ``static/`` and the models,
on 127.0.0.1 only, with Python's standard ``http.server``.

Routes (everything else is 404):

- ``/``, ``/index.html``, ``/viewer.js``, ``/viewer.css``: the built page.
- ``/config.json``: ``{"version": str, "models": [{"url", "name", "report"}]}``.
- ``/model/<i>.glb``: the i-th file, read from disk on every request (re-texture, reload).

Example
-------
>>> server = ViewerServer([ViewerModel(Path("spot.glb"))])     # doctest: +SKIP
>>> server.start(); print(server.url); server.close()           # doctest: +SKIP
"""

from __future__ import annotations

import json
import threading
from dataclasses import dataclass
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import urlsplit

from .._version import __version__
from ..errors import TritexError

HOST = "127.0.0.1"
STATIC_DIR = Path(__file__).resolve().parent / "static"
_STATIC = {
    "/": ("index.html", "text/html; charset=utf-8"),
    "/index.html": ("index.html", "text/html; charset=utf-8"),
    "/viewer.js": ("viewer.js", "text/javascript; charset=utf-8"),
    "/viewer.css": ("viewer.css", "text/css; charset=utf-8"),
}


class ViewerUnavailable(TritexError):
    """The viewer cannot run here: its page was not built, or no Chromium for screenshots."""


@dataclass(frozen=True)
class ViewerModel:
    """One model to show.

    path : the .glb file.
    report : the parsed ``tritex texture --report`` JSON, or None.
    """

    path: Path
    report: dict | None = None

    @property
    def name(self) -> str:
        return self.path.name


def find_report(glb: Path) -> Path | None:
    """The report beside ``glb``: ``NAME.report.json`` (``spot.glb`` -> ``spot.report.json``)
    or ``NAME.glb.report.json``; None if neither exists."""
    for candidate in (glb.with_suffix(".report.json"), glb.with_name(glb.name + ".report.json")):
        if candidate.is_file():
            return candidate
    return None


def check_static(static_dir: Path = STATIC_DIR) -> None:
    """Raise :class:`ViewerUnavailable` unless the built page is in ``static_dir``."""
    missing = [name for name, _ in _STATIC.values() if not (static_dir / name).is_file()]
    if missing:
        raise ViewerUnavailable(
            f"the viewer page is not built ({', '.join(sorted(set(missing)))} missing in "
            f"{static_dir}): run 'make' in the repository, or 'npm ci && npm run build' in viewer/"
        )


class ViewerServer:
    """Serve the viewer page and ``models`` on ``http://127.0.0.1:port/`` from a thread.

    Parameters
    ----------
    models : list of ViewerModel
        One or two models (left, right).
    port : int
        TCP port; 0 picks a free one (see :attr:`url`).
    """

    def __init__(self, models, port: int = 0, static_dir: Path = STATIC_DIR):
        check_static(static_dir)
        self.models = list(models)
        self.static_dir = Path(static_dir)
        handler = type("Handler", (_Handler,), {"viewer": self})
        try:
            self.httpd = ThreadingHTTPServer((HOST, port), handler)
        except OSError as exc:
            raise ViewerUnavailable(
                f"parameter '--port' - value '{port}' cannot be used on {HOST} ({exc.strerror}): "
                "choose another port, or 0 for any free one"
            ) from exc
        self.httpd.daemon_threads = True
        self._thread: threading.Thread | None = None

    @property
    def port(self) -> int:
        return self.httpd.server_address[1]

    @property
    def url(self) -> str:
        return f"http://{HOST}:{self.port}/"

    def config(self) -> dict:
        return {
            "version": __version__,
            "models": [
                {"url": f"model/{i}.glb", "name": m.name, "report": m.report}
                for i, m in enumerate(self.models)
            ],
        }

    def start(self) -> ViewerServer:
        """Serve from a daemon thread; returns self."""
        self._thread = threading.Thread(target=self.httpd.serve_forever, name="tritex-view",
                                        daemon=True)
        self._thread.start()
        return self

    def serve_forever(self) -> None:
        """Serve from this thread until interrupted."""
        self.httpd.serve_forever()

    def close(self) -> None:
        if self._thread is not None:
            self.httpd.shutdown()
            self._thread.join()
            self._thread = None
        self.httpd.server_close()

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.close()


class _Handler(BaseHTTPRequestHandler):
    viewer: ViewerServer
    server_version = "tritex-view"

    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        pass

    def do_HEAD(self):  # noqa: N802 - http.server's naming
        self._respond(head=True)

    def do_GET(self):  # noqa: N802
        self._respond(head=False)

    def _respond(self, head: bool) -> None:
        path = urlsplit(self.path).path
        body, ctype = None, None
        if path in _STATIC:
            name, ctype = _STATIC[path]
            body = (self.viewer.static_dir / name).read_bytes()
        elif path == "/config.json":
            body = json.dumps(self.viewer.config()).encode("utf-8")
            ctype = "application/json"
        elif path.startswith("/model/") and path.endswith(".glb"):
            index = path[len("/model/"):-len(".glb")]
            if index.isdigit() and int(index) < len(self.viewer.models):
                try:
                    body = self.viewer.models[int(index)].path.read_bytes()
                except OSError:
                    body = None
                ctype = "model/gltf-binary"
        if body is None:
            self.send_error(HTTPStatus.NOT_FOUND)
            return
        self.send_response(HTTPStatus.OK)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        self.end_headers()
        if not head:
            self.wfile.write(body)
