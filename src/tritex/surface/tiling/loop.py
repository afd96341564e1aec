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
from .repair import repair_texture_mesh

UV_METHODS = ("harmonic", "geodesic")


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
        ``uv_method="harmonic"`` a side on the input's boundary may lie anywhere in the tile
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
        or with ``uv_method="harmonic"`` where the MIPS refinement glided it (``uv_mips``),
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


def tile_surface(mesh, texture_mesh: TextureMesh, *, uv_method: str = "harmonic") -> Tiling:
    """Cut ``mesh`` along the geodesic edges of ``texture_mesh`` and map each patch to the tile.

    Parameters
    ----------
    mesh : Mesh
        The input (the mesh ``texture_mesh`` lies on).
    texture_mesh : TextureMesh
        From :func:`tritex.texture_mesh`.
    uv_method : {"harmonic", "geodesic"}
        Interior of each patch: a mean-value map with the boundary fixed (sides of distorted
        patches reparameterised for conformality, see ``uv_sides``; on patches with a side on
        the input's boundary, that side free where a conformal map does better), then refined
        by MIPS with the shared sides gliding along their tile edges (``uv_mips``); or the
        paper's geodesic distances to the three sides as barycentric coordinates, with
        arc-length sides.

    Returns
    -------
    Tiling

    Raises
    ------
    ParameterError
        A bad ``uv_method``, or a texture mesh that does not lie on ``mesh``.
    TilingError
        Geodesic edges still invalid after repair, or 2% of the surface mapped with distortion
        over 10 (the message gives a finer scale to use;
        :func:`~tritex.surface.tiling.draws.tiled_surface` tries other draws and finer scales).
    """
    if uv_method not in UV_METHODS:
        raise ParameterError(
            f"parameter 'uv_method' - value '{uv_method}' is not one of {', '.join(UV_METHODS)}"
        )
    if texture_mesh.mesh is not mesh:
        raise ParameterError(
            "parameter 'texture_mesh' - it lies on another mesh; build it from this one with "
            "tritex.texture_mesh(mesh, ...)"
        )
    timings = {"geodesics": 0.0, "cut": 0.0, "repair": 0.0, "relax": 0.0, "tips": 0.0}
    tm, cut, counts = _repaired_cut(mesh, texture_mesh, timings)
    tm, cut, counts = _refined_at_tips(mesh, tm, cut, counts, uv_method, timings)
    tm, cut, relaxed = _relax(mesh, tm, cut, uv_method, timings)
    return _parameterize(mesh, tm, cut, uv_method, timings, *counts, relaxed)


def _repaired_cut(mesh, tm: TextureMesh, timings):
    """Cut ``mesh`` along ``tm``'s geodesics, repairing ``tm``
    (:mod:`~tritex.surface.tiling.repair`) until they tile the surface.

    Returns ``(tm, cut, (crossing pairs found, defective edges found, repair rounds))``.

    Raises
    ------
    TilingError
        Geodesic edges still invalid after ``REPAIR_MAX_ROUNDS`` rounds, or nothing left to do.
    """

    given = tm
    found_cross, found_edges, rounds = 0, 0, 0
    visited, before = frozenset(), None
    while True:
        cut = _cut(mesh, tm, timings, before)
        bad_edges = cut.bad_edges
        found_cross += len(cut.overlay.crossing_pairs)
        found_edges += len(bad_edges)
        if len(bad_edges) == 0:
            return tm, cut, (found_cross, found_edges, rounds)
        repaired = None
        if rounds < tol.REPAIR_MAX_ROUNDS:
            t0 = time.perf_counter()
            repaired, visited = repair_texture_mesh(tm, cut.paths, bad_edges, visited)
        if repaired is None:
            raise TilingError(
                f"{mesh.name}: {len(bad_edges)} geodesic texture edges still cross or touch "
                f"after {rounds} repair rounds; {_finer_scale_hint(given.edge_length)}"
            )
        rebuilt = len(repaired.refined_near) > len(tm.refined_near)
        before = None if rebuilt else _traced_before(cut, tm, repaired)
        tm = repaired
        timings["repair"] += time.perf_counter() - t0
        rounds += 1


def _refined_at_tips(mesh, tm: TextureMesh, cut, counts, uv_method, timings):
    """The valid cut of :func:`~tritex.surface.texture_mesh.remesh.refine_cut_off_tips` when ``tm``
    cuts
    tips off its surface and that lowers the conformal p95 (both before relaxation, which then
    runs once, on the one kept); otherwise the one given. ``(tm, cut, counts)``, counts summed
    over both.

    Where the rebuild does not tile, the next of ``TIP_ATTEMPTS`` is tried: crossings where L/3
    meets L next to a claw can go with the fine part reaching 2 L. A surface with holes also
    has them resampled again, a new draw each attempt (a rebuild can leave crossings at torn
    holes).
    """

    if _wrapped_area_fraction(tm, cut) < tol.TIP_WRAPPED_AREA:
        return tm, cut, counts
    for draw, (near, refine) in enumerate(tol.TIP_ATTEMPTS):
        if draw and not mesh.boundary_loops and (near, refine) == tol.TIP_ATTEMPTS[draw - 1]:
            continue  # a closed surface rebuilds the same way
        t0 = time.perf_counter()
        refined = refine_cut_off_tips(tm, near, refine, draw)
        timings["tips"] += time.perf_counter() - t0
        if refined is None:
            return tm, cut, counts
        try:
            new_tm, new_cut, new_counts = _repaired_cut(mesh, refined, timings)
        except TilingError:  # the finer claws did not tile: draw again, or keep what did
            continue
        if _conformal_p95(new_tm, new_cut, uv_method) >= _conformal_p95(tm, cut, uv_method):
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


