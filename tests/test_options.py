"""The options tree: defaults, ranges, dotted overrides, and knobs that reach their stage."""

import numpy as np
import pytest

import tritex
from tests.surface.conftest import make_texture_mesh
from tritex.cli import main
from tritex.options import knob_values, parsed_options
from tritex.options_fields import with_overrides
from tritex.surface.texture_mesh.options import BoundaryOptions, RemeshOptions


def test_defaults_are_the_values_the_stages_were_tuned_with():
    o = tritex.Options()
    assert o.uv.method == "harmonic" and o.uv.mips.sweeps == 60
    assert o.texture_mesh.remesh.refine_factor == 1.4
    assert o.texture_mesh.boundary.chord_range == (0.6, 1.5)
    assert o.texture_mesh.thin.tip_attempts == ((1.5, 3.0), (1.5, 3.0), (2.0, 3.0))
    assert o.tiling.repair.max_rounds == 12 and o.cut.geodesics.workers == 2
    assert o.tiles.worley.packing == 0.7


def test_every_knob_is_listed_once_by_its_dotted_name():
    keys = knob_values(tritex.Options())
    assert len(keys) > 150
    assert keys["uv.mips.sweep_gain"] == 1e-4
    assert all(k.split(".")[0] in ("texture_mesh", "cut", "uv", "tiling", "tiles") for k in keys)


def test_a_knob_out_of_its_range_names_its_class_and_field():
    with pytest.raises(tritex.ParameterError, match=r"RemeshOptions\.refine_factor.*1\.05-4"):
        RemeshOptions(refine_factor=1.0)
    with pytest.raises(tritex.ParameterError, match=r"BoundaryOptions\.chord_range"):
        BoundaryOptions(chord_range=(0.6, 9.0))  # each element in the range
    with pytest.raises(tritex.ParameterError, match="an integer"):
        RemeshOptions(iterations=2.5)


def test_dotted_overrides_set_nested_knobs_and_keep_the_rest():
    o = with_overrides(tritex.Options(), {"uv.mips.sweeps": "80",
                                          "texture_mesh.boundary.chord_range": "0.5,1.6"})
    assert o.uv.mips.sweeps == 80 and o.texture_mesh.boundary.chord_range == (0.5, 1.6)
    assert o.uv.mips.backtracks == 10 and o.tiling == tritex.Options().tiling
    assert hash(o) != hash(tritex.Options())  # frozen, so usable as a key


@pytest.mark.parametrize("pair, message", [
    ("uv.mips.sweepz=1", "names no option; at 'uv.mips' they are: sweeps"),
    ("uv.mips=1", "names a group of options"),
    ("uv.mips.sweeps=x", "is not int, like the default 60"),
    ("uv.mips.sweeps=-1", r"'--option uv.mips.sweeps' - value '-1' is outside the range"),
    ("uv.method=lscm", "is not one of harmonic, geodesic"),
    ("uv.mips.sweeps", "is not KEY=VALUE"),
])
def test_bad_overrides_are_refused_in_one_sentence(pair, message):
    with pytest.raises(tritex.ParameterError, match=message):
        parsed_options([pair])


def test_a_knob_reaches_its_stage():
    """MIPS off: the tiling's UVs are the mean-value map's, not the refined ones."""
    tm = make_texture_mesh("spot", 0.05)
    refined = tritex.tile_surface(tm.mesh, tm)
    plain = tritex.tile_surface(tm.mesh, tm, options=parsed_options(["uv.mips.sweeps=0"]))
    assert refined.uv.shape == plain.uv.shape and not np.array_equal(refined.uv, plain.uv)
    assert refined.figures.distortion["conformal_p95"] < plain.figures.distortion["conformal_p95"]


def test_the_cli_lists_and_refuses_options(capsys, tmp_path):
    main(["options", "uv.mips"])
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "uv.mips.sweeps = 60" and len(out) == 7
    status = main(["texture", "missing.obj", "-o", str(tmp_path / "x.glb"), "--option", "uv.x=1"])
    assert status == 2 and not (tmp_path / "x.glb").exists()
    assert "names no option" in capsys.readouterr().err
