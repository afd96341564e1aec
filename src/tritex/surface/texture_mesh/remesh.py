"""Build the texture mesh by isotropic remeshing, with boundary loops resampled at the scale.

Method, and why (what was tried and measured: docs/decisions.md, texture mesh):

- Isotropic remeshing (Botsch & Kobbelt 2004, gpytoolbox's C++ ``remesh_botsch``) keeps the
  topology by construction (collapses obey the link condition), where Turk's re-tiling (the
  paper) or a geodesic Voronoi dual would need a robust restricted-Voronoi dual for it.
- ``remesh_botsch`` keeps boundary vertices and edges exactly as they are (passing the loops as
  feature edges does not resample them either). So after the main pass each loop is resampled
  here: long boundary edges are split, the loop's vertices nearest to ``n = round(perimeter/L)``
  evenly spaced arc-length targets are kept and moved onto those targets (exactly on the input
  boundary polyline), the others are collapsed into their nearest kept neighbour, and a second,
  cheap remeshing pass on the now coarse mesh re-settles the interior next to the loops.
- Every vertex is finally projected exactly onto the input (libigl closest points) and stored
  as a surface point; triangles facing against the surface under them are relaxed away.
- Then the triangles are made closer to equilateral, since each patch is mapped onto the
  equilateral tile: valence flips (6 edges inside, one triangle per 60 degrees of corner on
  the boundary), Newton steps on each interior vertex's star minimising the conformal (MIPS)
  energy of its triangles' maps onto the equilateral triangle (conformal_relax.py), and
  boundary vertices slid along the input boundary to the best of a few positions
  (boundary_slide.py).
  Should regularising fold a star wrapped round a limb thinner than L, the mesh from before it
  is kept. A triangle left sideways across such a limb is then collapsed or split away
  (:mod:`~tritex.surface.texture_mesh.sideways`).
- Where a hole's arcs bulge, points are added only while boundary edges stay over L/2.
- Where a component's edge CV is still over 0.15 (a strip about L/2 wide), its vertex
  positions are settled against the CV and, on small components, edges are flipped, split and
  collapsed while that lowers it (:mod:`~tritex.surface.texture_mesh.edge_spread`). A remesh
  made denser on purpose (a refinement) is left alone.
- A component whose texture mesh is invalid at the requested length (the scale is too coarse
  for a thin limb or a handle, so its topology breaks or triangles fold flat against the
  surface) is remeshed alone at a finer length, and the report says which components were
  refined and to what length; so is one where more than 1% of the triangles are "sideways"
  (laid across a limb or handle thinner than L, their normal at right angles to the surface
  under their corners: a torus whose tube is about L round). Poor angles, and a few sideways
  triangles at the tips of thin limbs, are quality figures, reported, not reasons to refine.
- Sideways triangles are not split here (halved triangles still straddle a finger thinner than
  L/2), and thin parts are not detected here (the shape diameter flags CAD plates as much as
  fingers): where the tiling finds geodesics crossing on a thin part, its repair remeshes the
  component denser on the thin parts near them (:func:`refine_thin_parts_near`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..._numba import njit
from ...errors import MeshError
from ...mesh import Mesh
from ...mesh.closest import closest_surface_points
from ...mesh.mesh import vertex_normals
from ...mesh.surface_point import surface_positions
from ...mesh.topology import (
    boundary_loops,
    edge_topology,
    face_components,
    split_nonmanifold_vertices,
)
from ...metrics.texture_mesh_quality import facing, triangle_angles_deg
from .boundary_samples import boundary_sample_parameters, extended_loop
from .boundary_slide import BoundaryPath, slide_boundary
from .conformal_relax import relax_conformal
from .density import collapsed_crowded_vertices, rebalanced_density
from .draft import Draft
from .edge_spread import evened_edge_lengths
from .improve import improve_texture_mesh
from .options import BoundaryOptions, RemeshOptions, TextureMeshOptions
from .proxy import remesh_source, split_long_edges
from .sideways import fix_sideways_triangles
from .thickness import thin_vertices
from .triangulation import TextureMesh
from .valence_flips import flip_valence


@dataclass(frozen=True)
class ComponentRefinement:
    """A component remeshed finer than asked because the requested length broke it."""

    component: int  # component index in the input mesh
    edge_length: float  # the length that worked, in mesh units
    reason: str  # what failed at the requested length


def remesh_texture_mesh(mesh: Mesh, edge_length: float, seed: int,
                        refine_thin: bool = False,
                        options: TextureMeshOptions = TextureMeshOptions()) -> TextureMesh:
    """Texture mesh of every component of ``mesh`` at target edge length ``edge_length``.

    Parameters
    ----------
    mesh : Mesh
    edge_length : float
        Target edge length ``L`` in mesh units.
    seed : int
        Seeds the phase of the boundary resampling.
    refine_thin : bool
        Remesh thin parts denser from the start.
    options : TextureMeshOptions

    Returns
    -------
    TextureMesh
        Its ``refinements`` list any component that needed a finer length.
    """
    rng = np.random.default_rng(seed)
    parts, refinements = [], []
    for comp in range(mesh.n_components):
        face_ids = np.flatnonzero(mesh.face_components == comp)
        part = _component(mesh, face_ids)
        dense = (lambda h, p=part: (thin_vertices(p, h, options.thin), options.thin.refine)) \
            if refine_thin else None
        draft, refined = _component_texture_mesh(part, edge_length, rng, comp, dense, options)
        if refined is not None:
            refinements.append(refined)
        parts.append((face_ids[draft.host_face], draft.bary, draft.triangles, draft.on_boundary))
    return TextureMesh(mesh=mesh, edge_length=float(edge_length), **_joined(parts),
                       refinements=tuple(refinements), thin_parts_refined=refine_thin)


def refine_thin_parts_near(tm: TextureMesh, points: np.ndarray,
                           options: TextureMeshOptions = TextureMeshOptions()
                           ) -> TextureMesh | None:
    """``tm`` with each closed component that has thin parts within ``thin.near x L`` of
    ``points`` remeshed denser there and near the places refined before
    (:func:`_remesh_denser`), the other components as they are; None when no point is near a
    thin part of a closed component or farther than that from the places refined before.

    Where geodesic edges laid across a limb thinner than L cross, splitting them is no cure
    (the halves still straddle the limb): this is the repair that replaces it there. The
    component is remeshed whole, so defects may turn up elsewhere on it: the places refined
    before stay refined, and each call adds new ones, or returns None.

    Parameters
    ----------
    tm : TextureMesh
    points : (m, 3) float64
        Places on ``tm.mesh`` (the ends of defective texture edges).
    options : TextureMeshOptions
        Its ``thin`` parts, and the knobs of the rebuild.

    Returns
    -------
    TextureMesh or None
        Its vertices and triangles rebuilt, ``refined_near`` holding the new places too.
    """
    from scipy.spatial import cKDTree

    thin = options.thin
    reach = thin.near * tm.edge_length
    if len(tm.refined_near):
        points = points[cKDTree(tm.refined_near).query(points)[0] > reach]
    if tm.thin_parts_refined or not len(points):
        return None
    places = np.vstack([tm.refined_near, points])

    def dense(part):
        if part.boundary_loops:
            return None
        new = cKDTree(points).query(part.vertices)[0] <= reach
        if not (new & thin_vertices(part, tm.edge_length, thin)).any():
            return None
        near = cKDTree(places).query(part.vertices)[0] <= reach
        return lambda h: (near & thin_vertices(part, h, thin), thin.repair_refine)

    return _rebuilt_components(tm, dense, places, options=options)


def refine_cut_off_tips(tm: TextureMesh, near: float | None = None, refine: float | None = None,
                        seed: int = 0, options: TextureMeshOptions = TextureMeshOptions()
                        ) -> TextureMesh | None:
    """``tm`` with each component that it cuts a tip off (:func:`cut_off_tips`) remeshed at
    ``L / refine`` within ``near x L`` of the tips (by default ``options.thin.tip_refine`` and
    ``tip_near``); None when there is none.

    A claw thinner than L is spanned by one texture triangle whose patch wraps the whole claw
    and holds much of the distortion. Smaller texture triangles there follow the claw instead.

    A component with boundary loops is remeshed whole, its loops resampled again (drawn with
    ``seed``) and the vertices near the tips kept (:func:`_resampled_keeping_fine`); tips are
    only taken farther than ``(near + 1) x L`` from every loop, so that the fine part never
    reaches one.

    Returns
    -------
    TextureMesh or None
        Rebuilt, ``refined_near`` holding the tips too (later repairs keep them refined).
    """
    from scipy.spatial import cKDTree

    near = options.thin.tip_near if near is None else near
    refine = options.thin.tip_refine if refine is None else refine
    tips = cut_off_tips(tm, (near + 1) * tm.edge_length, options)
    if not len(tips):
        return None
    places = np.vstack([tm.refined_near, tips])

    def dense(part):
        fine = cKDTree(tips).query(part.vertices)[0] <= near * tm.edge_length
        return (lambda h: (fine, refine)) if fine.any() else None

    return _rebuilt_components(tm, dense, places, np.random.default_rng(seed), options)


def cut_off_tips(tm: TextureMesh, clearance: float = 0.0,
                 options: TextureMeshOptions = TextureMeshOptions()) -> np.ndarray:
    """(p, 3) float64: the tips of the parts of ``tm.mesh`` that ``tm`` leaves out, farther
    than ``ThinPartOptions.tip_distance x L`` from its triangles (claws, ear tips) and farther than
    ``clearance`` (mesh units) from the boundary loops: the farthest input vertices, greedily,
    each at least ``tip_spacing x L`` from the others.
    """
    import igl
    from scipy.spatial import cKDTree

    mesh, length = tm.mesh, tm.edge_length
    x = surface_positions(mesh, tm.host_face, tm.bary)
    d2, _, _ = igl.point_mesh_squared_distance(mesh.vertices, x, tm.triangles)
    d = np.sqrt(np.asarray(d2))
    far = np.flatnonzero(d > options.thin.tip_distance * length)
    rims = np.concatenate(mesh.boundary_loops) if mesh.boundary_loops else np.zeros(0, np.int64)
    if len(rims):  # a tip's fine remesh must not reach a hole, which is resampled at L
        clear = cKDTree(mesh.vertices[rims]).query(mesh.vertices[far])[0]
        far = far[clear > clearance]
    far = far[np.argsort(-d[far], kind="stable")]
    tree = cKDTree(mesh.vertices[far])
    taken = np.zeros(len(far), bool)
    chosen = []
    for i in range(len(far)):
        if not taken[i]:
            chosen.append(far[i])
            spacing = options.thin.tip_spacing * length
            taken[tree.query_ball_point(mesh.vertices[far[i]], spacing)] = True
    return mesh.vertices[np.array(chosen, np.int64)]


def _rebuilt_components(tm: TextureMesh, dense, places: np.ndarray, rng=None,
                        options: TextureMeshOptions = TextureMeshOptions()):
    """``tm`` with each component for which ``dense(part)`` gives a rule (see
    :func:`_component_texture_mesh`) remeshed by it, the others as they are; None when no
    component is rebuilt. ``rng`` draws the resampling of the rebuilt components' boundary
    loops. A component that no denser remesh makes valid (a rim sharper than the finest try)
    keeps its texture mesh: the caller's other repairs, or another draw, must do."""
    mesh = tm.mesh
    vertex_comp = mesh.face_components[tm.host_face]
    parts, refinements, rebuilt = [], list(tm.refinements), False
    for comp in range(mesh.n_components):
        face_ids = np.flatnonzero(mesh.face_components == comp)
        part = _component(mesh, face_ids)
        rule = dense(part)
        built = None
        if rule is not None:
            try:
                built = _component_texture_mesh(part, tm.edge_length, rng, comp, rule, options)
            except MeshError:  # no denser remesh makes it valid: it stays as it is
                pass
        if built is None:
            parts.append(_texture_part(tm, vertex_comp == comp))
            continue
        draft, refined = built
        parts.append((face_ids[draft.host_face], draft.bary, draft.triangles, draft.on_boundary))
        refinements += [refined] if refined is not None else []
        rebuilt = True
    if not rebuilt:
        return None
    return replace(tm, **_joined(parts), refinements=tuple(refinements), refined_near=places)


