"""``tritex texture-mesh``: lay the texture mesh on a surface and write it with its report."""

from __future__ import annotations

from pathlib import Path

from ..errors import ParameterError
from ..export.ply import ply_bytes
from ..io_atomic import atomic_path, write_json_atomic
from ..mesh import load_mesh
from ..pipeline import DEFAULT_SCALE
from ..progress import Stages, peak_rss_mb
from ..surface import texture_mesh
from . import given
from .options import options_from

MESH_OUTPUTS = (".ply", ".obj")


def run_texture_mesh(args) -> None:
    """Run the subcommand with parsed ``args`` (see ``tritex texture-mesh --help``)."""
    out = Path(args.output)
    if out.suffix.lower() not in MESH_OUTPUTS:
        raise ParameterError(
            f"parameter '--output' - value '{args.output}' has no mesh extension; "
            f"use one of {', '.join(MESH_OUTPUTS)}"
        )
    size = {"scale": args.scale, "edge_length": args.edge_length, "patches": args.patches}
    if all(v is None for v in size.values()):
        size["scale"] = DEFAULT_SCALE
    png = args.patches_render
    if png and Path(png).suffix.lower() != ".png":
        raise ParameterError(
            f"parameter '--patches-render' - value '{png}' is not a .png file; "
            "give a path ending in .png"
        )
    options = options_from(args)  # before the load, so a bad --option fails at once
    stages = Stages(quiet=args.quiet)
    with stages.stage("load", f"loading {args.mesh}"):
        mesh = load_mesh(args.mesh)
    if png:
        tm = _tiled_and_rendered(mesh, {**size, **given(args, "seed"), "options": options},
                                 png, stages)
    else:
        with stages.stage("texture_mesh", "texture mesh"):
            tm = texture_mesh(mesh, **size, **given(args, "seed"),
                              options=options.texture_mesh)
    for r in tm.refinements:
        stages.note(
            f"component {r.component} was remeshed at edge length {r.edge_length:.4g} "
            f"instead of {tm.edge_length:.4g}: {r.reason}"
        )
    with stages.stage("export", f"writing {out}"):
        write_texture_mesh(tm, out)
    if args.report:
        timings = dict(stages.timings, total=stages.total())
        write_json_atomic(args.report, texture_mesh_report(tm, timings))
    stages.done(", ".join(str(p) for p in (out, png, args.report) if p))


def _tiled_and_rendered(mesh, options, path, stages):
    """Lay and tile the texture mesh, write the patch picture to ``path``; returns the texture
    mesh the patches follow (the tiling may have repaired or refined it, or drawn it again),
    which is then the one written."""
    from ..render.patches import render_patches
    from ..surface.tiling.draws import tiled_surface

    tiled = tiled_surface(mesh, stages=stages, **options)
    for note in tiled.notes():
        stages.note(note)
    with stages.stage("patches_render", f"rendering {path}"):
        render_patches(tiled.tiling, path)
    tm = tiled.tiling.texture_mesh
    if len(tm.triangles) != len(tiled.texture_mesh.triangles):
        stages.note(
            f"the tiling changed the texture mesh ({len(tiled.texture_mesh.triangles)} -> "
            f"{len(tm.triangles)} triangles) to make its geodesic edges valid; "
            "the texture mesh written is the one the patches follow"
        )
    return tm


def write_texture_mesh(tm, path) -> None:
    """Write the texture mesh as a triangle mesh file, atomically, positions at full precision
    (``.ply``: binary doubles; ``.obj``: 17 significant digits)."""
    with atomic_path(path) as tmp:
        if Path(path).suffix.lower() == ".ply":
            tmp.write_bytes(ply_bytes(tm.positions, tm.triangles))
        else:
            import trimesh

            obj = trimesh.exchange.obj.export_obj(
                trimesh.Trimesh(tm.positions, tm.triangles, process=False),
                include_normals=False, include_texture=False, digits=17,
            )
            tmp.write_text(obj)


def texture_mesh_report(tm, timings: dict) -> dict:
    """The ``input``, ``texture_mesh``, ``timings_s`` and ``peak_rss_mb`` report blocks."""
    return {
        "input": tm.mesh.summary(),
        "texture_mesh": tm.summary(),
        "timings_s": {k: round(v, 4) for k, v in timings.items()},
        "peak_rss_mb": round(peak_rss_mb(), 1),
    }
