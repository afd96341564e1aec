"""The whole job: mesh in, textured mesh out (shared/DESIGN.md section 1, end to end).

    result = tritex.texture("bunny.obj", "cells", scale=0.03, seed=0)
    result.save("bunny.glb")
    result.render("bunny.png")
    result.report["seams"]
"""

from __future__ import annotations

import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import ParameterError, check_range
from .options import Options
from .progress import Stages, peak_rss_mb
from .tiles.options import TileOptions

DEFAULT_SCALE = 0.03
DEFAULT_TILES = "cells"
DEFAULT_CONDITIONS = 2
DEFAULT_TILE_SIZE = 256


@dataclass(frozen=True, eq=False)
class Result:
    """What :func:`texture` made.

    Attributes
    ----------
    mesh : Mesh
        The validated input.
    texture_mesh : TextureMesh
        The texture mesh the patches follow (after any repair by the tiling).
    tiling : Tiling
        The cut surface with per-patch tile-space UVs.
    tileset : TileSet
    assignment : Assignment
        Tile and rotation per patch.
    textured : TexturedMesh
        Renderable arrays: positions, normals, atlas UVs, patch ids, triangles, atlas.
    report : dict
        Every field of shared/DESIGN.md section 4, measured.
    notes : tuple of str
        Sentences the user should read: the texture mesh drawn again, or at a finer scale,
        because the first draw did not tile (:mod:`tritex.surface.tiling.draws`).
    """

    mesh: object
    texture_mesh: object
    tiling: object
    tileset: object
    assignment: object
    textured: object
    report: dict
    notes: tuple = ()

    def save(self, path) -> list[Path]:
        """Write the textured mesh: ``.glb`` (atlas embedded) or ``.obj`` (+ ``.mtl``, ``.png``).

        Returns the files written (each atomically).
        """
        from .export.gltf import write_glb
        from .export.obj import write_obj

        suffix = Path(path).suffix.lower()
        if suffix == ".glb":
            return [write_glb(self.textured, path, name=Path(self.mesh.name).stem or "tritex")]
        if suffix == ".obj":
            return write_obj(self.textured, path)
        raise ParameterError(
            f"parameter 'path' - value '{path}' has extension '{suffix}'; use .glb or .obj"
        )

    def render(self, path, *, size: int = 512, views=None) -> Path:
        """Write a PNG contact sheet: four views (front, back, left, top) unless ``views``
        names others (``tritex.render.contact_sheet.VIEWS``), and a close-up beside them at
        about one atlas texel per pixel."""
        from .render.contact_sheet import FOUR_VIEWS, render_contact_sheet

        return render_contact_sheet(self.textured, path, size=size, views=views or FOUR_VIEWS)


def resolve_tileset(tiles, *, conditions: int, tile_size: int, seed: int, materials=None,
                    options: TileOptions | None = None):
    """A :class:`~tritex.tiles.TileSet` from what the user named.

    Parameters
    ----------
    tiles : TileSet, str or os.PathLike
        A tile set, a tile-set folder, ``"worley"``, ``"perlin"`` or a preset name.
    conditions, tile_size, seed :
        For generated sets.
    materials : dict of str to str, optional
        ``{material: preset}`` or ``{material: photo}``: a generated set with these node
        materials, procedural or from one photo each (``tiles`` unused).
    options : TileOptions, optional
        The generators' knobs (defaults when not given).
    """
    from .tiles import TileSet, generate_tileset, load_tileset
    from .tiles.cache import cached_tileset

    if materials:
        if all(Path(str(v)).is_file() for v in materials.values()):
            from .tiles.exemplar_materials import tileset_from_images

            return tileset_from_images(dict(materials), conditions=conditions,
                                       tile_size=tile_size, seed=seed, options=options)
        made = {"materials": dict(materials)}
    else:
        check_tiles_name(tiles, materials)
        if isinstance(tiles, TileSet):
            return tiles
        if Path(str(tiles)).is_dir():
            return load_tileset(tiles)
        name = str(tiles)
        made = {"kind": name} if name in ("worley", "perlin") else {"preset": name}
    made.update(conditions=conditions, tile_size=tile_size, seed=seed)
    return cached_tileset(made, lambda: generate_tileset(**made, options=options), options)


def check_tiles_name(tiles, materials=None) -> None:
    """Refuse at once a ``tiles`` value that names no tile set (before any long work)."""
    from .tiles import PRESETS, TileSet

    if materials or isinstance(tiles, TileSet) or Path(str(tiles)).is_dir():
        return
    if str(tiles) not in ("worley", "perlin", *PRESETS):
        raise ParameterError(
            f"parameter 'tiles' - value '{tiles}' is not a tile-set folder, 'worley', 'perlin' "
            f"or a preset ({', '.join(sorted(PRESETS))})"
        )