def _texture_part(tm: TextureMesh, keep: np.ndarray):
    """``(faces, bary, triangles, on_boundary)`` of the texture vertices ``keep`` (k,) bool and
    the triangles among them, renumbered."""
    index = np.cumsum(keep) - 1
    tris = tm.triangles[keep[tm.triangles].all(axis=1)]
    return tm.host_face[keep], tm.bary[keep], index[tris], tm.on_boundary[keep]


def _joined(parts) -> dict:
    """The ``faces``, ``bary``, ``triangles`` and ``on_boundary`` fields of a texture mesh from
    per-component ``(faces, bary, triangles, on_boundary)``, each numbered from 0."""
    offsets = np.cumsum([0] + [len(p[0]) for p in parts])
    return {
        "host_face": np.concatenate([p[0] for p in parts]),
        "bary": np.concatenate([p[1] for p in parts]),
        "triangles": np.concatenate([p[2] + o for p, o in zip(parts, offsets, strict=False)]),
        "on_boundary": np.concatenate([p[3] for p in parts]),
    }


def _component(mesh: Mesh, face_ids: np.ndarray) -> Mesh:
    """The faces ``face_ids`` of ``mesh`` as a mesh of their own vertices: ``mesh`` itself
    when that is all of it (keeping its edges and search tree, slow to build again on large
    meshes)."""
    if len(face_ids) == len(mesh.faces):
        used = np.zeros(len(mesh.vertices), bool)
        used[mesh.faces.ravel()] = True
        if used.all():
            return mesh
    sub = mesh.faces[face_ids]
    used, inverse = np.unique(sub, return_inverse=True)
    return Mesh(mesh.vertices[used], inverse.reshape(-1, 3), mesh.name)


