"""Tile a surface with the patches of its texture mesh: geodesic edges, the cut, patch labels
and per-patch UV (paper section 3; shared/DESIGN.md section 1, steps 3-5).

The stages live in their own modules (``cut.insert_points``, ``cut.geodesics``, ``cut.overlay``,
``cut.patches``, ``uv.boundary``, ``uv.harmonic``, ``uv.geodesic``); this one runs them, repairs the
texture mesh where its geodesic edges cannot tile the surface (``repair``), and returns the
result the assignment stage reads.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ... import tolerances as tol
from ...errors import ParameterError, TilingError
from ...mesh.topology import index_of
from ...metrics.distortion import distortion_summary, face_distortion, weighted_percentile
from ..cut.flat_faces import split_flat_faces
from ..cut.geodesics import TracedBefore, geodesic_paths
from ..cut.insert_points import insert_points
from ..cut.overlay import cut_along_paths
from ..cut.patch_mesh import PatchMesh
from ..cut.patch_shapes import patch_shapes
from ..cut.patches import label_patches, left_triangles
from ..texture_mesh import refine_cut_off_tips
from ..texture_mesh.triangulation import TextureMesh
from ..uv.boundary import boundary_uv, side_parameters
from ..uv.free_side import free_side_uv
from ..uv.geodesic import geodesic_uv
from ..uv.harmonic import harmonic_uv
from ..uv.mips import mips_uv
from ..uv.sides import conformal_side_parameters
from .geodesic_relax import (
    RELAX_MOVES,
    relaxed_texture_mesh,
    shape_distortion_p95,
    with_vertices_of,
)
from .options import SurfaceOptions
from .repair import repair_texture_mesh


@dataclass(frozen=True)
class TilingFigures:
    """What tiling measured (the report's ``output``, ``coverage`` and ``distortion`` blocks).

    Attributes
    ----------
    face_ratio : float
        Output faces / input faces.
    crossing_chords_found : int
        Pairs of geodesic edges found crossing inside a face, over all repair rounds.
    crossing_chords : int
        Crossing pairs left (0 on success; otherwise tiling fails).
    defective_edges_found : int
        Texture edges found in any defect (crossing, shared points, through a texture vertex,
        a patch that is not a disk bounded by its three sides), over all rounds.
    repair_rounds : int
        Rounds of texture-mesh repair needed (0: the texture mesh tiled as given).
    relax_rounds : int
        Rounds of geodesic relaxation kept (:mod:`~tritex.surface.tiling.geodesic_relax`).
    uv_method : str
        ``"harmonic"`` or ``"geodesic"``.
    distortion : dict
        The report's ``distortion`` block (shared/DESIGN.md sections 4, 5).
    timings_s : dict
        Seconds per stage: ``geodesics`` (insertion + paths), ``cut`` (overlay + labels),
        ``parameterize``, ``repair``, ``relax`` (its rounds, their geodesics and cuts too),
        ``tips`` (finding cut-off tips and remeshing there; the tiling of that is in the others).
    """

    face_ratio: float
    crossing_chords_found: int
    crossing_chords: int
    defective_edges_found: int
    repair_rounds: int
    relax_rounds: int
    uv_method: str
    distortion: dict = field(default_factory=dict)
    timings_s: dict = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class Tiling:
    """The input cut into one patch per texture triangle, each mapped into tile space.

    Attributes
    ----------
    vertices : (n, 3) float64
        Output vertices, all on the input surface (input vertices first, unchanged).
    faces : (f, 3) int64
        Output faces, counter-clockwise like the input.
    face_patch : (f,) int64
        Patch of each face: the index of its texture triangle in :attr:`texture_mesh`.
    uv : (f, 3, 2) float64
        Per-corner tile-space UV (shared/DESIGN.md section 2): patch corner ``j`` (texture
        triangle corner ``j``) at tile corner ``j``; the assignment applies rotations later.
        Shared sides lie on their tile edges at the parameters of :attr:`sides`; with
        ``uv.method="harmonic"`` a side on the input's boundary may lie anywhere in the tile
        (``uv_free_side``).
    face_source : (f,) int64
        Input face each output face lies in.
    texture_mesh : TextureMesh
        The texture mesh the patches follow: the one given, or its repair.
    corner_vertex : (k,) int64
        Output vertex of each texture vertex (the patch corners).
    sides : SideParameters
        Each texture edge's path (output vertices, from ``edges[i, 0]`` to ``edges[i, 1]``) with
        its tile-edge parameter ``s``, computed once: the patch that runs side ``i`` forwards
        puts a path vertex at ``s`` and the other at ``1 - s``. ``s`` is normalised arc length,
        or with ``uv.method="harmonic"`` where the MIPS refinement glided it (``uv_mips``),
        starting near distorted patches from the mean of what the two patches' sliding
        conformal maps put there (``uv_sides``).
    figures : TilingFigures
    """

    vertices: np.ndarray
    faces: np.ndarray
    face_patch: np.ndarray
    uv: np.ndarray
    face_source: np.ndarray
    texture_mesh: TextureMesh
    corner_vertex: np.ndarray
    sides: object
    figures: TilingFigures


def tile_surface(mesh, texture_mesh: TextureMesh, *,
                 options: SurfaceOptions | None = None) -> Tiling:
    """Cut ``mesh`` along the geodesic edges of ``texture_mesh`` and map each patch to the tile.

    Parameters
    ----------
    mesh : Mesh
        The input (the mesh ``texture_mesh`` lies on).
    texture_mesh : TextureMesh
        From :func:`tritex.texture_mesh`.
    options : SurfaceOptions, optional
        Every surface stage's knobs (defaults when not given). ``options.uv.method`` is the
        interior of each patch: ``"harmonic"``, a mean-value map with the boundary fixed (sides
        of distorted patches reparameterised for conformality, see ``uv_sides``; on patches
        with a side on the input's boundary, that side free where a conformal map does
        better), then refined by MIPS with the shared sides gliding along their tile edges
        (``uv_mips``); or ``"geodesic"``, the
        paper's geodesic distances to the three sides as barycentric coordinates, with
        arc-length sides.

    Returns
    -------
    Tiling

    Raises
    ------
    ParameterError
        A texture mesh that does not lie on ``mesh``.
    TilingError
        Geodesic edges still invalid after repair, or 2% of the surface mapped with distortion
        over 10 (the message gives a finer scale to use;
        :func:`~tritex.surface.tiling.draws.tiled_surface` tries other draws and finer scales).
    """
    if texture_mesh.mesh is not mesh:
        raise ParameterError(
            "parameter 'texture_mesh' - it lies on another mesh; build it from this one with "
            "tritex.texture_mesh(mesh, ...)"
        )
    timings = {"geodesics": 0.0, "cut": 0.0, "repair": 0.0, "relax": 0.0, "tips": 0.0}
    run = _Run(mesh, options or SurfaceOptions(), timings)
    tm, cut, counts = _repaired_cut(run, texture_mesh)
    tm, cut, counts = _refined_at_tips(run, tm, cut, counts)
    tm, cut, relaxed = _relax(run, tm, cut)
    return _parameterize(run, tm, cut, (*counts, relaxed))


@dataclass(frozen=True, eq=False)
class _Run:
    """What every step of one tiling shares: the input, the options, the stage timings."""

    mesh: object
    options: SurfaceOptions
    timings: dict


def _repaired_cut(run: _Run, tm: TextureMesh):
    """Cut ``mesh`` along ``tm``'s geodesics, repairing ``tm``
    (:mod:`~tritex.surface.tiling.repair`) until they tile the surface.

    Returns ``(tm, cut, (crossing pairs found, defective edges found, repair rounds))``.

    Raises
    ------
    TilingError
        Geodesic edges still invalid after ``RepairOptions.max_rounds`` rounds, or nothing left
        to do.
    """

    mesh = run.mesh
    given = tm
    found_cross, found_edges, rounds = 0, 0, 0
    visited, before = frozenset(), None
    while True:
        cut = _cut(run, tm, before)
        bad_edges = cut.bad_edges
        found_cross += len(cut.overlay.crossing_pairs)
        found_edges += len(bad_edges)
        if len(bad_edges) == 0:
            return tm, cut, (found_cross, found_edges, rounds)
        repaired = None
        if rounds < run.options.tiling.repair.max_rounds:
            t0 = time.perf_counter()
            repaired, visited = repair_texture_mesh(tm, cut.paths, bad_edges, visited,
                                                    run.options)
        if repaired is None:
            raise TilingError(
                f"{mesh.name}: {len(bad_edges)} geodesic texture edges still cross or touch "
                f"after {rounds} repair rounds; "
                f"{_finer_scale_hint(given.edge_length, run.options)}"
            )
        rebuilt = len(repaired.refined_near) > len(tm.refined_near)
        before = None if rebuilt else _traced_before(cut, tm, repaired)
        tm = repaired
        run.timings["repair"] += time.perf_counter() - t0
        rounds += 1


def _refined_at_tips(run: _Run, tm: TextureMesh, cut, counts):
    """The valid cut of :func:`~tritex.surface.texture_mesh.remesh.refine_cut_off_tips` when ``tm``
    cuts
    tips off its surface and that lowers the conformal p95 (both before relaxation, which then
    runs once, on the one kept); otherwise the one given. ``(tm, cut, counts)``, counts summed
    over both.

    Where the rebuild does not tile, the next of ``ThinPartOptions.tip_attempts`` is tried:
    crossings where L/3 meets L next to a claw can go with the fine part reaching 2 L. A
    surface with holes also has them resampled again, a new draw each attempt (a rebuild can
    leave crossings at torn holes).
    """

    options = run.options
    if _wrapped_area_fraction(tm, cut, options.tiling) < options.tiling.tip_wrapped_area:
        return tm, cut, counts
    attempts = options.texture_mesh.thin.tip_attempts
    for draw, (near, refine) in enumerate(attempts):
        if draw and not run.mesh.boundary_loops and (near, refine) == attempts[draw - 1]:
            continue  # a closed surface rebuilds the same way
        t0 = time.perf_counter()
        refined = refine_cut_off_tips(tm, near, refine, draw, options.texture_mesh)
        run.timings["tips"] += time.perf_counter() - t0
        if refined is None:
            return tm, cut, counts
        try:
            new_tm, new_cut, new_counts = _repaired_cut(run, refined)
        except TilingError:  # the finer claws did not tile: draw again, or keep what did
            continue
        if _conformal_p95(new_tm, new_cut, options) >= _conformal_p95(tm, cut, options):
            return tm, cut, counts
        return new_tm, new_cut, tuple(a + b for a, b in zip(counts, new_counts, strict=True))
    return tm, cut, counts


@dataclass(frozen=True, eq=False)
class _Cut:
    """One texture mesh's geodesics, cut and patches; ``uv_maps`` keeps its UV map per method
    once made (scoring a relaxation round makes the map the tiling then returns)."""

    insertion: object
    paths: object
    overlay: object
    patches: object
    bad_edges: np.ndarray
    uv_maps: dict = field(default_factory=dict)


def _wrapped_area_fraction(tm: TextureMesh, cut, options) -> float:
    """Fraction of the surface in patches of more than ``options.tip_wrapped_ratio`` (a
    :class:`TilingOptions`) times the area of
    the flat triangle with their geodesic sides (patches wrapping a tip)."""

    ov = cut.overlay
    mesh = PatchMesh(ov.vertices, ov.faces, cut.patches.face_patch)
    _, patch_area, flat_area = patch_shapes(mesh, cut.paths.length[tm.triangle_edges])
    wrapped = ~(patch_area <= options.tip_wrapped_ratio * flat_area)
    return float(patch_area[wrapped].sum() / patch_area.sum())


def _relax(run: _Run, tm: TextureMesh, cut: _Cut):
    """Rounds of :func:`~tritex.surface.tiling.geodesic_relax.relaxed_texture_mesh` on a valid
    tiling whose
    geodesic shape p95 is above ``GeodesicRelaxOptions.above_p95``, while they lower the
    conformal p95 of its UV map by ``min_gain``: each round takes the first move of
    ``RELAX_MOVES`` that does.

    Returns ``(tm, cut, rounds)``: the relaxed texture mesh, its valid cut, rounds kept.
    """

    t0 = time.perf_counter()
    o = run.options.tiling.relax
    kept, score = 0, None
    if shape_distortion_p95(tm, cut.paths) > o.above_p95:
        score = _conformal_p95(tm, cut, run.options)
    for _ in range(o.rounds if score is not None else 0):
        for move in RELAX_MOVES:
            trial = _relax_round(run, tm, cut, move)
            if trial is not None:
                new_score = _conformal_p95(*trial, run.options)
                if new_score <= score - o.min_gain:
                    break
        else:
            break
        (tm, cut), score, kept = trial, new_score, kept + 1
    run.timings["relax"] += time.perf_counter() - t0
    return tm, cut, kept


def _relax_round(run: _Run, tm: TextureMesh, cut: _Cut, move: str):
    """``(tm, cut)`` after one round of ``move``, a moved vertex whose edges then cross or touch
    put back; None if there was nothing to move or that did not settle it."""

    trial = relaxed_texture_mesh(tm, cut.paths, move, run.options)
    if trial is None:
        return None
    trial_cut, last_tm, last_cut = None, tm, cut
    for _ in range(run.options.tiling.relax.settle_tries):
        trial_cut = _cut(run, trial, _traced_before(last_cut, last_tm, trial))
        bad = np.unique(trial.edges[trial_cut.bad_edges])
        back = bad[tm.moved_in(trial)[bad]]
        if len(trial_cut.bad_edges) == 0 or len(back) == 0:
            break
        last_tm, last_cut = trial, trial_cut
        trial = with_vertices_of(trial, tm, back)
    return None if len(trial_cut.bad_edges) else (trial, trial_cut)


def _conformal_p95(tm: TextureMesh, cut: _Cut, options: SurfaceOptions) -> float:
    """Area-weighted conformal p95 of the tiling's UV map."""

    mesh, _, uv, _ = _uv_map(tm, cut, options)
    d = face_distortion(mesh.vertices, mesh.faces, uv, tm.edge_length)
    return weighted_percentile(d.conformal, d.area, 95)


def _traced_before(cut: _Cut, tm: TextureMesh, repaired: TextureMesh):
    """What the next round can take over from ``cut``: the paths of the edges of ``tm`` whose
    ends ``repaired`` leaves in place (repairs append new vertices after the old ones)."""

    return TracedBefore(
        paths=cut.paths, edges=tm.edges, vertex_of_texture=cut.insertion.vertex_of_texture,
        n_texture_nodes=len(cut.insertion.nodes.kind), moved=tm.moved_in(repaired),
    )


def _cut(run: _Run, tm: TextureMesh, before=None) -> _Cut:

    mesh, timings = run.mesh, run.timings
    t0 = time.perf_counter()
    insertion = insert_points(mesh, tm.host_face, tm.bary)
    left = left_triangles(tm.triangles, tm.triangle_edges, tm.edges)
    boundary = (left < 0).any(axis=1)
    paths = geodesic_paths(mesh, insertion, tm.edges, boundary, left[:, 0] >= 0, before,
                           run.options.cut.geodesics)
    overlay = cut_along_paths(mesh, paths, insertion.vertex_of_texture)
    t1 = time.perf_counter()
    patches = label_patches(overlay, tm.triangles, tm.triangle_edges, tm.edges)
    timings["geodesics"] += t1 - t0
    timings["cut"] += time.perf_counter() - t1
    bad = np.union1d(overlay.bad_edges, tm.triangle_edges[patches.bad_triangles].ravel())
    return _Cut(insertion, paths, overlay, patches, bad)


def _open_flat_faces(ov, face_patch, sides, tm, passes: int):
    """The cut mesh with every face whose corners all lie on one patch side split open
    (:mod:`~tritex.surface.cut.flat_faces`), in up to ``passes`` passes; ``(PatchMesh,
    face_source)``."""
    mesh, face_source = PatchMesh(ov.vertices, ov.faces, face_patch), ov.face_source
    for _ in range(passes):
        faces, face_patch = mesh.faces, mesh.face_patch
        nv = len(mesh.vertices)
        boundary = boundary_uv(sides, tm.triangles, tm.triangle_edges, tm.edges, nv)
        bkey = boundary.key
        on_side = np.zeros(nv, bool)
        on_side[bkey % nv] = True
        # Faces with every corner on a patch side (of any patch, first: a cheap test).
        maybe = np.flatnonzero(on_side[faces].all(axis=1))
        pos = index_of(bkey, face_patch[maybe, None] * nv + faces[maybe], presorted=True)
        fixed = (pos >= 0).all(axis=1)
        all_fixed, q = maybe[fixed], boundary.uv[pos[fixed]]
        a, b = q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]
        area = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        flat = np.zeros(len(faces), bool)
        # Collinear on one side, or nearly: rounding leaves some at +1e-18, which float32 UVs
        # in a .glb turn into zero or mirrored faces.
        flat[all_fixed[area <= tol.FLAT_FACE_UV_AREA]] = True
        if not flat.any():
            break
        cut = np.sort(ov.cut, axis=1)
        nxt = faces[:, [1, 2, 0]]
        is_cut = np.isin(np.minimum(faces, nxt) * nv + np.maximum(faces, nxt),
                         cut[:, 0] * nv + cut[:, 1])
        mesh, face_source = split_flat_faces(mesh, face_source, is_cut, flat)
    return mesh, face_source


