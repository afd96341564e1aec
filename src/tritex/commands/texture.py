"""``tritex texture``: the whole job, mesh in, textured .glb (or OBJ) out."""

from __future__ import annotations

from pathlib import Path

from ..errors import ParameterError
from ..io_atomic import write_json_atomic
from ..progress import Stages


def run_texture(args) -> None:
    """Run the subcommand with parsed ``args`` (see ``tritex texture --help``)."""
    from ..pipeline import texture
    from ..render.contact_sheet import RenderUnavailable

    out = Path(args.output)
    if out.suffix.lower() not in (".glb", ".obj"):
        raise ParameterError(
            f"parameter '--output' - value '{args.output}' must end in .glb (or .obj)"
        )
    stages = Stages(quiet=args.quiet)
    result = texture(
        args.mesh, args.tiles, scale=args.scale, edge_length=args.edge_length,
        patches=args.patches, conditions=args.conditions, uv=args.uv,
        tile_size=args.tile_size, seed=args.seed, materials=parse_materials(args.materials),
        material_map=args.material_map, material_mode=args.material_mode, up=args.up,
        stages=stages,
    )
    for r in result.texture_mesh.refinements:
        stages.note(f"component {r.component} was remeshed at edge length {r.edge_length:.4g}: "
                    f"{r.reason}")
    with stages.stage("write", f"writing {out}"):
        result.save(out)
        if args.obj and out.suffix.lower() == ".glb":
            result.save(out.with_suffix(".obj"))
    if args.render:
        try:
            with stages.stage("render", f"rendering {args.render}"):
                result.render(args.render)
        except RenderUnavailable as exc:
            stages.note(str(exc))
    if args.report:
        result.report["timings_s"]["export"] = round(
            result.report["timings_s"].get("export", 0.0) + stages.timings["write"], 4
        )
        write_json_atomic(args.report, result.report)


def parse_materials(text):
    """``"forest=scales,ground=stone"`` as ``{"forest": "scales", "ground": "stone"}``."""
    if not text:
        return None
    out = {}
    for item in text.split(","):
        name, sep, preset = (part.strip() for part in item.partition("="))
        if not sep or not name or not preset or name in out:
            raise ParameterError(
                f"parameter '--materials' - item '{item}' is not NAME=PRESET (each name once), "
                "e.g. --materials forest=scales,ground=stone"
            )
        out[name] = preset
    if len(out) < 2:
        raise ParameterError(f"parameter '--materials' - value '{text}' names fewer than 2")
    return out