def _component_texture_mesh(part: Mesh, edge_length: float, rng, comp: int, dense,
                            options: TextureMeshOptions):
    """``(Draft, ComponentRefinement or None)`` of one component;
    ``dense(length)``, given, says which input vertices of a closed ``part`` keep the vertices
    of a finer remesh, and how much finer: ``((n,) bool, factor)``.

    A component with boundary loops is drawn up to ``boundary_draws`` times at each length
    (each draw a new phase of every loop's samples) while its draws fold triangles at a loop
    or have an angle under ``sliver_angle_deg`` (:class:`RemeshOptions`), and the valid draw
    with the largest least angle is kept; other folds (a limb thinner than L) are refined at
    once. Redraw before refining: a small hole's folds and slivers depend on the phase of its
    samples
    (docs/decisions.md, holes)."""
    o = options.remesh
    length, first_problem, best, draws, lengths = edge_length, None, None, 0, 0
    while lengths < o.refine_max_tries:
        if draws == 0:
            first = _first_remesh(part, length, dense, options)
        draw, problem = _try_length(part, length, rng, first, options)
        draws += 1
        if problem is None:
            least = _least_angle(draw)
            if best is None or least > best[0]:
                best = (least, length, draw)
        first_problem = first_problem or problem
        redraw = (bool(part.boundary_loops) and draws < o.boundary_draws
                  and (problem is None or _folds_at_loops(draw, o.folded_facing)))
        if best is not None and (best[0] >= o.sliver_angle_deg or not redraw):
            _, length, draw = best
            refined = None
            if length < edge_length:
                refined = ComponentRefinement(comp, float(length), first_problem)
            return draw, refined
        if not redraw:
            length, lengths, draws = length / o.refine_factor, lengths + 1, 0
    raise MeshError(
        f"{part.name}: component {comp} cannot carry a valid texture mesh even at edge length "
        f"{length * o.refine_factor:.4g} ({first_problem}); the component is degenerate or "
        "self-intersecting: repair or remove it."
    )


def _folds_at_loops(draft: Draft, folded_facing: float) -> bool:
    """Whether the texture mesh folds triangles over against the surface (a cosine at most
    ``folded_facing``), each of them with a corner on a boundary loop."""
    cos = facing(draft.positions, draft.triangles, draft.up)
    folded = draft.triangles[cos <= folded_facing]
    return bool(len(folded)) and bool(draft.on_boundary[folded].any(axis=1).all())


def _least_angle(draft: Draft) -> float:
    """The least angle of the texture triangles, degrees."""
    return float(triangle_angles_deg(draft.positions[draft.triangles]).min())


def _first_remesh(part: Mesh, length: float, dense, options: TextureMeshOptions):
    """``(u, triangles, kept)``: the remesh of ``part`` at ``length`` that no draw changes (the
    denser one of :func:`_remesh_denser` with the positions it kept, or the plain one and None),
    made once for all the draws at that length (it is most of a draw's time)."""
    fine, factor = (None, 1.0) if dense is None else dense(length)
    if fine is not None and fine.any():
        return _remesh_denser(part, length, fine, factor, options)
    return *_remesh(*remesh_source(part, length, options), length,
                    options.remesh.iterations), None


