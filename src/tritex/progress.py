"""Per-stage progress on a terminal and per-stage wall times for the report."""

from __future__ import annotations

import contextlib
import os
import sys
import time

#: ``TRITEX_PROGRESS=lines`` makes every stage write a start and an end line on stderr, for
#: programs that run tritex and show its progress (the Blender add-on): ``tritex: stage start
#: KEY LABEL`` and ``tritex: stage end KEY SECONDS``.
PROGRESS_ENV = "TRITEX_PROGRESS"


class Stages:
    """Time named stages; show each on stderr while it runs when stderr is a terminal (or as
    machine-readable lines under ``TRITEX_PROGRESS=lines``, see :data:`PROGRESS_ENV`).

    Attributes
    ----------
    timings : dict of str to float
        Wall seconds per finished stage (summed over its runs), in the order they first ran.
    """

    def __init__(self, quiet: bool = False, stream=None):
        self.stream = stream or sys.stderr
        self.quiet = quiet
        self.show = not quiet and self.stream.isatty()
        self.lines = not quiet and os.environ.get(PROGRESS_ENV) == "lines"
        if self.lines:
            self.show = False
        self.timings: dict[str, float] = {}
        self._start = time.perf_counter()

    @contextlib.contextmanager
    def stage(self, key: str, label: str):
        """Run one stage: ``key`` names it in :attr:`timings`, ``label`` is what the user sees."""
        if self.show:
            self.stream.write(f"  {label} ...")
            self.stream.flush()
        elif self.lines:
            self.stream.write(f"tritex: stage start {key} {label}\n")
            self.stream.flush()
        t0 = time.perf_counter()
        try:
            yield
        finally:
            dt = time.perf_counter() - t0
            self.timings[key] = self.timings.get(key, 0.0) + dt  # a stage run again adds up
            if self.show:
                self.stream.write(f"\r  {label}: {dt:.2f} s\n")
                self.stream.flush()
            elif self.lines:
                self.stream.write(f"tritex: stage end {key} {dt:.3f}\n")
                self.stream.flush()

    def note(self, message: str) -> None:
        """Tell the user something worth knowing about the result (unless quiet)."""
        if not self.quiet:
            self.stream.write(f"tritex: note: {message}\n")

    def done(self, what: str) -> None:
        """The closing line of a run on a terminal: what was written, and the total time."""
        if self.show:
            self.stream.write(f"  done in {self.total():.2f} s: {what}\n")

    def total(self) -> float:
        """Seconds since the stages object was made."""
        return time.perf_counter() - self._start


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far, in MiB."""
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
