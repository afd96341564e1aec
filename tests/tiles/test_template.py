"""Hand-painted templates (issue 6): the template and its guide, a painting refused with the
tiles and edges named, repaired with --fix until the outside checker passes."""

from __future__ import annotations

import json

import numpy as np
from PIL import Image

from tests.conftest import photo_path
from tests.outside_checkers import check_tileset
from tritex.cli import main


def paint(src, dst, seed=0):
    """Splash discs over an atlas, across tiles and bands."""
    from PIL import ImageDraw

    im = Image.open(src).convert("RGB")
    draw = ImageDraw.Draw(im)
    rng = np.random.default_rng(seed)
    for _ in range(30):
        x, y, r = rng.integers(0, im.width), rng.integers(0, im.height), rng.integers(4, 14)
        colour = tuple(int(v) for v in rng.integers(0, 255, 3))
        draw.ellipse([x - r, y - r, x + r, y + r], fill=colour)
    im.save(dst)


def test_grey_template_and_guide(tmp_path):
    assert main(["template", "--conditions", "3", "--tile-size", "64", "--gutter", "4",
                 "-o", str(tmp_path), "-q"]) == 0
    spec = json.loads((tmp_path / "tileset.json").read_text())
    assert spec["generator"]["kind"] == "template" and len(spec["tiles"]) == 11
    guide = np.asarray(Image.open(tmp_path / "guide.png"))
    atlas = np.asarray(Image.open(tmp_path / "atlas.png"))
    assert guide.shape[:2] == atlas.shape[:2] and guide.shape[2] == 4
    assert (guide[..., 3] > 0).mean() > 0.05 and (guide[..., 3] == 0).mean() > 0.3
    assert (atlas == 128).all()


def test_painting_refused_then_fixed(tmp_path, capsys):
    tpl = tmp_path / "tpl"
    assert main(["template", "--conditions", "2", "--from-image", str(photo_path("brick")),
                 "--tile-size", "96", "--gutter", "4", "-o", str(tpl), "-q"]) == 0
    # Unpainted, the template passes as it is.
    assert main(["tiles", "--from-template", str(tpl / "atlas.png"), "--manifest",
                 str(tpl / "tileset.json"), "-o", str(tmp_path / "as_is"), "-q"]) == 0
    painted = tmp_path / "painted.png"
    paint(tpl / "atlas.png", painted)
    capsys.readouterr()
    assert main(["tiles", "--from-template", str(painted), "--manifest",
                 str(tpl / "tileset.json"), "-o", str(tmp_path / "bad"), "-q"]) == 2
    err = capsys.readouterr().err
    assert "disagrees on" in err and "tile " in err and "edge " in err and "--fix" in err
    assert main(["tiles", "--from-template", str(painted), "--manifest",
                 str(tpl / "tileset.json"), "--fix", "-o", str(tmp_path / "fixed"), "-q"]) == 0
    fig = check_tileset(tmp_path / "fixed")
    assert fig["edge_error_mean"] <= 0.5 and fig["edge_error_max"] <= 3.0
    report = json.loads((tmp_path / "fixed" / "template_report.json").read_text())
    assert not report["before"]["ok"] and report["after"]["ok"]
    # Away from the bands the painting is kept.
    before = np.asarray(Image.open(painted).convert("RGB"))
    after = np.asarray(Image.open(tmp_path / "fixed" / "atlas.png"))
    assert (before == after).all(axis=2).mean() > 0.5


def test_template_errors(tmp_path, capsys):
    tpl = tmp_path / "tpl"
    assert main(["template", "--tile-size", "64", "--gutter", "4", "-o", str(tpl), "-q"]) == 0
    Image.new("RGB", (10, 10)).save(tmp_path / "small.png")
    assert main(["tiles", "--from-template", str(tmp_path / "small.png"), "--manifest",
                 str(tpl / "tileset.json"), "-o", str(tmp_path / "o")]) == 2
    assert "without resizing" in capsys.readouterr().err
    assert main(["tiles", "--from-template", str(tmp_path / "small.png"), "-o",
                 str(tmp_path / "o")]) == 2
    assert "--manifest" in capsys.readouterr().err
    assert main(["tiles", "--fix", "-o", str(tmp_path / "o")]) == 2
