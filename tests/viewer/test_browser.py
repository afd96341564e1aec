"""The viewer in a real browser: playwright-core drives Debian's Chromium (headless, WebGL on
SwiftShader) through viewer/scripts/browser-check.mjs, once for the module; the tests judge its
screenshots by numbers (tests/viewer/viewer_images.py).

Canvas screenshots are 1000 x 800 (a 1280 x 800 window less the 280-pixel panel).
"""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

from tests.viewer.conftest import VIEWER
from tests.viewer.viewer_images import bbox, changed, detail, erode, load, model_mask, saturation
from tritex.viewer import ViewerModel, ViewerServer

TOGGLES = ("texture", "boundaries", "wireframe", "patches", "mip")


@pytest.fixture(scope="module")
def run(playwright, glbs, tmp_path_factory):
    """The browser check's result.json, with its screenshots loaded as ``shots[name]``."""
    out = tmp_path_factory.mktemp("browser")
    report = json.loads(glbs["report"].read_text())
    single = ViewerServer([ViewerModel(glbs["cells"], report)])
    pair = ViewerServer([ViewerModel(glbs["cells"], report), ViewerModel(glbs["marble"])])
    with single, pair:
        proc = subprocess.run(
            [playwright, "scripts/browser-check.mjs", "--single", single.url,
             "--pair", pair.url, "--out", str(out)],
            cwd=VIEWER, capture_output=True, text=True, timeout=240,
        )
    assert proc.returncode == 0, proc.stderr[-3000:]
    result = json.loads((out / "result.json").read_text())
    result["shots"] = {k: load(v) for k, v in result["screenshots"].items()}
    result["urls"] = (single.url, pair.url)
    return result


def test_page_loads_without_errors_or_outside_requests(run):
    assert run["consoleErrors"] == []
    assert run["pageErrors"] == []
    for page in ("single", "dropped", "pair"):
        assert run["pages"][page]["errors"] == [], page
    # No CDN, no network: every request goes to the local server (or a blob it made).
    allowed = tuple(run["urls"]) + tuple("blob:" + u for u in run["urls"])
    outside = [u for u in run["requests"] if not u.startswith(allowed)]
    assert outside == []
    assert "SwiftShader" in (run["webgl"] or "") or run["webgl"] == "webgl2"


def test_model_covers_a_sensible_part_of_the_frame(run):
    img = run["shots"]["default"]
    mask = model_mask(img)
    h, w = mask.shape
    assert (w, h) == (1000, 800)
    # Fitted to a unit sphere at 1.08 radii of margin: the cow fills 10-60% of the frame,
    # wholly inside it, around the middle.
    assert 0.10 < mask.mean() < 0.60, mask.mean()
    x0, y0, x1, y1 = bbox(mask)
    assert x0 > 5 and y0 > 5 and x1 < w - 6 and y1 < h - 6
    assert (x1 - x0) > 0.3 * w and (y1 - y0) > 0.5 * h
    cy, cx = np.argwhere(mask).mean(axis=0)
    assert abs(cx - w / 2) < 0.15 * w and abs(cy - h / 2) < 0.15 * h


def test_texture_is_visible(run):
    textured, plain = run["shots"]["default"], run["shots"]["toggle-texture"]
    mask = model_mask(textured)
    # Pixel-scale detail (Laplacian RMS) from the cells pattern, and its colour; without the
    # texture the same surface is smoothly shaded grey.
    assert detail(textured, mask) > 3 * detail(plain, model_mask(plain))
    assert detail(textured, mask) > 6.0
    assert np.std(textured[erode(mask)].mean(axis=1)) > 10.0
    assert saturation(textured, mask) > 0.25
    assert saturation(plain, model_mask(plain)) < 0.05
    assert run["pages"]["toggle-texture"]["texture"] is False


@pytest.mark.parametrize("toggle", TOGGLES)
def test_each_toggle_changes_the_model_and_only_the_model(run, toggle):
    base, img = run["shots"]["default"], run["shots"][f"toggle-{toggle}"]
    mask = model_mask(base) | model_mask(img)
    assert changed(base, img, mask) > 0.15, toggle
    # Nothing changes away from the model (antialiased silhouette pixels aside).
    assert changed(base, img, erode(~mask, 2)) == 0.0, toggle
    state = run["pages"][f"toggle-{toggle}"]
    assert state[toggle] is (toggle != "texture")