def _timed(fn, *args, **kwargs):
    """``fn(*args, **kwargs)`` and the seconds it took."""
    t0 = time.perf_counter()
    return fn(*args, **kwargs), time.perf_counter() - t0


def texture(
    mesh,
    tiles=DEFAULT_TILES,
    *,
    scale=None,
    edge_length=None,
    patches=None,
    conditions: int = DEFAULT_CONDITIONS,
    tile_size: int = DEFAULT_TILE_SIZE,
    seed: int = 0,
    materials=None,
    material_map=None,
    options: Options | None = None,
    stages: Stages | None = None,
) -> Result:
    """Texture ``mesh`` with tiles laid on a texture mesh at the chosen scale.

    Parameters
    ----------
    mesh : Mesh, str or os.PathLike
        The input, or a mesh file to load.
    tiles : TileSet, str or os.PathLike
        A tile set, a tile-set folder, ``"worley"``, ``"perlin"`` or a preset (default
        ``"cells"``).
    scale, edge_length, patches :
        At most one size control (default ``scale=0.03``); see :func:`tritex.texture_mesh`.
    conditions : int
        Boundary-condition labels of generated tile sets (default 2: E and its complement).
    tile_size : int
        Edge length of generated tiles in atlas pixels.
    seed : int
        Seeds the texture mesh, the tiles and the assignment: the same inputs and seed give
        the same result.
    materials : dict of str to str, optional
        ``{material: preset}`` or ``{material: photo file}`` (paper section 2.3): a tile set
        with these node materials, ``conditions`` labels per material, transitions where a
        tile's corners differ.
    material_map : MaterialMap, str, os.PathLike or MaterialRule, optional
        Where each material goes (:class:`tritex.materials.MaterialMap`; a bare source such as
        ``"colors"``, a ``.npy`` file or a rule takes its default mode and up axis). Without
        it, materials are drawn uniformly.
    options : Options, optional
        Every stage's knobs, by stage (defaults when not given): for example
        ``Options(uv=UVOptions(method="geodesic"))`` maps each patch's interior by geodesic
        distances instead of the mean-value map.
    stages : Stages, optional
        Progress display and timings (a silent one by default).

    Returns
    -------
    Result
    """
    from .materials import MaterialMap

    stages = stages or Stages(quiet=True)
    material_map = MaterialMap.of(material_map)
    check_range("seed", seed, 0, 2**32 - 1, integer=True)
    check_range("conditions", conditions, 1, 12, integer=True)
    check_range("tile_size", tile_size, 16, 4096, integer=True)
    if scale is None and edge_length is None and patches is None:
        scale = DEFAULT_SCALE
    check_tiles_name(tiles, materials)
    sizes = {"scale": scale, "edge_length": edge_length, "patches": patches}
    options = options or Options()
    tile_args = {"conditions": conditions, "tile_size": tile_size, "seed": seed,
                 "materials": materials, "options": options.tiles}
    mesh, tiled, tileset = _tiled_with_tiles(mesh, sizes, (tiles, tile_args), options, stages)
    tiling = tiled.tiling
    with stages.stage("assign", "assigning tiles"):
        assignment, probabilities = _assigned(mesh, tiling, tileset, seed, material_map)
    with stages.stage("export", "atlas coordinates"):
        textured, seams = _textured(tiling, tileset, assignment)
    report = _report(mesh, tiled, assignment, seams, stages)
    if probabilities is not None:
        report["materials"] = _materials_report(tiling, tileset, assignment, probabilities,
                                                material_map.mode)
    return Result(mesh, tiling.texture_mesh, tiling, tileset, assignment, textured, report,
                  tuple(tiled.notes()))


def _tiled_with_tiles(mesh, sizes: dict, tiles, options: Options, stages: Stages):
    """The loaded mesh, its :class:`~tritex.surface.tiling.TiledSurface` and the tile set,
    made on the second core meanwhile (it does not depend on the mesh)."""
    from .mesh import Mesh, load_mesh
    from .surface.tiling.draws import tiled_surface

    name, tile_args = tiles
    with ThreadPoolExecutor(max_workers=1) as pool:
        pending = pool.submit(_timed, resolve_tileset, name, **tile_args)
        with stages.stage("load", "loading"):
            mesh = mesh if isinstance(mesh, Mesh) else load_mesh(mesh)
        tiled = tiled_surface(mesh, **sizes, seed=tile_args["seed"], options=options,
                              stages=stages)
        with stages.stage("tiles_wait", "tile set (made meanwhile)"):
            tileset, stages.timings["tiles"] = pending.result()
    return mesh, tiled, tileset