def _wrapped_area_fraction(tm: TextureMesh, cut) -> float:
    """Fraction of the surface in patches of more than ``TIP_WRAPPED_RATIO`` times the area of
    the flat triangle with their geodesic sides (patches wrapping a tip)."""

    ov = cut.overlay
    mesh = PatchMesh(ov.vertices, ov.faces, cut.patches.face_patch)
    _, patch_area, flat_area = patch_shapes(mesh, cut.paths.length[tm.triangle_edges])
    wrapped = ~(patch_area <= tol.TIP_WRAPPED_RATIO * flat_area)
    return float(patch_area[wrapped].sum() / patch_area.sum())


def _relax(mesh, tm: TextureMesh, cut: _Cut, uv_method, timings):
    """Rounds of :func:`~tritex.surface.tiling.geodesic_relax.relaxed_texture_mesh` on a valid
    tiling whose
    geodesic shape p95 is above ``GEODESIC_RELAX_ABOVE_P95``, while they lower the conformal p95
    of its UV map by ``GEODESIC_RELAX_MIN_GAIN``: each round takes the first move of
    ``RELAX_MOVES`` that does.

    Returns ``(tm, cut, rounds)``: the relaxed texture mesh, its valid cut, rounds kept.
    """

    t0 = time.perf_counter()
    kept, score = 0, None
    if shape_distortion_p95(tm, cut.paths) > tol.GEODESIC_RELAX_ABOVE_P95:
        score = _conformal_p95(tm, cut, uv_method)
    for _ in range(tol.GEODESIC_RELAX_ROUNDS if score is not None else 0):
        for move in RELAX_MOVES:
            trial = _relax_round(mesh, tm, cut, move, timings)
            if trial is not None:
                new_score = _conformal_p95(*trial, uv_method)
                if new_score <= score - tol.GEODESIC_RELAX_MIN_GAIN:
                    break
        else:
            break
        (tm, cut), score, kept = trial, new_score, kept + 1
    timings["relax"] += time.perf_counter() - t0
    return tm, cut, kept


def _relax_round(mesh, tm: TextureMesh, cut: _Cut, move: str, timings):
    """``(tm, cut)`` after one round of ``move``, a moved vertex whose edges then cross or touch
    put back; None if there was nothing to move or that did not settle it."""

    trial = relaxed_texture_mesh(tm, cut.paths, move)
    if trial is None:
        return None
    trial_cut, last_tm, last_cut = None, tm, cut
    for _ in range(tol.GEODESIC_RELAX_SETTLE_TRIES):
        trial_cut = _cut(mesh, trial, timings, _traced_before(last_cut, last_tm, trial))
        bad = np.unique(trial.edges[trial_cut.bad_edges])
        back = bad[tm.moved_in(trial)[bad]]
        if len(trial_cut.bad_edges) == 0 or len(back) == 0:
            break
        last_tm, last_cut = trial, trial_cut
        trial = with_vertices_of(trial, tm, back)
    return None if len(trial_cut.bad_edges) else (trial, trial_cut)


def _conformal_p95(tm: TextureMesh, cut: _Cut, uv_method) -> float:
    """Area-weighted conformal p95 of the tiling's UV map."""

    mesh, _, uv, _ = _uv_map(tm, cut, uv_method)
    d = face_distortion(mesh.vertices, mesh.faces, uv, tm.edge_length)
    return weighted_percentile(d.conformal, d.area, 95)


def _traced_before(cut: _Cut, tm: TextureMesh, repaired: TextureMesh):
    """What the next round can take over from ``cut``: the paths of the edges of ``tm`` whose
    ends ``repaired`` leaves in place (repairs append new vertices after the old ones)."""

    return TracedBefore(
        paths=cut.paths, edges=tm.edges, vertex_of_texture=cut.insertion.vertex_of_texture,
        n_texture_nodes=len(cut.insertion.nodes.kind), moved=tm.moved_in(repaired),
    )


def _cut(mesh, tm: TextureMesh, timings, before=None) -> _Cut:

    t0 = time.perf_counter()
    insertion = insert_points(mesh, tm.faces, tm.bary)
    left = left_triangles(tm.triangles, tm.triangle_edges, tm.edges)
    boundary = (left < 0).any(axis=1)
    paths = geodesic_paths(mesh, insertion, tm.edges, boundary, left[:, 0] >= 0, before)
    overlay = cut_along_paths(mesh, paths, insertion.vertex_of_texture)
    t1 = time.perf_counter()
    patches = label_patches(overlay, tm.triangles, tm.triangle_edges, tm.edges)
    timings["geodesics"] += t1 - t0
    timings["cut"] += time.perf_counter() - t1
    bad = np.union1d(overlay.bad_edges, tm.triangle_edges[patches.bad_triangles].ravel())
    return _Cut(insertion, paths, overlay, patches, bad)