def test_toggles_draw_what_they_say(run):
    s = run["shots"]
    mask = model_mask(s["default"])
    # Boundaries: a red-pink line colour (1.0, 0.05, 0.3) appears along patch edges.
    pink = lambda img: ((img[..., 0] > 200) & (img[..., 1] < 90) & (img[..., 2] > 60)  # noqa: E731
                        & (img[..., 2] < 170))[mask].mean()
    assert pink(s["toggle-boundaries"]) > 0.10 and pink(s["default"]) < 0.01
    # Wireframe: dark lines, so the model gets darker.
    assert s["toggle-wireframe"][mask].mean() < 0.85 * s["default"][mask].mean()
    # Flat patch colours: many distinct hues, and strongly saturated.
    assert saturation(s["toggle-patches"], mask) > saturation(s["default"], mask) + 0.1
    quant = (s["toggle-patches"][erode(mask)] // 32).astype(int)
    assert len(np.unique(quant[:, 0] * 64 + quant[:, 1] * 8 + quant[:, 2])) > 40
    # Mip levels: the ramp's yellows and oranges dominate at this zoom (atlas ~ 1000 px).
    assert saturation(s["toggle-mip"], mask) > 0.5


def test_toggling_back_restores_the_picture_exactly(run):
    assert changed(run["shots"]["default"], run["shots"]["default-again"]) == 0.0


def test_orbit_drag_turns_the_model(run):
    a, b = run["shots"]["default"], run["shots"]["orbit"]
    assert changed(a, b, model_mask(a) | model_mask(b)) > 0.3


def test_drop_opens_a_second_model_side_by_side_with_a_linked_camera(run):
    page = run["pages"]["dropped"]
    assert [m["name"] for m in page["state"]["models"]] == ["spot.glb", "dropped.glb"]
    assert "dropped.glb" in page["labels"]
    for name in ("dropped", "dropped-orbit"):
        img = run["shots"][name]
        left, right = img[:, :500], img[:, 500:]
        # The same model under one camera: both halves show it, pixel for pixel alike.
        assert 0.1 < model_mask(left).mean() < 0.8 and 0.1 < model_mask(right).mean() < 0.8
        assert changed(left, right) < 0.01, name
    # The orbit drag turned both views.
    a, b = run["shots"]["dropped"], run["shots"]["dropped-orbit"]
    assert changed(a[:, :500], b[:, :500]) > 0.1 and changed(a[:, 500:], b[:, 500:]) > 0.1


def test_two_files_side_by_side(run):
    page = run["pages"]["pair"]
    assert [m["name"] for m in page["state"]["models"]] == ["spot.glb", "spot-marble.glb"]
    assert "left: spot.glb" in page["panel"] and "right: spot-marble.glb" in page["panel"]
    img, patches = run["shots"]["pair"], run["shots"]["pair-patches"]
    left, right = img[:, :500], img[:, 500:]
    lm, rm = model_mask(left), model_mask(right)
    assert 0.1 < lm.mean() < 0.8 and 0.1 < rm.mean() < 0.8
    # Same mesh, same camera: same silhouette; different tiles: different pixels.
    assert np.mean(lm != rm) < 0.01
    assert changed(left, right, lm & rm) > 0.3
    # One toggle applies to both.
    assert changed(left, patches[:, :500], lm) > 0.15
    assert changed(right, patches[:, 500:], rm) > 0.15


def test_report_panel_shows_the_report(run, glbs):
    report = json.loads(glbs["report"].read_text())
    page = run["pages"]["single"]
    assert page["hasReport"] == 1
    text = page["panel"]
    for label in ("texture triangles", "colour error mean", "conformal p95", "total (s)"):
        assert label in text
    assert f"{report['texture_mesh']['triangles']:,}" in text
    assert f"{report['distortion']['conformal_p95']:.3g}" in text
    assert page["state"]["models"][0]["patches"] == report["texture_mesh"]["triangles"]
