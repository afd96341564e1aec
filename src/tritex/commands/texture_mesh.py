"""``tritex texture-mesh``: lay the texture mesh on a surface and write it with its report."""

from __future__ import annotations

from pathlib import Path

from ..errors import ParameterError
from ..export.ply import ply_bytes
from ..io_atomic import atomic_path, write_json_atomic
from ..mesh import load_mesh
from ..progress import Stages, peak_rss_mb
from ..surface import texture_mesh

MESH_OUTPUTS = (".ply", ".obj")
DEFAULT_SCALE = 0.03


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
    stages = Stages(quiet=args.quiet)
    with stages.stage("load", f"loading {args.mesh}"):
        mesh = load_mesh(args.mesh)
    with stages.stage("texture_mesh", "texture mesh"):
        tm = texture_mesh(mesh, seed=args.seed, **size)
    for r in tm.refinements:
        stages.note(
            f"component {r.component} was remeshed at edge length {r.edge_length:.4g} "
            f"instead of {tm.edge_length:.4g}: {r.reason}"
        )
    if args.patches_render:
        tm = _render_patches(mesh, tm, args.patches_render, stages)
    with stages.stage("export", f"writing {out}"):
        write_texture_mesh(tm, out)
    if args.report:
        timings = dict(stages.timings, total=stages.total())
        write_json_atomic(args.report, texture_mesh_report(tm, timings))
    stages.done(", ".join(str(p) for p in (out, args.patches_render, args.report) if p))


def _render_patches(mesh, tm, path, stages):
    """Tile the surface, write the patch picture to ``path``; returns the texture mesh the
    patches follow (the tiling may have repaired or refined it), which is then the one written."""
    from ..render.patches import render_patches
    from ..surface import tile_surface

    if Path(path).suffix.lower() != ".png":
        raise ParameterError(
            f"parameter '--patches-render' - value '{path}' is not a .png file; "
            "give a path ending in .png"
        )
    with stages.stage("tiling", "geodesics, cut, UV"):
        tiling = tile_surface(mesh, tm)
    with stages.stage("patches_render", f"rendering {path}"):
        render_patches(tiling, path)
    if len(tiling.texture_mesh.triangles) != len(tm.triangles):
        stages.note(
            f"the tiling changed the texture mesh ({len(tm.triangles)} -> "
            f"{len(tiling.texture_mesh.triangles)} triangles) to make its geodesic edges valid; "
            "the texture mesh written is the one the patches follow"
        )
    return tiling.texture_mesh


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