def _uv_map(tm, cut, options: SurfaceOptions):
    """The cut mesh (flat faces split open) and its tile-space UVs: ``(PatchMesh, face_source,
    uv, sides)``, made once per cut and UV options."""
    if options.uv not in cut.uv_maps:
        cut.uv_maps[options.uv] = _new_uv_map(tm, cut, options)
    return cut.uv_maps[options.uv]


def _new_uv_map(tm, cut, options: SurfaceOptions):

    ov, uv_options = cut.overlay, options.uv
    sides = side_parameters(ov.vertices, cut.paths.ptr, cut.paths.node)
    mesh, face_source = _open_flat_faces(ov, cut.patches.face_patch, sides, tm,
                                         options.cut.flat_face_passes)
    nv = len(mesh.vertices)
    is_boundary = np.zeros(nv, bool)
    is_boundary[sides.node] = True
    if uv_options.method == "harmonic":
        sides = conformal_side_parameters(mesh, sides, tm.triangles, tm.triangle_edges, tm.edges,
                                          cut.paths.length, uv_options)
        boundary = boundary_uv(sides, tm.triangles, tm.triangle_edges, tm.edges, nv)
        uv = harmonic_uv(mesh, is_boundary, boundary, uv_options)
        free = cut.paths.on_boundary[tm.triangle_edges]
        uv = free_side_uv(mesh, uv, free, sides, tm.triangle_edges, boundary, uv_options)
    else:
        boundary = boundary_uv(sides, tm.triangles, tm.triangle_edges, tm.edges, nv)
        uv = geodesic_uv(mesh, is_boundary, boundary, sides, tm)
    return mesh, face_source, uv, sides


