"""Run the ``tritex`` executable outside Blender and follow it (no ``bpy`` here).

The add-on never imports tritex: it runs the command line the user installed, with
``TRITEX_PROGRESS=lines`` so that every stage writes ``tritex: stage start KEY LABEL`` and
``tritex: stage end KEY SECONDS`` on stderr, and reads back the one-sentence error of a failed
run (``tritex: MESSAGE``).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import threading
import time

#: Share of a texturing run spent in each stage (spot at the defaults, roughly); stages not
#: listed (another command's) count :data:`OTHER_STAGE` each.
STAGE_WEIGHTS = {"load": 0.08, "texture_mesh": 0.22, "tiling": 0.4, "tiles_wait": 0.12,
                 "assign": 0.02, "export": 0.06, "write": 0.08}
OTHER_STAGE = 0.1
#: The bar never shows a run as done before the process has exited.
MAX_RUNNING = 0.97
OPTION_FLAGS = {"scale": "--scale", "tiles": "--tiles", "conditions": "--conditions",
                "seed": "--seed"}


class RunError(Exception):
    """tritex could not be run or failed; the message is one sentence for Blender's report."""


def find_executable(configured: str = "") -> str:
    """The ``tritex`` executable: ``configured`` if set, else the one on PATH."""
    path = configured.strip()
    if path:
        path = os.path.expanduser(path)
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            raise RunError(f"the tritex executable '{path}' set in the add-on's preferences "
                           "does not exist or cannot be run; fix the path or clear it")
        return path
    found = shutil.which("tritex")
    if found is None:
        raise RunError("no 'tritex' executable was found on PATH; install tritex "
                       "(pip install tritex) or set its path in the add-on's preferences")
    return found


_FLAGS: dict = {}


def command_flags(executable: str, command: str):
    """The options ``tritex COMMAND`` accepts (read from its ``--help``), or None if the
    executable has no such command; asked once per executable and modification time."""
    try:
        key = (executable, os.stat(executable).st_mtime_ns, command)
    except OSError:
        return None
    if key not in _FLAGS:
        try:
            proc = subprocess.run([executable, command, "--help"], capture_output=True,
                                  text=True, timeout=60, env=_env())
            _FLAGS[key] = frozenset(re.findall(r"(?<![\w-])--[a-z][a-z-]*", proc.stdout)) \
                if proc.returncode == 0 else None
        except (OSError, subprocess.SubprocessError):
            _FLAGS[key] = None
    return _FLAGS[key]


def offers(executable: str, command: str) -> bool:
    """Whether ``executable`` has the subcommand ``command`` (its ``--help`` exits 0)."""
    return command_flags(executable, command) is not None


def command_line(executable: str, mode: str, source: str, output: str, options: dict,
                 accepted=None) -> list:
    """The argument list of one run: ``texture SOURCE -o OUTPUT.glb`` for CUT, ``bake SOURCE
    --image-only OUTPUT.png --uv existing`` (onto the mesh's own UVs) for BAKE.

    ``options`` holds scale, tiles, conditions, seed and size; an empty or zero value is left
    to tritex's default, and so is one whose flag is not in ``accepted`` (the command's
    :func:`command_flags`; None: all). ``size`` is the tile edge for CUT (``--tile-size``) and
    the baked image's edge for BAKE (``--size``).
    """
    argv = [executable, "texture", source, "-o", output] if mode == "CUT" else \
        [executable, "bake", source, "--image-only", output, "--uv", "existing"]
    flags = dict(OPTION_FLAGS, size="--tile-size" if mode == "CUT" else "--size")
    for name, flag in flags.items():
        value = options.get(name)
        if value in (None, "", 0) or (accepted is not None and flag not in accepted):
            continue
        argv += [flag, str(value)]
    return argv


class Progress:
    """What a run's stderr said so far: the fraction done, the stage running, the notes and
    the error sentence."""

    def __init__(self):
        self.fraction = 0.0
        self.label = "starting"
        self.notes: list[str] = []
        self.error = ""
        self.last_line = ""
        self._ended: dict[str, float] = {}

    def feed(self, line: str) -> None:
        """Take one line of stderr."""
        line = line.rstrip("\r\n")
        if not line.strip():
            return
        self.last_line = line.strip()
        if not line.startswith("tritex: "):
            return
        body = line[len("tritex: "):]
        if body.startswith("stage start "):
            parts = body.split(" ", 3)
            self.label = parts[3] if len(parts) > 3 else parts[2]
        elif body.startswith("stage end "):
            key = body.split(" ")[2]
            weight = STAGE_WEIGHTS.get(key, OTHER_STAGE)
            self._ended[key] = weight  # a stage run again (a redraw) does not count twice
            self.fraction = min(MAX_RUNNING, sum(self._ended.values()))
        elif body.startswith("note: "):
            self.notes.append(body[len("note: "):])
        else:
            self.error = body

    def failure(self, returncode: int) -> str:
        """The one sentence for a run that exited with ``returncode`` (not 0)."""
        if self.error:
            return self.error
        if returncode < 0:
            return f"tritex was stopped by signal {-returncode}"
        tail = f": {self.last_line}" if self.last_line else ""
        return f"tritex stopped with exit status {returncode}{tail}"


class Run:
    """One tritex process: started at once, followed by :meth:`poll` (the modal operator's
    timer) or :meth:`wait` (the synchronous path), stopped by :meth:`kill`."""

    def __init__(self, argv: list):
        self.argv = argv
        self.progress = Progress()
        self.returncode = None
        self.started = time.monotonic()
        try:
            self._proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                          text=True, errors="replace", env=_env())
        except OSError as exc:
            raise RunError(f"tritex could not be started ({exc.strerror or exc})") from None
        self._lines: list[str] = []
        self._lock = threading.Lock()
        # A thread drains stderr so that a chatty run never blocks on a full pipe, on any OS.
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self._proc.stderr:
            with self._lock:
                self._lines.append(line)
        self._proc.stderr.close()

    def _take(self) -> None:
        with self._lock:
            lines, self._lines = self._lines, []
        for line in lines:
            self.progress.feed(line)

    def poll(self) -> bool:
        """Read what arrived; True once the process has exited and its stderr is read."""
        if self.returncode is None and self._proc.poll() is not None:
            self._reader.join()
            self.returncode = self._proc.returncode
        self._take()
        return self.returncode is not None

    def wait(self, timeout=None) -> int:
        """Block until the process exits; its exit status."""
        self._proc.wait(timeout)
        self.poll()
        return self.returncode

    def kill(self) -> None:
        """Stop the process (Esc) and reap it."""
        if self._proc.poll() is None:
            self._proc.kill()
        self.wait()

    def check(self) -> None:
        """Raise :class:`RunError` with tritex's sentence if the run failed."""
        if self.returncode:
            raise RunError(self.progress.failure(self.returncode))


def _env() -> dict:
    return dict(os.environ, TRITEX_PROGRESS="lines")
