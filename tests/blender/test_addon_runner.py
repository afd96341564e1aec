"""The add-on's runner (stdlib only): the command lines it builds, how it reads tritex's
progress and errors, and stopping a run (Esc)."""

import time

import pytest

from tests.blender.conftest import fake_tritex, load_runner, tritex_executable
from tests.conftest import REPO

runner = load_runner()
SPOT = REPO / "data" / "spot.obj"


def test_command_lines_leave_unset_options_to_tritex():
    options = {"scale": 0.05, "tiles": "stone", "conditions": 2, "seed": 0, "size": 0}
    assert runner.command_line("tx", "CUT", "in.glb", "out.glb", options) == [
        "tx", "texture", "in.glb", "-o", "out.glb", "--scale", "0.05", "--tiles", "stone",
        "--conditions", "2"]
    bake = runner.command_line("tx", "BAKE", "in.glb", "out.png", dict(options, size=512),
                               accepted={"--size", "--seed", "--tiles"})
    assert bake == ["tx", "bake", "in.glb", "--image-only", "out.png", "--uv", "existing",
                    "--tiles", "stone", "--size", "512"]


def test_progress_lines_make_a_fraction_and_the_error_sentence():
    progress = runner.Progress()
    seen = []
    for line in ["tritex: stage start load loading", "tritex: stage end load 0.5",
                 "tritex: stage start tiling geodesics, cut, UV",
                 "tritex: note: a.glb: the texture mesh was made denser at 1 places",
                 "tritex: stage end tiling 1.0", "tritex: stage end tiling 1.0",
                 "tritex: stage end something_else 0.1",
                 "tritex: parameter 'scale' - value '5.0' is outside the range of 0-1"]:
        progress.feed(line + "\n")
        seen.append(progress.fraction)
    assert seen == sorted(seen) and 0 < seen[-1] <= runner.MAX_RUNNING
    assert seen[5] == seen[4]  # a stage run twice counts once
    assert progress.label == "geodesics, cut, UV"
    assert progress.notes == ["a.glb: the texture mesh was made denser at 1 places"]
    assert progress.failure(2) == "parameter 'scale' - value '5.0' is outside the range of 0-1"
    crashed = runner.Progress()
    crashed.feed("Traceback (most recent call last):\n")
    crashed.feed("MemoryError\n")
    assert crashed.failure(1) == "tritex stopped with exit status 1: MemoryError"


def test_executable_from_preferences_or_path(tmp_path, monkeypatch):
    with pytest.raises(runner.RunError, match="does not exist or cannot be run"):
        runner.find_executable(str(tmp_path / "nope"))
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(runner.RunError, match="no 'tritex' executable was found on PATH"):
        runner.find_executable("")
    fake_tritex(tmp_path).rename(tmp_path / "tritex")
    assert runner.find_executable("") == str(tmp_path / "tritex")


def test_commands_offered(tmp_path):
    exe = str(tritex_executable())
    assert {"--scale", "--tiles", "--conditions", "--seed", "--tile-size"} <= \
        runner.command_flags(exe, "texture")
    fake = str(fake_tritex(tmp_path))
    assert runner.command_flags(fake, "no-such-command") is None
    assert runner.offers(fake, "bake") and {"--size", "--uv"} <= runner.command_flags(fake, "bake")


def test_a_real_run_reports_stages_and_kill_stops_it(tmp_path):
    exe = str(tritex_executable())
    out = tmp_path / "s.glb"
    argv = runner.command_line(exe, "CUT", str(SPOT), str(out),
                               {"scale": 0.08, "size": 64, "tiles": "cells"})
    run = runner.Run(argv)
    while not run.poll():
        if run.progress.label != "starting":  # the first stage began: stop it as Esc does
            run.kill()
        time.sleep(0.05)
    assert run.returncode < 0 and not out.exists()
    with pytest.raises(runner.RunError, match="stopped by signal"):
        run.check()