def _try_length(part: Mesh, length: float, rng, first, options: TextureMeshOptions):
    u, triangles, kept = first
    if kept is not None:
        if part.boundary_loops:
            u, triangles = _resampled_keeping_fine(part, u, triangles, length, kept, rng,
                                                   options)
    else:
        if part.boundary_loops:
            u, triangles = resample_boundary_loops(part, u, triangles, length, rng,
                                                   options.boundary)
            u, triangles = _remesh(u, triangles, length, options.remesh.boundary_iterations)
        u, triangles = _calibrate_count(part, u, triangles, length, options.remesh)
    faces, bary, _ = closest_surface_points(part, u)
    on_b = np.zeros(len(u), bool)
    for loop in boundary_loops(triangles):
        on_b[loop] = True
    improved = improve_texture_mesh(Draft(part, faces, bary, triangles, on_b),
                                    options.relax.improve_rounds, options.relax)
    regular = _regularise(improved, length, options)
    if part.boundary_loops:
        regular = rebalanced_density(
            regular, length, lambda d, band: _regularise(
                d, length, options, options.density.regularise_rounds, band),
            _hole_vertices(part), options)
    regular = _without_sideways(regular, length, options)
    regular = _without_slivers(regular, length, options)
    if kept is None:  # a remesh made denser on purpose is not evened out
        regular = evened_edge_lengths(regular, length, options)
    problem = _problem(regular, options.remesh)
    if problem is None:
        return regular, None
    # Relaxing a star wrapped round a limb thinner than L can fold it: judge the texture mesh
    # as it was before, and keep that one if it is valid.
    return improved, _problem(improved, options.remesh)


def _without_sideways(draft: Draft, length: float, options: TextureMeshOptions) -> Draft:
    """``draft`` with texture triangles laid sideways across thin limbs collapsed or split away
    (:func:`~tritex.surface.texture_mesh.sideways.fix_sideways_triangles`) and the mesh
    regularised again, when that leaves fewer of them; else as given. More than
    ``RemeshOptions.sideways_max_fraction`` of them say the scale is too coarse for the
    component, which :func:`_problem` then refines: they are left for it to see."""

    def sideways(d):
        return int((facing(d.positions, d.triangles, d.up) <= 0).sum())

    before = sideways(draft)
    if before == 0 or before > options.remesh.sideways_max_fraction * len(draft.triangles):
        return draft
    fixed = _regularise(fix_sideways_triangles(draft, options.sideways), length, options)
    return fixed if sideways(fixed) < before else draft


def _without_slivers(draft: Draft, length: float, options: TextureMeshOptions) -> Draft:
    """``draft`` with the crowded interior vertices round triangles with an angle under
    ``RemeshOptions.sliver_angle_deg`` collapsed into a neighbour
    (:func:`~tritex.surface.texture_mesh.density.collapsed_crowded_vertices`, which lowers no
    star's least angle), when that raises the least angle; else as given. At a hole about L
    across, an interior vertex left close to a loop vertex makes slivers."""
    sliver = options.remesh.sliver_angle_deg
    angle = triangle_angles_deg(draft.positions[draft.triangles]).min(axis=1)
    if angle.min() >= sliver:
        return draft
    ends = np.zeros(len(draft.host_face), bool)
    ends[draft.triangles[angle < sliver]] = True
    fixed, n = collapsed_crowded_vertices(draft, length, 0, ends, options)
    if n and _least_angle(fixed) > angle.min():
        return fixed
    return draft


def _regularise(draft: Draft, length: float, options: TextureMeshOptions,
                rounds: int | None = None, band=None) -> Draft:
    """Valence flips, then ``rounds`` rounds of conformal relaxation of the interior vertices
    and slides of the boundary ones; flips and relaxation only within ``band`` (k,) bool, when
    given.

    Parameters
    ----------
    draft : Draft
    length : float
        Target edge length ``L``.
    options : TextureMeshOptions
    rounds : int, optional
        Relaxation and slide rounds (default ``RelaxOptions.rounds``).
    band : (k,) bool, optional
        The vertices that flips and relaxation may touch; all when not given.

    Returns
    -------
    Draft
        The vertices moved on the surface, and the triangles after the flips.
    """
    rounds = options.relax.rounds if rounds is None else rounds
    part, on_b = draft.part, draft.on_boundary
    draft = draft.with_triangles(flip_valence(draft.positions, draft.triangles, draft.up, on_b,
                                              band, options.flips))
    loops = boundary_loops(draft.triangles)
    path = BoundaryPath(part, _hole_loops(part), options.slides) if loops else None
    for _ in range(rounds):
        draft = relax_conformal(draft, options.relax.sweeps,
                                None if band is None else on_b | ~band, options.relax)
        if loops:
            draft = slide_boundary(draft, (loops, path), length, options)
    return draft


def _remesh(u, triangles, length, iterations, feature=None):
    """gpytoolbox's Botsch-Kobbelt remesher at ``length``, ``feature`` and boundary vertices
    kept. It calls the C++ binding as gpytoolbox's ``remesh_botsch`` does, without the
    wrapper's manifoldness check and its own boundary search (a fifth of the call's time):
    the mesh here is validated, and its boundary is known from the sorted edge keys."""
    from gpytoolbox_bindings import _remesh_botsch_cpp_impl

    loops = boundary_loops(triangles)
    keep = np.concatenate([np.zeros(0, np.int64) if feature is None else feature,
                           np.unique(np.concatenate(loops)) if loops else np.zeros(0, np.int64)])
    uniq, first = np.unique(keep, return_index=True)
    keep = uniq[np.argsort(first)]  # features first, then boundary vertices, as the wrapper
    order = np.r_[keep, np.setdiff1d(np.arange(len(u)), keep, assume_unique=True)]
    rank = np.zeros(len(u), np.int64)
    rank[order] = np.arange(len(u))
    u, triangles = _remesh_botsch_cpp_impl(
        np.ascontiguousarray(u[order], np.float64), rank[triangles].astype(np.int32), iterations,
        length, np.arange(len(keep), dtype=np.int32), np.zeros((0, 2), np.int32), True)
    return np.asarray(u, np.float64), np.asarray(triangles, np.int64)


