"""``tritex view``: argument checks, the local server's routes, and ``--screenshot`` end to end
(headless Chromium over the DevTools pipe, no node), judged by numbers."""

from __future__ import annotations

import json
import subprocess
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from tests.conftest import REPO
from tests.viewer.conftest import VIEWER
from tests.viewer.viewer_images import PANEL_PX, changed, detail, load, model_mask
from tritex import ParameterError
from tritex.cli import main
from tritex.commands.view import load_models, page_url, parse_show, parse_size, parse_view
from tritex.viewer import ViewerModel, ViewerServer, find_report


# ---------------------------------------------------------------- arguments (no browser)
def test_parse_size_and_show():
    assert parse_size("640x480") == (640, 480)
    assert parse_show("texture, boundaries") == ["texture", "boundaries"]
    assert parse_show(None) is None and parse_show("") == []
    with pytest.raises(ParameterError, match="'--size' - value 'big'"):
        parse_size("big")
    with pytest.raises(ParameterError, match="range of 64-4096"):
        parse_size("10x480")
    with pytest.raises(ParameterError, match="'--show' - value 'shadows' is not one of"):
        parse_show("texture,shadows")
    assert parse_view("1, 0.5,0") == "1,0.5,0" and parse_view(None) is None
    for bad in ("0,0,0", "1,2", "a,b,c", "nan,0,1"):
        with pytest.raises(ParameterError, match="'--view'"):
            parse_view(bad)


def test_page_url_query():
    assert page_url("http://127.0.0.1:1/", None) == "http://127.0.0.1:1/"
    assert page_url("http://127.0.0.1:1/", ["texture", "mip"], "1,0,0") == (
        "http://127.0.0.1:1/?show=texture,mip&view=1,0,0")


def test_load_models_checks_files_and_finds_reports(tmp_path):
    glb = tmp_path / "a.glb"
    glb.write_bytes(b"glTF")
    assert load_models([str(glb)], None)[0].report is None
    (tmp_path / "a.report.json").write_text('{"seams": {}}')
    assert find_report(glb) == tmp_path / "a.report.json"
    assert load_models([str(glb)], None)[0].report == {"seams": {}}
    with pytest.raises(ParameterError, match="must be a .glb"):
        load_models([str(tmp_path / "a.obj")], None)
    with pytest.raises(ParameterError, match="does not exist"):
        load_models([str(tmp_path / "missing.glb")], None)
    with pytest.raises(ParameterError, match="give one or two"):
        load_models([str(glb)] * 3, None)
    with pytest.raises(ParameterError, match="2 reports for 1 files"):
        load_models([str(glb)], ["x.json", "y.json"])
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(ParameterError, match="not a readable JSON report"):
        load_models([str(glb)], [str(tmp_path / "bad.json")])


