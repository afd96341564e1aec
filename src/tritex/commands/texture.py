"""``tritex texture``: the whole job, mesh in, textured .glb (or OBJ) out."""

from __future__ import annotations

from pathlib import Path

from ..errors import ParameterError, TritexError
from ..io_atomic import write_json_atomic
from ..progress import Stages
from . import given
from .options import options_from


def run_texture(args) -> None:
    """Run the subcommand with parsed ``args`` (see ``tritex texture --help``).

    One mesh writes ``--output`` (a .glb or .obj). Several meshes, or a folder of them, write
    ``OUTDIR/<name>.glb`` each (``--render`` and ``--report`` then name folders too), in
    parallel over ``--jobs`` processes, or one task each on the Dask cluster ``--scheduler``
    names; a mesh that fails is reported and the others go on.
    """
    options_from(args)  # a bad --option is refused before any mesh is read
    meshes = expand_meshes(args.mesh)
    scheduler = getattr(args, "scheduler", None)
    if getattr(args, "gather", False) and not scheduler:
        raise ParameterError("parameter '--gather' - it needs --scheduler (the workers' files "
                             "come back to this machine)")
    if scheduler:
        from .cluster import run_cluster

        run_cluster(args, meshes)
        return
    if len(meshes) == 1 and not Path(args.mesh[0]).is_dir():
        out = Path(args.output)
        if out.suffix.lower() not in (".glb", ".obj"):
            raise ParameterError(
                f"parameter '--output' - value '{args.output}' must end in .glb (or .obj)"
            )
        texture_one(args, meshes[0], out, args.render, args.report, Stages(quiet=args.quiet))
        return
    run_batch(args, meshes)


def texture_one(args, mesh, out: Path, render, report, stages) -> dict:
    """Texture one mesh and write its outputs; returns its report."""
    from ..materials import MaterialMap
    from ..pipeline import texture
    from ..render.contact_sheet import RenderUnavailable

    placement = None if args.material_map is None else MaterialMap(
        args.material_map, **given(args, "mode", "up"))
    result = texture(
        mesh, materials=parse_materials(args.materials), material_map=placement,
        options=options_from(args), stages=stages,
        **given(args, "tiles", "scale", "edge_length", "patches", "conditions", "tile_size",
                "seed"),
    )
    for note in result.notes:
        stages.note(f"{mesh}: {note}")
    for r in result.texture_mesh.refinements:
        stages.note(f"{mesh}: component {r.component} was remeshed at edge length "
                    f"{r.edge_length:.4g}: {r.reason}")
    places = len(result.texture_mesh.refined_near)
    if places:
        stages.note(f"{mesh}: the texture mesh was made denser at {places} places on parts "
                    "thinner than the texture scale (claws, ears, thin limbs: the texture is "
                    "finer there)")
    with stages.stage("write", f"writing {out}"):
        result.save(out)
        if args.obj and out.suffix.lower() == ".glb":
            result.save(out.with_suffix(".obj"))
    if render:
        try:
            with stages.stage("render", f"rendering {render}"):
                result.render(render)
        except RenderUnavailable as exc:
            stages.note(str(exc))
    result.report["timings_s"]["export"] = round(
        result.report["timings_s"].get("export", 0.0) + stages.timings["write"], 4
    )
    if report:
        write_json_atomic(report, result.report)
    stages.done(", ".join(str(p) for p in (out, render, report) if p))
    return result.report


def expand_meshes(paths) -> list[Path]:
    """Mesh files named by ``paths``: files as given, folders by their mesh files (sorted)."""
    from ..mesh.load import FORMATS

    out = []
    for p in map(Path, paths):
        if p.is_dir():
            found = sorted(q for q in p.iterdir() if q.suffix.lower() in FORMATS)
            if not found:
                raise ParameterError(f"parameter 'mesh' - folder '{p}' holds no mesh file")
            out += found
        else:
            out.append(p)
    return out


def run_batch(args, meshes) -> None:
    """Texture ``meshes`` into the folder ``args.output`` over a process pool."""
    import concurrent.futures as cf
    import os
    import sys

    folder = batch_folder(args, meshes)
    jobs = max(1, min(args.jobs or os.cpu_count() or 1, len(meshes)))
    failed = 0
    with cf.ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(_batch_item, args, m, folder): m for m in meshes}
        for done, fut in enumerate(cf.as_completed(futures), 1):
            mesh = futures[fut]
            try:
                seconds = fut.result()
                line = f"[{done}/{len(meshes)}] {mesh.name}: {seconds:.1f} s"
            except TritexError as exc:
                failed += 1
                line = f"[{done}/{len(meshes)}] {mesh.name}: failed: {exc}"
            if not args.quiet or "failed" in line:
                sys.stderr.write(line + "\n")
    if failed:
        raise BatchFailed(f"{failed} of {len(meshes)} meshes failed (see above)")


def batch_folder(args, meshes) -> Path:
    """The folder ``--output`` names for a batch, made; refused if it is a file name or two
    meshes would write the same ``NAME.glb``."""
    folder = Path(args.output)
    if folder.suffix.lower() in (".glb", ".obj"):
        raise ParameterError(
            f"parameter '--output' - value '{args.output}' is a file name but {len(meshes)} "
            "meshes were given; name a folder"
        )
    stems = [m.stem for m in meshes]
    if len(set(stems)) != len(stems):
        raise ParameterError("parameter 'mesh' - two meshes share a name; outputs would clash")
    folder.mkdir(parents=True, exist_ok=True)
    return folder


class BatchFailed(TritexError):
    """Some meshes of a batch failed (each already reported)."""


def _batch_item(args, mesh: Path, folder: Path) -> float:
    stages = Stages(quiet=True)
    render = folder / f"{mesh.stem}.png" if args.render else None
    report = folder / f"{mesh.stem}.report.json" if args.report else None
    texture_one(args, mesh, folder / f"{mesh.stem}.glb", render, report, stages)
    return stages.total()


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