def _remesh_denser(part: Mesh, length: float, fine: np.ndarray, factor: float,
                   options: TextureMeshOptions):
    """Remesh at ``length`` everywhere but where ``fine`` (n,) bool marks input vertices (thin
    parts: fingers, ears, handles a few L round), which keep the vertices of a remesh at
    ``length / factor`` (fixed as feature vertices), so that texture edges there stay short
    enough for their geodesics not to cut across the limb and cross.

    Only the faces near a marked vertex (:func:`_faces_near`) are remeshed finely (their outer
    rim kept), and the result is sewn back into the rest of ``part`` before the coarse pass.
    Edges longer than ``source_max_edge x L`` are split first
    (:func:`~tritex.surface.texture_mesh.proxy.split_long_edges`), the new vertices marked like the
    input vertex nearest to them, so that a thin part whose faces are longer than L still has
    faces to remesh finely (docs/decisions.md, proxy).

    Returns ``(u (n', 3) float64, triangles (m', 3) int64, kept (k, 3) float64)``: the mesh and the
    positions of the fine vertices it kept.
    """
    from scipy.spatial import cKDTree

    o = options.remesh
    u, triangles = split_long_edges(part.vertices, part.faces, o.source_max_edge * length)
    if len(u) > len(fine):  # the midpoints, appended after the input's vertices
        fine = np.r_[fine, fine[cKDTree(part.vertices).query(u[len(fine):])[1]]]
    near = _faces_near(u, triangles, fine, length)
    fine_u, fine_g = _spliced_remesh(u, triangles, near, length / factor, o.iterations)
    _, nearest = cKDTree(u).query(fine_u)
    keep = fine[nearest]
    if keep.all():  # all of it is thin: the fine remesh is the texture mesh
        return fine_u, fine_g, fine_u
    u, triangles = _remesh(fine_u, fine_g, length, o.iterations, feature=np.flatnonzero(keep))
    return u, triangles, fine_u[keep]


def _faces_near(u: np.ndarray, triangles: np.ndarray, marked: np.ndarray,
                length: float) -> np.ndarray:
    """(m,) bool faces ``triangles`` (m, 3) of vertices ``u`` (n, 3) with every corner within
    ``length`` of a ``marked`` (n,) bool vertex, and the faces round any vertex where those
    touch only at that vertex: the remesher crashes on such a (bow-tie) vertex."""
    from scipy.spatial import cKDTree

    near = cKDTree(u[marked]).query(u, distance_upper_bound=length)[0] <= length
    inside = near[triangles].all(axis=1)
    while inside.any():
        sub = triangles[inside]
        edges, face_edges = edge_topology(sub)
        _, source = split_nonmanifold_vertices(sub, face_edges, len(edges))
        bowtie = np.flatnonzero(np.bincount(source) > 1)
        if not len(bowtie):
            break
        inside |= np.isin(triangles, bowtie).any(axis=1)
    return inside


def _resampled_keeping_fine(part: Mesh, u, triangles, length: float, kept: np.ndarray, rng,
                            options: TextureMeshOptions):
    """The boundary loops of a denser remesh resampled at ``length``, and the interior next to
    them settled again, its vertices at the fine positions ``kept`` (k, 3) staying where they
    are."""
    from scipy.spatial import cKDTree

    u, triangles = resample_boundary_loops(part, u, triangles, length, rng, options.boundary)
    dist, _ = cKDTree(kept).query(u) if len(kept) else (np.full(len(u), np.inf), None)
    return _remesh(u, triangles, length, options.remesh.boundary_iterations,
                   feature=np.flatnonzero(dist == 0.0))


def _spliced_remesh(vertices: np.ndarray, faces: np.ndarray, inside: np.ndarray,
                    length: float, iterations: int):
    """The mesh ``vertices`` (n, 3), ``faces`` (m, 3) with its faces ``inside`` (m,) bool
    remeshed at ``length`` (``iterations`` passes) and the rest as they are: ``(u (n', 3)
    float64, triangles (m', 3) int64)``.
    The remesher keeps the rim of the inside faces where it is (its first vertices, in order),
    so both sides share it exactly."""
    if not inside.any():  # the remesher crashes on an empty mesh
        return vertices, faces
    used, local = np.unique(faces[inside], return_inverse=True)
    u, triangles = _remesh(vertices[used], local.reshape(-1, 3), length, iterations)
    if inside.all():
        return u, triangles
    rim = used[np.unique(np.concatenate(boundary_loops(local.reshape(-1, 3))))]
    outside = faces[~inside]
    kept = np.setdiff1d(np.unique(outside), rim)
    index = np.full(len(vertices), -1, np.int64)
    index[rim] = np.arange(len(rim))  # the remesher's first vertices, in the same order
    index[kept] = len(u) + np.arange(len(kept))
    return np.vstack([u, vertices[kept]]), np.vstack([triangles, index[outside]])


def _calibrate_count(part: Mesh, u, triangles, length: float, o: RemeshOptions):
    """Remesh the coarse result at a corrected length until the triangle count is close to
    ``area / (sqrt(3)/4 L^2)``.

    Chords of a detailed surface (armadillo) or across sharp creases (fandisk, a tetrahedron)
    cover less area than the surface, so the remesher's count falls short of the target; the
    coarse mesh is small, so correcting on it costs little.
    """
    target = part.area / (np.sqrt(3) / 4 * length * length)
    h = length
    for _ in range(o.calibration_rounds):
        ratio = len(triangles) / target
        if abs(ratio - 1.0) <= o.count_tolerance:
            break
        h *= float(np.clip(np.sqrt(ratio), 0.6, 1.5))
        u, triangles = _remesh(u, triangles, h, o.boundary_iterations)
    return u, triangles


