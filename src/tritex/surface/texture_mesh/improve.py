"""Local clean-up of a texture mesh: angle-improving edge flips and tangential relaxation of the
vertices around its worst triangles (next to boundary loops, where the remesher cannot move)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ...mesh.closest import closest_surface_points
from ...mesh.surface_point import surface_positions
from ...metrics.texture_mesh_quality import facing, triangle_angles_deg
from .draft import Draft
from .options import RelaxOptions


def improve_texture_mesh(draft: Draft, rounds: int = 4,
                         options: RelaxOptions = RelaxOptions()) -> Draft:
    """Flip edges and relax vertices around poor triangles until nothing improves.

    Parameters
    ----------
    draft : Draft
        Its boundary vertices are never moved.
    rounds : int
        Flip + relax rounds at most.
    options : RelaxOptions
        Its ``poor_angle_deg``.

    Returns
    -------
    Draft
        The same vertices, possibly moved on the surface, possibly other triangles.
    """
    for _ in range(rounds):
        x, up = draft.positions, draft.up
        draft = draft.with_triangles(flip_poor_edges(x, draft.triangles, up, options)[0])
        poor = poor_triangles(x, draft.triangles, up, options)
        if not poor.any():
            break
        draft = draft.moved(*_relax_around(draft, poor, options))
    return draft


def poor_triangles(x: np.ndarray, triangles: np.ndarray, up: np.ndarray,
                   options: RelaxOptions = RelaxOptions()) -> np.ndarray:
    """(t,) bool: triangles with an angle under ``poor_angle_deg`` (30) or over 180 - twice it,
    or folded over."""
    ang = triangle_angles_deg(x[triangles])
    too_small = ang.min(axis=1) < options.poor_angle_deg
    bad_angle = too_small | (ang.max(axis=1) > 180.0 - 2 * options.poor_angle_deg)
    return bad_angle | (facing(x, triangles, up) <= 0)


def flip_poor_edges(x: np.ndarray, triangles: np.ndarray, up: np.ndarray,
                    options: RelaxOptions = RelaxOptions()):
    """Flip interior edges of poor triangles where that raises the smaller triangle's min angle.

    Parameters
    ----------
    x : (k, 3) float64
        Vertex positions.
    triangles : (t, 3) int64
        Triangles (counter-clockwise).
    up : (k, 3) float64
        Surface normal at each vertex: a flip must leave both new triangles facing along it.

    Returns
    -------
    triangles : (t, 3) int64
        Triangles after the flips.
    flips : int
        How many edges were flipped.
    """
    triangles = triangles.copy()
    sides = {}
    for f, tri in enumerate(triangles.tolist()):
        for k in range(3):
            sides[(tri[k], tri[(k + 1) % 3])] = f
    flips = 0
    for f in np.flatnonzero(poor_triangles(x, triangles, up, options)).tolist():
        for k in range(3):
            a, b = int(triangles[f, k]), int(triangles[f, (k + 1) % 3])
            h = sides.get((b, a))
            if h is None or sides.get((a, b)) != f:
                continue
            c = int(triangles[f, (k + 2) % 3])
            d = next(int(v) for v in triangles[h] if v != a and v != b)
            if (c, d) in sides or (d, c) in sides or c == d:
                continue
            old = np.array([[a, b, c], [b, a, d]])
            new = np.array([[a, d, c], [d, b, c]])
            if not _flip_is_better(x, up, old, new):
                continue
            for tri in (triangles[f], triangles[h]):
                for j in range(3):
                    sides.pop((int(tri[j]), int(tri[(j + 1) % 3])), None)
            triangles[f], triangles[h] = new
            for face in (f, h):
                for j in range(3):
                    sides[(int(triangles[face, j]), int(triangles[face, (j + 1) % 3]))] = face
            flips += 1
            break
    return triangles, flips


def _flip_is_better(x, up, old, new) -> bool:
    f_old, f_new = facing(x, old, up).min(), facing(x, new, up).min()
    if f_new <= 0 and f_new <= f_old:  # never turn the quad further against the surface
        return False
    if f_old <= 0:  # turning a triangle back towards the surface comes before its angles
        return f_new > f_old
    return triangle_angles_deg(x[new]).min() > triangle_angles_deg(x[old]).min() + 1e-9


def _relax_around(draft: Draft, poor, options: RelaxOptions):
    """Move the free vertices of poor triangles and their neighbours to their neighbours'
    centroid within the tangent plane, then exactly back onto the surface: ``(faces, bary)``."""
    part, faces, bary, triangles = draft.part, draft.host_face, draft.bary, draft.triangles
    k = len(faces)
    rows = triangles[:, [0, 1, 1, 2, 2, 0]].ravel()
    cols = triangles[:, [1, 0, 2, 1, 0, 2]].ravel()
    adj = sp.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(k, k))
    adj.data[:] = 1.0
    move = np.zeros(k, bool)
    move[triangles[poor].ravel()] = True
    move = (adj @ move.astype(float) > 0) | move
    move &= ~draft.on_boundary
    if not move.any():
        return faces, bary
    x = surface_positions(part, faces, bary)
    centroid = (adj @ x) / np.asarray(adj.sum(axis=1))
    normal = part.face_normals[faces]
    delta = centroid - x
    delta -= np.einsum("ij,ij->i", delta, normal)[:, None] * normal
    f2, b2, _ = closest_surface_points(part, (x + delta)[move])
    new_faces, new_bary = faces.copy(), bary.copy()
    new_faces[move], new_bary[move] = f2, b2
    # Keep a move only where none of the triangles around it gets worse: folded, or with a
    # smaller minimum angle (on a thin feature the closest point can jump to the far side).
    # Undoing one vertex can make a triangle of a neighbour that moved worse: repeat.
    while True:
        worse = _worse_triangles(part, (faces, bary), (new_faces, new_bary), triangles,
                                 options.poor_angle_deg)
        undo = np.zeros(k, bool)
        undo[triangles[worse].ravel()] = True
        undo &= (new_faces != faces) | (new_bary != bary).any(axis=1)
        if not undo.any():
            return new_faces, new_bary
        new_faces[undo], new_bary[undo] = faces[undo], bary[undo]


def _worse_triangles(part, old, new, triangles, poor_angle_deg: float) -> np.ndarray:
    """(t,) bool: triangles that fold or lose minimum angle going from ``old`` to ``new``
    vertex surface points (each a ``(faces, bary)`` pair)."""
    x0, x1 = surface_positions(part, *old), surface_positions(part, *new)
    f0 = facing(x0, triangles, part.face_normals[old[0]])
    f1 = facing(x1, triangles, part.face_normals[new[0]])
    a0 = triangle_angles_deg(x0[triangles]).min(axis=1)
    a1 = triangle_angles_deg(x1[triangles]).min(axis=1)
    was_fine = f0 > 0
    return was_fine & ((f1 <= 0) | (a1 < np.minimum(a0, poor_angle_deg)))

