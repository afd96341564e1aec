"""``tritex bake``: the tiled texture painted into the mesh's own UVs, the mesh untouched."""

from __future__ import annotations

from pathlib import Path

from ..errors import ParameterError
from ..io_atomic import write_json_atomic
from ..progress import Stages
from . import given


def run_bake(args) -> None:
    """Run the subcommand with parsed ``args`` (see ``tritex bake --help``)."""
    from ..bake import Look, bake
    from ..bake.write import encode_outputs, write_all
    from ..materials import MaterialMap
    from ..render.contact_sheet import RenderUnavailable
    from .texture import parse_materials

    if args.output is None and args.image_only is None:
        raise ParameterError("parameter '--output' - missing; give -o OUT.glb (or .obj), or "
                             "--image-only OUT.png")
    for flag, value, allowed in (("--output", args.output, (".glb", ".obj")),
                                 ("--image-only", args.image_only, (".png",))):
        if value is not None and Path(value).suffix.lower() not in allowed:
            raise ParameterError(
                f"parameter '{flag}' - value '{value}' must end in {' or '.join(allowed)}")
    stages = Stages(quiet=args.quiet)
    placement = None if args.material_map is None else MaterialMap(
        args.material_map, **given(args, "mode", "up"))
    look = Look(materials=parse_materials(args.materials), material_map=placement,
                **given(args, "scale", "edge_length", "patches", "conditions", "tile_size",
                        "seed"))
    result = bake(args.mesh, look=look, stages=stages,
                  **given(args, "tiles", "uv", "size", "padding"))
    for note in result.notes:
        stages.note(note)
    written = []
    with stages.stage("write", "writing"):
        files = []
        if args.output is not None:
            files += encode_outputs(result, Path(args.output))
        if args.image_only is not None:
            files += encode_outputs(result, Path(args.image_only))
        written += write_all(files)
    if args.render:
        try:
            with stages.stage("render", f"rendering {args.render}"):
                written.append(result.render(args.render))
        except RenderUnavailable as exc:
            stages.note(str(exc))
    if args.report:
        write_json_atomic(args.report, result.report)
        written.append(args.report)
    stages.done(", ".join(str(p) for p in written))