def resample_boundary_loops(part: Mesh, u: np.ndarray, triangles: np.ndarray, length: float, rng,
                            options: BoundaryOptions = BoundaryOptions()):
    """Resample every boundary loop of a remesh of ``part`` at spacing close to ``length``.

    Vertices stay on the loops' polylines: long edges are split, vertices nearest to target
    arc lengths (:func:`equal_chord_parameters` around holes, else
    :func:`~tritex.surface.texture_mesh.boundary_samples.boundary_sample_parameters`) are kept and
    moved onto
    them, the rest are collapsed into their nearest kept neighbour along the loop.

    Parameters
    ----------
    part : Mesh
        The input component: whether a loop is a hole is judged on it (the remesh's normals next
        to a loop are those of triangles L across, too tilted to tell).
    u : (n, 3) float64
        The remesh, its boundary vertices on ``part``'s boundary.
    triangles : (m, 3) int64
    length : float
    rng : numpy.random.Generator
        Draws the phase of the targets along each loop.
    options : BoundaryOptions

    Returns
    -------
    u : (n', 3) float64
    triangles : (m', 3) int64
        The resampled mesh, without unreferenced vertices.
    """
    u, triangles = _split_long_boundary_edges(u, triangles, length)
    u = u.copy()
    normals = vertex_normals(u, triangles)
    hole_of = _hole_vertices(part)
    merges = []
    for loop in boundary_loops(triangles):
        p = u[loop]
        s = np.r_[0.0, np.cumsum(np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1))]
        if hole_of(p).mean() > 0.5:  # a hole: the surface lies outside the loop
            targets = equal_chord_parameters(p, s, length, rng.uniform(), normals[loop], options)
        else:
            targets = boundary_sample_parameters(p, s, normals[loop], length, rng.uniform(),
                                                 options)
        gap = _circular(s[:-1, None] - targets[None, :], s[-1])
        kept, first = np.unique(np.argmin(np.abs(gap), axis=0), return_index=True)
        if len(kept) < 3:
            continue
        # Move each kept vertex onto the target that chose it, along the polyline.
        u[loop[kept]] = _polyline_point(p, s, targets[first])
        # Each other vertex joins the kept vertex before or after it along the loop, the
        # nearer one first, the other if that collapse is refused.
        after = np.searchsorted(kept, np.arange(len(loop))) % len(kept)
        before = (np.searchsorted(kept, np.arange(len(loop)), side="right") - 1) % len(kept)
        d_after = (s[kept[after]] - s[:-1]) % s[-1]
        d_before = (s[:-1] - s[kept[before]]) % s[-1]
        free = d_after * d_before > 0
        near_first = d_before <= d_after
        for i in np.flatnonzero(free):
            ks = (kept[before[i]], kept[after[i]])
            ds = (d_before[i], d_after[i])
            order = (0, 1) if near_first[i] else (1, 0)
            merges.append((int(loop[i]), [(float(ds[o]), int(loop[ks[o]])) for o in order]))
    triangles = _collapse_boundary_vertices(u, triangles, merges)
    used, inverse = np.unique(triangles, return_inverse=True)
    return u[used], inverse.reshape(-1, 3)


def _hole_vertices(part: Mesh):
    """A function of points (k, 3) on ``part``'s boundary: (k,) bool, whether the nearest
    boundary vertex's loop is a hole (the surface outside it: negative turning about the
    input's normals)."""
    from scipy.spatial import cKDTree

    loops = part.boundary_loops
    if not loops:
        return lambda points: np.zeros(len(points), bool)
    flags = np.repeat(_hole_loops(part), [len(lp) for lp in loops])
    tree = cKDTree(part.vertices[np.concatenate(loops)])
    return lambda points: flags[tree.query(points)[1]]


def _hole_loops(part: Mesh) -> np.ndarray:
    """(loops,) bool: which of ``part``'s boundary loops are holes (negative turning about the
    input's normals)."""
    normals = part.vertex_normals
    return np.array([_turning(part.vertices[lp], normals[lp]) < 0 for lp in part.boundary_loops],
                    bool)


def _turning(p: np.ndarray, normals: np.ndarray) -> float:
    """Total signed turning of a closed polyline (k, 3) about the surface normals (k, 3):
    about +2 pi around a disk the surface fills, -2 pi around a hole in it."""
    d_in = p - np.roll(p, 1, axis=0)
    d_out = np.roll(p, -1, axis=0) - p
    sin = np.einsum("ij,ij->i", normals, np.cross(d_in, d_out))
    return float(np.arctan2(sin, np.einsum("ij,ij->i", d_in, d_out)).sum())


def _collapse_boundary_vertices(u, triangles, merges):
    """Collapse boundary vertices into kept neighbours along their loop.

    ``merges`` holds ``(v, [(distance, k), (distance, k2)])``: ``v`` goes into ``k`` if that
    collapse is allowed, else into ``k2``. Collapses run nearest first so that each is along an
    edge, and are refused where they would break the link condition (pinch the mesh).

    Returns the (m', 3) int64 triangles left.
    """
    triangles = triangles.copy()
    alive = np.ones(len(triangles), bool)
    star = [set() for _ in range(len(u))]
    for f, tri in enumerate(triangles.tolist()):
        for v in tri:
            star[v].add(f)
    refused = [(v, choices) for v, choices in merges]
    for attempt in range(2):
        tries = sorted(
            ((c[attempt][0], v, c[attempt][1]) for v, c in refused), key=lambda t: t[0]
        )
        refused_now = {v for _, v, k in tries if not _collapse(triangles, alive, star, v, k)}
        refused = [(v, c) for v, c in refused if v in refused_now]
    return triangles[alive]


def _collapse(triangles, alive, star, v, k) -> bool:
    """Collapse boundary vertex ``v`` into its neighbour ``k`` in place; False if refused."""
    shared = [f for f in star[v] if k in triangles[f]]
    if len(shared) != 1:  # not a boundary edge (yet): the chain before it was refused
        return False
    opposite = {int(w) for w in triangles[shared[0]]} - {v, k}
    ring_v = {int(w) for f in star[v] for w in triangles[f]} - {v}
    ring_k = {int(w) for f in star[k] for w in triangles[f]} - {k}
    if (ring_v & ring_k) != opposite:
        return False
    moved = [f for f in star[v] if f != shared[0]]
    for f in moved:
        triangles[f][triangles[f] == v] = k
    alive[shared[0]] = False
    for w in triangles[shared[0]]:
        star[int(w)].discard(shared[0])
    star[k].update(moved)
    star[v] = set()
    return True