def _open_flat_faces(ov, face_patch, sides, tm):
    """The cut mesh with every face whose corners all lie on one patch side split open
    (:mod:`~tritex.surface.cut.flat_faces`); ``(PatchMesh, face_source)``."""
    mesh, face_source = PatchMesh(ov.vertices, ov.faces, face_patch), ov.face_source
    for _ in range(tol.FLAT_FACE_PASSES):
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


def _uv_map(tm, cut, uv_method):
    """The cut mesh (flat faces split open) and its tile-space UVs: ``(PatchMesh, face_source,
    uv, sides)``, made once per cut and method."""
    if uv_method not in cut.uv_maps:
        cut.uv_maps[uv_method] = _new_uv_map(tm, cut, uv_method)
    return cut.uv_maps[uv_method]


def _new_uv_map(tm, cut, uv_method):

    ov = cut.overlay
    sides = side_parameters(ov.vertices, cut.paths.ptr, cut.paths.node)
    mesh, face_source = _open_flat_faces(ov, cut.patches.face_patch, sides, tm)
    nv = len(mesh.vertices)
    is_boundary = np.zeros(nv, bool)
    is_boundary[sides.node] = True
    if uv_method == "harmonic":
        sides = conformal_side_parameters(mesh, sides, tm.triangles, tm.triangle_edges, tm.edges,
                                          cut.paths.length)
        boundary = boundary_uv(sides, tm.triangles, tm.triangle_edges, tm.edges, nv)
        uv = harmonic_uv(mesh, is_boundary, boundary)
        free = cut.paths.on_boundary[tm.triangle_edges]
        uv = free_side_uv(mesh, uv, free, sides, tm.triangle_edges, boundary)
    else:
        boundary = boundary_uv(sides, tm.triangles, tm.triangle_edges, tm.edges, nv)
        uv = geodesic_uv(mesh, is_boundary, boundary, sides, tm)
    return mesh, face_source, uv, sides


FINER_SCALE = "use a finer texture scale"


def _finer_scale_hint(length: float) -> str:
    """The fix a :class:`TilingError` message ends with, for a texture mesh at ``length``."""
    return f"{FINER_SCALE} (edge length below {tol.TILING_FINER_HINT * length:.4g})"


def _refuse_smeared(mesh, tm: TextureMesh, dist) -> None:
    """Raise TilingError when ``BROKEN_AREA`` of the surface or more maps with conformal
    distortion over ``BROKEN_DISTORTION`` (``dist``: its FaceDistortion): texture triangles laid
    over a part thinner than the scale, whose patches smear their tiles (healthy tilings stay
    far below the bar: docs/decisions.md, draws)."""
    smeared = dist.area[~(dist.conformal <= tol.BROKEN_DISTORTION)].sum() / dist.area.sum()
    if smeared >= tol.BROKEN_AREA:
        raise TilingError(
            f"{mesh.name}: {100 * smeared:.1f}% of the surface maps onto its tiles with "
            f"distortion above {tol.BROKEN_DISTORTION:g}, its texture triangles wider than the "
            f"parts under them; {_finer_scale_hint(tm.edge_length)}"
        )


def _parameterize(mesh, tm, cut, uv_method, timings, found_cross, found_edges, rounds,
                  relaxed):

    t0 = time.perf_counter()
    mesh_uv, face_source, uv, sides = _uv_map(tm, cut, uv_method)
    vertices, faces, face_patch = mesh_uv.vertices, mesh_uv.faces, mesh_uv.face_patch
    if uv_method == "harmonic":
        # Refined once, on the tiling kept: the repair, tip and relaxation rounds compare the
        # maps before it, and refining each round's map costs much more (docs/decisions.md, MIPS).

        free = cut.paths.on_boundary[tm.triangle_edges]
        uv, sides = mips_uv(mesh_uv, uv, sides, free, tm.triangles, tm.triangle_edges, tm.edges)
    timings["parameterize"] = time.perf_counter() - t0
    dist = face_distortion(vertices, faces, uv, tm.edge_length)
    _refuse_smeared(mesh, tm, dist)
    ov = cut.overlay
    figures = TilingFigures(
        face_ratio=len(faces) / len(mesh.faces),
        crossing_chords_found=found_cross,
        crossing_chords=len(ov.crossing_pairs),
        defective_edges_found=found_edges,
        repair_rounds=rounds,
        relax_rounds=relaxed,
        uv_method=uv_method,
        distortion=distortion_summary(dist),
        timings_s={k: round(v, 4) for k, v in timings.items()},
    )
    return Tiling(
        vertices=vertices, faces=faces, face_patch=face_patch, uv=uv,
        face_source=face_source, texture_mesh=tm,
        corner_vertex=cut.insertion.vertex_of_texture, sides=sides, figures=figures,
    )
