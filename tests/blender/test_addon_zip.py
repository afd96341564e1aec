"""``tritex blender-addon`` and the zip it writes (tritex.blender.package); no Blender here."""

import ast
import zipfile

import tomllib

from tritex import __version__
from tritex.blender import ADDON_MODULE, write_addon
from tritex.blender.package import addon_files
from tritex.cli import main


def test_cli_writes_one_folder_with_manifest_and_bl_info(tmp_path):
    out = tmp_path / "tritex.zip"
    assert main(["blender-addon", "-o", str(out), "-q"]) == 0
    names = zipfile.ZipFile(out).namelist()
    assert names == [f"{ADDON_MODULE}/{p.name}" for p in addon_files()]
    assert {f"{ADDON_MODULE}/__init__.py", f"{ADDON_MODULE}/blender_manifest.toml"} <= set(names)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tritex.zip"]  # no temporary file


def test_versions_agree_with_tritex(tmp_path):
    with zipfile.ZipFile(write_addon(tmp_path / "a.zip")) as zf:
        manifest = tomllib.loads(zf.read(f"{ADDON_MODULE}/blender_manifest.toml").decode())
        init = ast.parse(zf.read(f"{ADDON_MODULE}/__init__.py"))
    bl_info = next(ast.literal_eval(node.value) for node in init.body
                   if isinstance(node, ast.Assign) and node.targets[0].id == "bl_info")
    assert manifest["id"] == ADDON_MODULE and manifest["type"] == "add-on"
    assert manifest["version"] == __version__
    assert ".".join(map(str, bl_info["version"])) == __version__
    assert manifest["blender_version_min"] == "4.2.0" and bl_info["blender"] == (4, 2, 0)


def test_same_source_same_bytes(tmp_path):
    assert write_addon(tmp_path / "a.zip").read_bytes() == \
        write_addon(tmp_path / "b.zip").read_bytes()


def test_output_must_be_a_zip(tmp_path, capsys):
    assert main(["blender-addon", "-o", str(tmp_path / "a.tar")]) == 2
    assert capsys.readouterr().err.splitlines() == [
        f"tritex: parameter '--output' - value '{tmp_path / 'a.tar'}' must end in .zip"]
    assert not list(tmp_path.iterdir())