def equal_chord_parameters(p: np.ndarray, s: np.ndarray, length: float, phase: float,
                           normals: np.ndarray | None = None,
                           options: BoundaryOptions = BoundaryOptions()):
    """:func:`_equal_chords` from ``phase``, or, where a chord comes out under
    ``hole_edge_min x length`` (a hole about L across that wiggles), from whichever of
    ``hole_phases`` phases spread from it gives the longest shortest chord."""
    best = _equal_chords(p, s, length, phase, normals, options)
    if _shortest_chord(p, s, best) >= options.hole_edge_min * length:
        return best
    n = options.hole_phases
    tries = [best] + [_equal_chords(p, s, length, (phase + k / n) % 1.0, normals, options)
                      for k in range(1, n)]
    return max(tries, key=lambda t: _shortest_chord(p, s, t))


def _equal_chords(p: np.ndarray, s: np.ndarray, length: float, phase: float,
                  normals: np.ndarray | None = None,
                  options: BoundaryOptions = BoundaryOptions()):
    """Arc-length parameters of points on a closed polyline whose consecutive chords are equal.

    The number of points ``n >= 3`` makes the chord close to ``length``; on a wiggly loop the
    chord is what the texture edge spans, so spacing by arc length would leave short edges.
    Each point is the first one along the loop at chord ``D`` from the previous; ``D`` is
    bisected until the closing chord equals it too.

    Parameters
    ----------
    p : (k, 3) float64
        Loop vertices in order.
    s : (k + 1,) float64
        Cumulative arc length, ``s[0] = 0``, ``s[k]`` the perimeter.
    length : float
        Target chord.
    phase : float
        In [0, 1): where the first point sits, as a fraction of the first step.
    normals : (k, 3) float64, optional
        Surface normal at each loop vertex; given, no arc may bulge into the surface by more
        than ``bulge_max`` of its chord (more points are taken where it would).
    options : BoundaryOptions

    Returns
    -------
    (n,) float64 increasing parameters in [0, perimeter).
    """
    total = s[-1]
    start = phase * total / max(3, int(round(total / length)))
    n = max(3, int(round(total / length)))
    _, chord = _chord_walk(p, s, n, start)
    n = max(3, int(round(n * chord / length)))
    # The walk is not continuous in D where the loop has spikes, so the closing chord can come
    # out short: keep the count among n - 1, n, n + 1 whose chords stay closest to L.
    best, best_score = None, -1.0
    for m in sorted({max(3, n - 1), n, n + 1}):
        params, _ = _chord_walk(p, s, m, start)
        q = _polyline_point(p, s, params % total)
        c = np.linalg.norm(np.roll(q, -1, axis=0) - q, axis=1)
        score = min(c.min() / length, length / c.max())
        if score > best_score:
            best, best_score = params, score
    # Where a hole's loop bulges into the surface (a hole only a few L round), an interior texture
    # vertex next to an edge is hidden behind the arc, and its geodesic to the edge's end would
    # hug the hole: add points until no arc bulges more than bulge_max x its chord.
    # Jagged loops (a scan's torn edge) bulge at every scale: stop at twice the count, or
    # before the chord falls under edge_min x L.
    m, most = len(best), min(2 * len(best) + 6, len(p))
    while (normals is not None and m < most
           and _max_bulge(p, s, normals, best % total) > options.bulge_max):
        params, chord = _chord_walk(p, s, m + 1, start)
        if chord < options.edge_min * length:
            break
        m, best = m + 1, params
    return best % total


def _shortest_chord(p, s, params) -> float:
    """Shortest chord between consecutive ``params`` on the closed polyline ``p``."""
    q = _polyline_point(p, s, params)
    return float(np.linalg.norm(np.roll(q, -1, axis=0) - q, axis=1).min())


def _max_bulge(p, s, normals, params) -> float:
    """Largest sagitta / chord of the loop's arcs between consecutive ``params``, counted where
    the arc bulges to the left of its chord (into the surface: the loop runs with the surface
    on its left)."""
    total = s[-1]
    q = _polyline_point(p, s, params)
    worst = 0.0
    for i in range(len(params)):
        a, b = q[i], q[(i + 1) % len(q)]
        t0, t1 = params[i], params[(i + 1) % len(params)]
        inside = (s[:-1] - t0) % total < (t1 - t0) % total
        chord = np.linalg.norm(b - a)
        if not inside.any() or chord == 0:
            continue
        d = (b - a) / chord
        left = np.cross(normals[inside].mean(axis=0), d)
        left /= max(np.linalg.norm(left), 1e-300)
        worst = max(worst, float(((p[inside] - a) @ left).max()) / chord)
    return worst


def _chord_walk(p, s, n, start):
    """Bisect the chord ``D`` of an ``n``-point equal-chord walk from arc length ``start``."""
    total = s[-1]
    ext_p, ext_s = extended_loop(p, s)
    lo, hi = 0.0, total / n
    best = None
    for _ in range(30):
        d = 0.5 * (lo + hi)
        params, closing = _walk(ext_p, ext_s, n, start, d, total)
        if params is None:
            hi = d
            continue
        best = (params, d)
        if closing > d:
            lo = d
        else:
            hi = d
    if best is None:  # degenerate loop: fall back to even arc length
        return start + total / n * np.arange(n), total / n
    return best