def test_cli_refuses_bad_input_with_one_line(tmp_path, capsys):
    assert main(["view", str(tmp_path / "x.obj"), "--screenshot", "x.png"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("tritex: parameter 'FILE'") and err.count("\n") == 1


# ---------------------------------------------------------------- the server (no browser)
def _get(url):
    with urllib.request.urlopen(url, timeout=10) as r:
        return r.status, r.headers.get("Content-Type"), r.read()


def test_server_routes(built_page, tmp_path):
    glb = tmp_path / "m.glb"
    glb.write_bytes(b"glTF-bytes")
    with ViewerServer([ViewerModel(glb, {"seams": {"color_error_max": 1.5}})]) as server:
        assert server.url.startswith("http://127.0.0.1:")
        assert server.httpd.server_address[0] == "127.0.0.1"
        status, ctype, body = _get(server.url)
        assert status == 200 and ctype.startswith("text/html") and b"viewer.js" in body
        _, ctype, _ = _get(server.url + "viewer.js")
        assert ctype.startswith("text/javascript")
        config = json.loads(_get(server.url + "config.json")[2])
        assert config["models"] == [{"url": "model/0.glb", "name": "m.glb",
                                     "report": {"seams": {"color_error_max": 1.5}}}]
        assert _get(server.url + "model/0.glb")[2] == b"glTF-bytes"
        for bad in ("model/1.glb", "model/../m.glb", "../pyproject.toml", "static/viewer.js",
                    "model/-1.glb"):
            with pytest.raises(urllib.error.HTTPError) as info:
                _get(server.url + bad)
            assert info.value.code == 404, bad


def test_server_reports_a_busy_port(built_page, tmp_path):
    from tritex.viewer import ViewerUnavailable

    with ViewerServer([ViewerModel(tmp_path / "m.glb")]) as first:
        with pytest.raises(ViewerUnavailable, match=f"'--port' - value '{first.port}'"):
            ViewerServer([ViewerModel(tmp_path / "m.glb")], port=first.port)


def test_page_is_built_from_the_current_sources(built_page, playwright, tmp_path):
    """The served page is what viewer/build.mjs makes of viewer/src now (make rebuilds it)."""
    subprocess.run([playwright, "build.mjs", "--out", str(tmp_path)], cwd=VIEWER, check=True,
                   timeout=120)
    for name in ("index.html", "viewer.css", "viewer.js"):
        assert (tmp_path / name).read_bytes() == (built_page / name).read_bytes(), name


# ---------------------------------------------------------------- --screenshot (Chromium)
@pytest.fixture(scope="module")
def shots(chromium, glbs, tmp_path_factory) -> dict[str, Path]:
    """Screenshots written by the CLI: default, --show boundaries, and two files."""
    out = tmp_path_factory.mktemp("view-cli")
    cells, marble = str(glbs["cells"]), str(glbs["marble"])
    runs = {
        "default": [cells],
        "boundaries": [cells, "--show", "texture,boundaries"],
        "pair": [cells, marble, "--size", "1200x600"],
    }
    for name, args in runs.items():
        assert main(["-q", "view", *args, "--screenshot", str(out / f"{name}.png")]) == 0, name
    return {name: out / f"{name}.png" for name in runs}


def test_screenshot_shows_the_textured_model_and_the_report(shots):
    img = load(shots["default"])
    assert img.shape == (800, 1280, 3)
    canvas, panel = img[:, PANEL_PX:], img[:, :PANEL_PX]
    mask = model_mask(canvas)
    assert 0.10 < mask.mean() < 0.60, mask.mean()
    assert detail(canvas, mask) > 6.0                 # the texture, not plain shading
    # The panel has text in it (toggles, the report found beside spot.glb).
    assert np.abs(np.diff(panel.mean(axis=2), axis=1)).mean() > 1.0


def test_screenshot_show_option_turns_toggles_on(shots):
    a = load(shots["default"])[:, PANEL_PX:]
    b = load(shots["boundaries"])[:, PANEL_PX:]
    assert changed(a, b, model_mask(a)) > 0.15


def test_screenshot_of_two_files_side_by_side(shots):
    img = load(shots["pair"])
    assert img.shape == (600, 1200, 3)
    canvas = img[:, PANEL_PX:]
    half = canvas.shape[1] // 2
    left, right = model_mask(canvas[:, :half]), model_mask(canvas[:, half:])
    assert 0.1 < left.mean() < 0.8 and 0.1 < right.mean() < 0.8
    assert np.mean(left != right) < 0.02                 # one camera, same mesh


def test_screenshot_from_the_installed_command(chromium, glbs, tmp_path):
    """The console script, as a user runs it (``make test`` then ``tritex view``)."""
    out = tmp_path / "shot.png"
    tritex = REPO / ".venv" / "bin" / "tritex"
    if not tritex.exists():
        pytest.skip("no .venv/bin/tritex (run `make test`)")
    proc = subprocess.run([str(tritex), "view", str(glbs["cells"]), "--screenshot", str(out),
                           "--size", "640x400"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == str(out)
    assert load(out).shape == (400, 640, 3)


def test_serving_mode_prints_the_url_and_serves_the_model(built_page, glbs):
    """``tritex view FILE --no-browser --port 0``: one line with the URL, then it serves."""
    import sys

    proc = subprocess.Popen(
        [sys.executable, "-m", "tritex.cli", "view", str(glbs["cells"]), "--no-browser",
         "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    try:
        line = proc.stdout.readline()
        assert line.startswith("tritex view: serving spot.glb at http://127.0.0.1:"), line
        url = line.split(" at ")[1].split()[0]
        assert _get(url + "model/0.glb")[2] == glbs["cells"].read_bytes()
        assert json.loads(_get(url + "config.json")[2])["models"][0]["report"] is not None
    finally:
        proc.terminate()
        proc.wait(timeout=10)