FINER_SCALE = "use a finer texture scale"


def _finer_scale_hint(length: float, options: SurfaceOptions) -> str:
    """The fix a :class:`TilingError` message ends with, for a texture mesh at ``length``."""
    return f"{FINER_SCALE} (edge length below {options.tiling.finer_hint * length:.4g})"


def _refuse_smeared(run: _Run, tm: TextureMesh, dist) -> None:
    """Raise TilingError when ``TilingOptions.broken_area`` of the surface or more maps with
    conformal distortion over ``broken_distortion`` (``dist``: its FaceDistortion): texture
    triangles laid over a part thinner than the scale, whose patches smear their tiles (healthy
    tilings stay far below the bar: docs/decisions.md, draws)."""
    o = run.options.tiling
    smeared = dist.area[~(dist.conformal <= o.broken_distortion)].sum() / dist.area.sum()
    if smeared >= o.broken_area:
        raise TilingError(
            f"{run.mesh.name}: {100 * smeared:.1f}% of the surface maps onto its tiles with "
            f"distortion above {o.broken_distortion:g}, its texture triangles wider than the "
            f"parts under them; {_finer_scale_hint(tm.edge_length, run.options)}"
        )


def _parameterize(run: _Run, tm, cut, counts):

    mesh, timings, uv_options = run.mesh, run.timings, run.options.uv
    found_cross, found_edges, rounds, relaxed = counts
    t0 = time.perf_counter()
    mesh_uv, face_source, uv, sides = _uv_map(tm, cut, run.options)
    vertices, faces, face_patch = mesh_uv.vertices, mesh_uv.faces, mesh_uv.face_patch
    if uv_options.method == "harmonic":
        # Refined once, on the tiling kept: the repair, tip and relaxation rounds compare the
        # maps before it, and refining each round's map costs much more (docs/decisions.md, MIPS).

        free = cut.paths.on_boundary[tm.triangle_edges]
        uv, sides = mips_uv(mesh_uv, uv, sides, free, tm.triangles, tm.triangle_edges, tm.edges,
                            uv_options.mips)
    timings["parameterize"] = time.perf_counter() - t0
    dist = face_distortion(vertices, faces, uv, tm.edge_length)
    _refuse_smeared(run, tm, dist)
    ov = cut.overlay
    figures = TilingFigures(
        face_ratio=len(faces) / len(mesh.faces),
        crossing_chords_found=found_cross,
        crossing_chords=len(ov.crossing_pairs),
        defective_edges_found=found_edges,
        repair_rounds=rounds,
        relax_rounds=relaxed,
        uv_method=uv_options.method,
        distortion=distortion_summary(dist),
        timings_s={k: round(v, 4) for k, v in timings.items()},
    )
    return Tiling(
        vertices=vertices, faces=faces, face_patch=face_patch, uv=uv,
        face_source=face_source, texture_mesh=tm,
        corner_vertex=cut.insertion.vertex_of_texture, sides=sides, figures=figures,
    )
