import json

from tritex.cli import main


def test_tiles_command_writes_everything(tmp_path, capsys):
    out = tmp_path / "set"
    rc = main(["tiles", "--kind", "perlin", "--preset", "marble", "--conditions", "2",
               "--variants", "2", "--tile-size", "64", "--gutter", "4", "--seed", "3",
               "-o", str(out)])
    assert rc == 0
    for name in ("tileset.json", "atlas.png", "contact.png", "assembled.png"):
        assert (out / name).stat().st_size > 0
    spec = json.loads((out / "tileset.json").read_text())
    assert len(spec["tiles"]) == 8 and spec["generator"]["preset"] == "marble"
    assert "tileset.json" in capsys.readouterr().out


def test_bad_parameter_is_one_sentence(tmp_path, capsys):
    rc = main(["tiles", "--tile-size", "3", "-o", str(tmp_path)])
    assert rc == 2
    err = capsys.readouterr().err
    assert "parameter 'tile_size' - value '3' is outside the range of 16-4096" in err
    assert not any(tmp_path.iterdir())


def test_materials_option(tmp_path):
    rc = main(["tiles", "--materials", "forest=fbm,ground=stone", "--conditions", "1",
               "--tile-size", "64", "--gutter", "4", "-o", str(tmp_path)])
    assert rc == 0
    spec = json.loads((tmp_path / "tileset.json").read_text())
    assert spec["materials"] == ["forest", "ground"] and len(spec["tiles"]) == 4


def test_small_tiles_narrow_the_default_gutter(tmp_path):
    # The CLI leaves --gutter to the library, which narrows it for 64 px tiles (as
    # generate_tileset(tile_size=64) does) instead of refusing its own literal 8.
    from tritex import generate_tileset

    assert main(["tiles", "--tile-size", "64", "-q", "-o", str(tmp_path)]) == 0
    spec = json.loads((tmp_path / "tileset.json").read_text())
    expected = generate_tileset(tile_size=64)
    assert spec["tile_size_px"] == 64 and spec["gutter_px"] == expected.gutter_px < 8
