"""Headless screenshots of the viewer page through Chromium, with no node and no network.

Chromium is driven over the DevTools protocol on a pipe (``--remote-debugging-pipe``: commands
on the child's fd 3, replies on fd 4, each message JSON ended by a NUL byte), so only the
standard library is needed. The page sets ``window.tritex.ready`` once every model is loaded
and a frame has been drawn; the screenshot is taken then, not at the ``load`` event (which comes
before WebGL has drawn anything), which is why Chromium's own ``--screenshot`` flag is not used.

WebGL runs on SwiftShader (``--use-angle=swiftshader``), so screenshots need no GPU and are
identical run to run.

Example
-------
>>> png = capture("http://127.0.0.1:8000/", width=1280, height=800)   # doctest: +SKIP
"""

from __future__ import annotations

import base64
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass, field

from .server import ViewerUnavailable

#: The flags of every headless run (DESIGN.md section 6; issue 7), before --user-data-dir.
CHROMIUM_FLAGS = (
    "--headless",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)
_CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def find_chromium() -> str:
    """The Chromium executable: ``$TRITEX_CHROMIUM``, else the first of chromium,
    chromium-browser, google-chrome on PATH. Raises :class:`ViewerUnavailable` if none."""
    env = os.environ.get("TRITEX_CHROMIUM")
    if env:
        if shutil.which(env):
            return shutil.which(env)
        raise ViewerUnavailable(f"TRITEX_CHROMIUM='{env}' is not an executable: fix or unset it")
    for name in _CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    raise ViewerUnavailable(
        "no Chromium found for --screenshot (looked for chromium, chromium-browser, "
        "google-chrome): install it (Debian: apt-get install chromium) or set TRITEX_CHROMIUM"
    )


@dataclass
class PageResult:
    """What the page said when the screenshot was taken.

    png : the screenshot, PNG bytes.
    errors : messages the page reported (failed loads, bad files).
    state : ``window.tritex.state()``: toggles and per-model summary.
    """

    png: bytes
    errors: list = field(default_factory=list)
    state: dict = field(default_factory=dict)


class _Pipe:
    """The DevTools protocol over a pair of pipes, one command at a time."""

    def __init__(self, write_fd: int, read_fd: int, proc: subprocess.Popen):
        self.write_fd, self.read_fd, self.proc = write_fd, read_fd, proc
        self.buffer = b""
        self.next_id = 0

    def call(self, method: str, params=None, session=None, timeout: float = 30.0) -> dict:
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self.write_fd, json.dumps(msg).encode("utf-8") + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self._read(deadline, method)
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise ViewerUnavailable(f"Chromium refused {method}: {reply['error']}")
                return reply.get("result", {})

    def _read(self, deadline: float, method: str) -> dict:
        while b"\0" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise ViewerUnavailable(f"Chromium did not answer {method} in time")
            ready, _, _ = select.select([self.read_fd], [], [], min(left, 0.5))
            if ready:
                chunk = os.read(self.read_fd, 1 << 20)
                if not chunk:
                    raise ViewerUnavailable(
                        f"Chromium exited (status {self.proc.poll()}) during {method}"
                    )
                self.buffer += chunk
        raw, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(raw)


def capture(url: str, *, width: int = 1280, height: int = 800, timeout: float = 90.0,
            chromium: str | None = None) -> PageResult:
    """Open ``url`` in headless Chromium at ``width`` x ``height`` CSS pixels (device scale 1),
    wait until the viewer is ready, and return the screenshot and the page's state.

    Raises :class:`ViewerUnavailable` when Chromium is missing, fails, or the page is not
    ready within ``timeout`` seconds.
    """
    exe = chromium or find_chromium()
    with tempfile.TemporaryDirectory(prefix="tritex-chromium-") as profile:
        # Ours: write commands on cmd_w, read replies on res_r. Chromium's: fd 3 and fd 4.
        # Its ends are first moved to fds >= 10 so that dup2 onto 3 and 4 cannot clobber them.
        cmd_r, cmd_w = os.pipe()
        res_r, res_w = os.pipe()
        cmd_r, res_w = _raise_fd(cmd_r), _raise_fd(res_w)
        log_path = os.path.join(profile, "chromium.log")
        args = [*CHROMIUM_FLAGS, f"--user-data-dir={profile}", "--remote-debugging-pipe",
                f"--window-size={width},{height}", "--hide-scrollbars", "--mute-audio",
                "about:blank"]

        def child_fds():
            os.dup2(cmd_r, 3)
            os.dup2(res_w, 4)

        with open(log_path, "wb") as log:
            proc = subprocess.Popen([exe, *args], stdin=subprocess.DEVNULL, stdout=log,
                                    stderr=log, pass_fds=(3, 4), preexec_fn=child_fds)
        os.close(cmd_r)
        os.close(res_w)
        try:
            return _drive(_Pipe(cmd_w, res_r, proc), url, width, height, timeout)
        except ViewerUnavailable as exc:
            tail = _tail(log_path)
            raise ViewerUnavailable(f"{exc}{': ' + tail if tail else ''}") from None
        finally:
            _stop(proc)
            os.close(cmd_w)
            os.close(res_r)


def _drive(pipe: _Pipe, url: str, width: int, height: int, timeout: float) -> PageResult:
    deadline = time.monotonic() + timeout
    target = pipe.call("Target.createTarget", {"url": "about:blank"})["targetId"]
    session = pipe.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
    pipe.call("Emulation.setDeviceMetricsOverride",
              {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False},
              session)
    pipe.call("Page.navigate", {"url": url}, session)
    probe = ("JSON.stringify(window.tritex && window.tritex.ready ? "
             "{errors: window.tritex.errors, state: window.tritex.state()} : null)")
    while True:
        value = pipe.call("Runtime.evaluate", {"expression": probe, "returnByValue": True},
                          session).get("result", {}).get("value")
        if value and value != "null":
            info = json.loads(value)
            break
        if time.monotonic() > deadline:
            raise ViewerUnavailable(f"the viewer page at {url} was not ready in {timeout:.0f} s")
        time.sleep(0.1)
    shot = pipe.call("Page.captureScreenshot", {"format": "png"}, session, timeout=60.0)
    try:
        pipe.call("Browser.close", timeout=5.0)
    except ViewerUnavailable:
        pass
    return PageResult(base64.b64decode(shot["data"]), info.get("errors", []),
                      info.get("state", {}))


def _raise_fd(fd: int) -> int:
    """A copy of ``fd`` numbered 10 or more (close-on-exec); ``fd`` itself is closed."""
    import fcntl

    high = fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 10)
    os.close(fd)
    return high


def _stop(proc: subprocess.Popen) -> None:
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        proc.terminate()
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _tail(path: str, lines: int = 3) -> str:
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            text = [ln.strip() for ln in f if ln.strip()]
    except OSError:
        return ""
    return " | ".join(text[-lines:])