def _assigned(mesh, tiling, tileset, seed: int, material_map):
    """The tile assignment, and the (n, m) material probabilities per input vertex (None
    without a material map)."""
    from .materials import material_probabilities, texture_vertex_materials
    from .tiles import assign

    probabilities = None if material_map is None else material_probabilities(
        mesh, material_map.source, tileset.conditions.materials,
        key_colors=material_key_colors(tileset), up=material_map.up)
    vertex_materials = None if probabilities is None else texture_vertex_materials(
        tiling.texture_mesh, probabilities, material_map.mode)
    return assign(tiling.texture_mesh, tileset, seed=seed, materials=vertex_materials), \
        probabilities


def _materials_report(tiling, tileset, assignment, probabilities, mode: str) -> dict:
    """The report's ``materials`` block: names, mode and how well the assignment follows
    the map."""
    from .materials import material_agreement

    return {"names": list(tileset.conditions.materials), "mode": mode,
            **material_agreement(tiling, tileset, assignment, probabilities,
                                 3 * tiling.texture_mesh.edge_length)}


def _textured(tiling, tileset, assignment):
    """The renderable mesh with atlas UVs, and the seam figures of the assignment."""
    from .export.textured_mesh import textured_mesh
    from .metrics.seams import seam_figures

    fp = tiling.face_patch
    corner_uv = tileset.atlas_uv(
        np.repeat(assignment.tile[fp], 3), np.repeat(assignment.rotation[fp], 3),
        tiling.uv.reshape(-1, 2),
    ).reshape(-1, 3, 2)
    textured = textured_mesh(tiling.vertices, tiling.faces, fp, corner_uv, tileset.atlas)
    seams = seam_figures(tiling.faces, fp, corner_uv, tiling.uv, tileset.atlas,
                         tileset.tile_size_px)
    return textured, seams


def _report(mesh, tiled, assignment, seams, stages) -> dict:
    tiling = tiled.tiling
    fig = tiling.figures
    timings = dict(stages.timings)
    timings.pop("tiling", None)
    timings.pop("tiles_wait", None)
    timings.update({k: v for k, v in fig.timings_s.items()})
    timings["total"] = stages.total()
    n_patches = len(tiling.texture_mesh.triangles)
    with_faces = np.bincount(tiling.face_patch[tiling.face_patch >= 0], minlength=n_patches)
    return {
        "input": mesh.summary(),
        "texture_mesh": {**tiling.texture_mesh.summary(), "seed": tiled.seed, "failed_draws": [
            {"seed": a.seed, "edge_length": a.edge_length} for a in tiled.failed]},
        "output": {"vertices": int(len(tiling.vertices)), "faces": int(len(tiling.faces)),
                   "face_ratio": float(fig.face_ratio)},
        "coverage": {
            "faces_without_patch": int((tiling.face_patch < 0).sum()),
            "patches_without_tile": int(((assignment.tile < 0) | (with_faces == 0)).sum()),
            "crossing_chords": int(fig.crossing_chords),
            "crossing_chords_found": int(fig.crossing_chords_found),
            "repair_rounds": int(fig.repair_rounds),
            "relax_rounds": int(fig.relax_rounds),
            # Texture meshes drawn: the failed draws (texture_mesh.failed_draws) and the one kept.
            "draws": len(tiled.failed) + 1,
        },
        "seams": seams,
        "distortion": dict(fig.distortion),
        "timings_s": {k: round(float(v), 4) for k, v in timings.items()},
        "peak_rss_mb": round(peak_rss_mb(), 1),
    }


def material_key_colors(tileset) -> np.ndarray:
    """(m, 3) float64 mean RGB (0-255) of each material's tiles whose corners are all of it: the
    colour a user paints to ask for that material."""
    keys = []
    h, w = tileset.atlas.shape[:2]
    yy, xx = np.mgrid[0:h, 0:w]
    pixels = np.stack([xx.ravel() + 0.5, yy.ravel() + 0.5], axis=1)
    for m in range(len(tileset.conditions.materials)):
        pure = np.flatnonzero((tileset.corner_materials == m).all(axis=1))
        inside = np.zeros(len(pixels), bool)
        for t in pure:
            inside |= _in_triangle(pixels, tileset.corners_px[t])
        keys.append(tileset.atlas.reshape(-1, 3)[inside].mean(axis=0) if inside.any()
                    else np.full(3, 127.0))
    return np.asarray(keys)


def _in_triangle(p, c):
    """(n,) bool: points (n, 2) inside the triangle with corners c (3, 2)."""
    e = [c[(i + 1) % 3] - c[i] for i in range(3)]
    d = [e[i][0] * (p[:, 1] - c[i][1]) - e[i][1] * (p[:, 0] - c[i][0]) for i in range(3)]
    return ((d[0] >= 0) & (d[1] >= 0) & (d[2] >= 0)) | ((d[0] <= 0) & (d[1] <= 0) & (d[2] <= 0))