def _walk(ext_p, ext_s, n, start, d, total):
    """Parameters of ``n`` points, each the first at chord ``d`` after the previous, and the
    closing chord from the last back to the first; ``(None, nan)`` when the loop (run twice:
    :func:`~tritex.surface.texture_mesh.boundary_samples.extended_loop`) runs out first."""

    params, ok, closing = njit(_walk_kernel)(ext_p, ext_s, n, start, d, total)
    return (params, closing) if ok else (None, np.nan)


def _walk_kernel(ext_p, ext_s, n, start, d, total):
    m = len(ext_s)
    params = np.zeros(n)
    params[0] = start
    t = start
    i = np.searchsorted(ext_s, t, side="right") - 1  # segment holding t
    first = ext_p[i] + (t - ext_s[i]) / max(ext_s[i + 1] - ext_s[i], 1e-300) * (
        ext_p[i + 1] - ext_p[i])
    for step in range(1, n):
        w = (t - ext_s[i]) / max(ext_s[i + 1] - ext_s[i], 1e-300)
        x = ext_p[i] + w * (ext_p[i + 1] - ext_p[i])
        j = i + 1
        while j < m and np.sqrt(((ext_p[j] - x) ** 2).sum()) < d:
            j += 1
        if j >= m:
            return params, False, 0.0
        # Solve |a + w (b - a) - x| = d on the segment ending at vertex j, from t if it is
        # the segment holding t.
        a, sa = (ext_p[j - 1], ext_s[j - 1]) if j - 1 > i else (x, t)
        ab, ax = ext_p[j] - a, a - x
        qa, qb, qc = (ab * ab).sum(), 2 * (ab * ax).sum(), (ax * ax).sum() - d * d
        w = (-qb + np.sqrt(max(qb * qb - 4 * qa * qc, 0.0))) / (2 * qa) if qa > 0 else 0.0
        t = sa + min(max(w, 0.0), 1.0) * (ext_s[j] - sa)
        if t >= start + total:
            return params, False, 0.0
        params[step] = t
        i = j - 1
    w = (t - ext_s[i]) / max(ext_s[i + 1] - ext_s[i], 1e-300)
    last = ext_p[i] + w * (ext_p[i + 1] - ext_p[i])
    return params, True, np.sqrt(((last - first) ** 2).sum())


def _circular(d: np.ndarray, total: float) -> np.ndarray:
    """Signed arc-length differences wrapped into [-total/2, total/2)."""
    return (d + 0.5 * total) % total - 0.5 * total


def _polyline_point(p: np.ndarray, s: np.ndarray, t: np.ndarray) -> np.ndarray:
    """(k, 3) points at arc lengths ``t`` (k,) along the closed polyline ``p`` with cumulative
    lengths ``s`` (len(p) + 1,)."""
    i = np.clip(np.searchsorted(s, t, side="right") - 1, 0, len(p) - 1)
    w = ((t - s[i]) / np.maximum(s[i + 1] - s[i], 1e-300))[:, None]
    return (1 - w) * p[i] + w * p[(i + 1) % len(p)]


def _split_long_boundary_edges(u, triangles, length):
    """Split boundary edges longer than ``length`` into equal pieces (a fan in their face)."""
    while True:
        u, triangles, done = _split_long_boundary_pass(u, triangles, length)
        if done:
            return u, triangles


def _split_long_boundary_pass(u, triangles, length):
    """One pass of :func:`_split_long_boundary_edges`: a face with two long boundary sides
    (a corner) has one split now, the other in the next pass."""
    directed = triangles[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    n = len(u)
    key = directed[:, 0] * n + directed[:, 1]
    is_b = ~np.isin(key, directed[:, 1] * n + directed[:, 0])
    d = np.linalg.norm(u[directed[:, 1]] - u[directed[:, 0]], axis=1)
    long_sides = np.flatnonzero(is_b & (d > length))
    _, first = np.unique(long_sides // 3, return_index=True)
    long_sides = long_sides[first]
    if len(long_sides) == 0:
        return u, triangles, True
    new_u, keep, new_g = [u], np.ones(len(triangles), bool), []
    count = n
    for side in long_sides:
        face, k = divmod(int(side), 3)
        a, b, c = triangles[face, k], triangles[face, (k + 1) % 3], triangles[face, (k + 2) % 3]
        pieces = int(np.ceil(d[side] / length))
        w = (np.arange(1, pieces) / pieces)[:, None]
        new_u.append((1 - w) * u[a] + w * u[b])
        chain = np.r_[a, count + np.arange(pieces - 1), b]
        count += pieces - 1
        new_g.append(np.stack([chain[:-1], chain[1:], np.full(pieces, c)], axis=1))
        keep[face] = False
    return np.vstack(new_u), np.vstack([triangles[keep], *new_g]), False


def _problem(draft: Draft, options: RemeshOptions) -> str | None:
    """Why this texture mesh is unusable for its component, or None when it is valid (folds and
    sideways triangles judged by ``options``)."""
    part, faces, triangles = draft.part, draft.host_face, draft.triangles
    if len(triangles) < 4:
        return "fewer than 4 texture triangles"
    tm = Mesh(draft.positions, triangles, part.name)
    if (tm.edge_face_count > 2).any():
        return "non-manifold texture edges"
    if len(np.unique(face_components(triangles, tm.face_edges, len(tm.edges)))) != 1:
        return "the texture mesh fell apart"
    euler_in, euler_tm = int(part.component_euler()[0]), int(tm.component_euler()[0])
    if euler_in != euler_tm or len(part.boundary_loops) != len(tm.boundary_loops):
        return (
            f"topology changed (Euler characteristic {euler_in} -> {euler_tm}, boundary loops "
            f"{len(part.boundary_loops)} -> {len(tm.boundary_loops)})"
        )
    cos = facing(tm.vertices, triangles, part.face_normals[faces])
    if (cos <= options.folded_facing).any():
        return "texture triangles folded over against the surface"
    if (cos <= 0).mean() > options.sideways_max_fraction:
        return f"{(cos <= 0).mean():.0%} of the texture triangles lie across limbs thinner than L"
    return None
