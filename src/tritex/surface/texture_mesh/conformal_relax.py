"""Make texture triangles closer to equilateral: tangential Gauss-Seidel relaxation of the
conformal (MIPS) energy of each triangle's affine map onto the equilateral tile.

A triangle with squared side lengths summing to ``S`` and twice-area ``d`` has MIPS energy
``S / (sqrt(3) d)`` = ``K + 1/K`` of its map onto the equilateral triangle, where ``K`` is the
conformal distortion sigma1 / sigma2 of that map (2 when equilateral). Moved within the tangent
plane of its star, a vertex changes ``S`` quadratically and ``d`` linearly, so the energy of its
star is a sum of quadratic-over-linear terms: convex where every triangle keeps positive area.
Each free vertex takes a few damped Newton steps on its star, with backtracking that keeps every
star triangle's area above a fraction of what it was; the moved vertices are then put back
exactly on the input surface (closest points).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ...mesh.closest import closest_surface_points
from ...mesh.surface_point import surface_positions
from ...mesh.topology import grouped
from ...metrics.texture_mesh_quality import facing
from .draft import Draft
from .options import RelaxOptions


def relax_conformal(draft: Draft, sweeps: int, held: np.ndarray | None = None,
                    options: RelaxOptions = RelaxOptions()) -> Draft:
    """Relax free texture vertices towards equilateral triangles, on the surface.

    Parameters
    ----------
    draft : Draft
    sweeps : int
        Gauss-Seidel sweeps over the free vertices, each followed by a projection onto the
        surface.
    held : (k,) bool, optional
        Vertices that do not move (default the boundary vertices).
    options : RelaxOptions
        The Newton steps, their backtracking and the area floor.

    Returns
    -------
    Draft
        The relaxed vertices; a move is undone where it would turn a triangle against the
        surface.
    """
    part, faces, bary, triangles = draft.part, draft.host_face, draft.bary, draft.triangles
    start, star = vertex_stars(triangles, len(faces))
    free = ~(draft.on_boundary if held is None else held)
    new_faces, new_bary = faces.copy(), bary.copy()
    for _ in range(sweeps):
        moved = _sweep_kernel(surface_positions(part, new_faces, new_bary), triangles, start,
                              star, free, options.area_floor, options.newton_steps,
                              options.backtracks)
        new_faces[free], new_bary[free], _ = closest_surface_points(part, moved[free])
    return draft.moved(*undo_folds(part, (faces, bary), (new_faces, new_bary), triangles))


def vertex_stars(triangles: np.ndarray, k: int):
    """Triangles around each vertex, as CSR arrays.

    Parameters
    ----------
    triangles : (t, 3) int64
    k : int
        Number of vertices.

    Returns
    -------
    start : (k + 1,) int64
        The star of vertex ``v`` is ``star[start[v]:start[v + 1]]``.
    star : (3t,) int64
        ``3 * triangle + corner`` of each incidence, grouped by vertex.
    """
    return grouped(triangles.ravel(), k)


def undo_folds(part, old, new, triangles):
    """Undo the moves of vertices of triangles that the moves turned against the surface, or
    further against it, until none is left (undoing one vertex can fold a triangle of a
    neighbour that moved).

    Parameters
    ----------
    part : Mesh
    old, new : tuple
        ``(faces, bary)`` before and after the moves: (k,) int64 and (k, 3) float64.
    triangles : (t, 3) int64

    Returns
    -------
    faces, bary
        ``new`` with the undone moves back at ``old``.
    """
    faces, bary = old
    new_faces, new_bary = new
    changed = (new_faces != faces) | (new_bary != bary).any(axis=1)
    # only triangles with a moved corner can get worse
    near = triangles[changed[triangles].any(axis=1)]
    f0 = facing(surface_positions(part, faces, bary), near, part.face_normals[faces])
    while True:
        x1 = surface_positions(part, new_faces, new_bary)
        f1 = facing(x1, near, part.face_normals[new_faces])
        undo = np.zeros(len(faces), bool)
        undo[near[(f1 <= 0) & (f1 < f0)].ravel()] = True
        undo &= changed
        if not undo.any():
            return new_faces, new_bary
        new_faces[undo], new_bary[undo] = faces[undo], bary[undo]
        changed &= ~undo


@njit(cache=True)
def _sweep_kernel(x, triangles, start, star, free, floor_frac, newton_steps, backtracks):
    """One Gauss-Seidel sweep in place over ``x`` (k, 3); returns ``x``.

    Each free vertex's star is laid in its tangent plane (``q``: the other two corners of each
    star triangle, counter-clockwise, relative to the vertex) and the vertex takes up to
    ``newton_steps`` Newton steps on the star's energy, each halved at most ``backtracks`` times
    until the energy falls and every twice-area stays above ``floor_frac`` of its start.
    """
    most = 0
    for v in range(len(x)):
        most = max(most, start[v + 1] - start[v])
    rel = np.zeros((most, 2, 3))  # the star's other two corners, relative to the vertex
    q, floor, basis = np.zeros((most, 4)), np.zeros(most), np.zeros((3, 3))
    for v in range(len(x)):
        m = start[v + 1] - start[v]
        if not free[v] or m == 0:
            continue
        for i in range(m):
            t, c = divmod(star[start[v] + i], 3)
            for j in range(3):
                rel[i, 0, j] = x[triangles[t, (c + 1) % 3], j] - x[v, j]
                rel[i, 1, j] = x[triangles[t, (c + 2) % 3], j] - x[v, j]
        if not _tangent_basis(rel[:m], basis):
            continue
        for i in range(m):
            for k in range(2):
                q[i, 2 * k] = rel[i, k, 0] * basis[0, 0] + rel[i, k, 1] * basis[0, 1] \
                    + rel[i, k, 2] * basis[0, 2]
                q[i, 2 * k + 1] = rel[i, k, 0] * basis[1, 0] + rel[i, k, 1] * basis[1, 1] \
                    + rel[i, k, 2] * basis[1, 2]
            floor[i] = floor_frac * (q[i, 0] * q[i, 3] - q[i, 1] * q[i, 2])
        px, py = star_newton(q[:m], floor[:m], newton_steps, backtracks)
        for j in range(3):
            x[v, j] += px * basis[0, j] + py * basis[1, j]
    return x


@njit(cache=True)
def _tangent_basis(rel, basis):
    """Fill ``basis`` (3, 3) with two tangent directions and the normal of a star whose
    corners are ``rel`` (m, 2, 3), the normal being its area-weighted one; False if the
    star has no area."""
    nx = ny = nz = 0.0
    for i in range(len(rel)):
        a, b = rel[i, 0], rel[i, 1]
        nx += a[1] * b[2] - a[2] * b[1]
        ny += a[2] * b[0] - a[0] * b[2]
        nz += a[0] * b[1] - a[1] * b[0]
    nn = np.sqrt(nx * nx + ny * ny + nz * nz)
    if nn == 0.0:
        return False
    nx, ny, nz = nx / nn, ny / nn, nz / nn
    if abs(nx) < 0.9:  # e1 = n x (1, 0, 0)
        ex, ey, ez = 0.0, nz, -ny
    else:  # e1 = (0, 1, 0) x n
        ex, ey, ez = nz, 0.0, -nx
    ne = np.sqrt(ex * ex + ey * ey + ez * ez)
    ex, ey, ez = ex / ne, ey / ne, ez / ne
    basis[0, 0], basis[0, 1], basis[0, 2] = ex, ey, ez
    basis[1, 0], basis[1, 1], basis[1, 2] = ny * ez - nz * ey, nz * ex - nx * ez, nx * ey - ny * ex
    basis[2, 0], basis[2, 1], basis[2, 2] = nx, ny, nz
    return True


def tangent_frames(normals: np.ndarray):
    """Two tangent directions per unit normal, the same as ``_tangent_basis`` builds.

    Parameters
    ----------
    normals : (k, 3) float64
        Unit normals.

    Returns
    -------
    e1, e2 : (k, 3) float64
        Unit and orthogonal, with ``(e1, e2, normal)`` right-handed.
    """
    n = normals
    zero = np.zeros(len(n))
    e1 = np.where((np.abs(n[:, 0]) < 0.9)[:, None],  # n x (1, 0, 0), else (0, 1, 0) x n
                  np.stack([zero, n[:, 2], -n[:, 1]], axis=1),
                  np.stack([n[:, 2], zero, -n[:, 0]], axis=1))
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    return e1, np.cross(n, e1)


@njit(cache=True)
def star_newton(q, floor, newton_steps, backtracks):
    """Centre ``(px, py)`` of the star ``q`` (m, 4) minimising its MIPS energy, from the
    origin: Newton steps, each halved until the energy falls with every twice-area above its
    ``floor`` (m,)."""
    px = py = sx = sy = 0.0
    gx = gy = hxx = hxy = hyy = 0.0
    best, steps, halvings = np.inf, 0, 0
    while steps <= newton_steps and halvings < backtracks:
        tx, ty = px + sx, py + sy
        e, ax, ay, bxx, bxy, byy = _star_terms(q, floor, tx, ty)
        if not e < best:
            if steps == 0:  # the start is already out of bounds: stay
                break
            sx, sy, halvings = 0.5 * sx, 0.5 * sy, halvings + 1
            continue
        px, py, best, steps, halvings = tx, ty, e, steps + 1, 0
        gx, gy, hxx, hxy, hyy = ax, ay, bxx, bxy, byy
        det = hxx * hyy - hxy * hxy
        if det <= 0.0:
            break
        sx, sy = -(hyy * gx - hxy * gy) / det, -(hxx * gy - hxy * gx) / det
    return px, py


@njit(cache=True)
def _star_terms(q, floor, px, py):
    """MIPS energy (up to the factor sqrt 3) of the star ``q`` with its centre at ``(px, py)``,
    its gradient and Hessian ``(e, gx, gy, hxx, hxy, hyy)``; ``e`` is inf once a triangle's
    twice-area is at its floor."""
    e = gx = gy = hxx = hxy = hyy = 0.0
    for i in range(len(q)):
        ajx, ajy, akx, aky = q[i, 0] - px, q[i, 1] - py, q[i, 2] - px, q[i, 3] - py
        d = ajx * aky - ajy * akx
        if d <= floor[i]:
            return np.inf, 0.0, 0.0, 0.0, 0.0, 0.0
        wx, wy = q[i, 0] - q[i, 2], q[i, 1] - q[i, 3]
        s = ajx * ajx + ajy * ajy + akx * akx + aky * aky + wx * wx + wy * wy
        bx, by = wy, -wx  # gradient of d in p
        cx, cy = -2.0 * (ajx + akx), -2.0 * (ajy + aky)  # gradient of s in p
        d2, d3 = d * d, d * d * d
        e += s / d
        gx += cx / d - s * bx / d2
        gy += cy / d - s * by / d2
        hxx += 4.0 / d - 2.0 * cx * bx / d2 + 2.0 * s * bx * bx / d3
        hxy += -(cx * by + bx * cy) / d2 + 2.0 * s * bx * by / d3
        hyy += 4.0 / d - 2.0 * cy * by / d2 + 2.0 * s * by * by / d3
    return e, gx, gy, hxx, hxy, hyy

def mips_energy(x: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(t,) float64 MIPS energy ``K + 1/K`` of each triangle's affine map onto the equilateral
    triangle (2 when equilateral, inf when degenerate).

    Parameters
    ----------
    x : (k, 3) float64
    triangles : (t, 3) int64
    """
    p = x[triangles]
    e = p[:, [1, 2, 0]] - p
    s = (e * e).sum(axis=(1, 2))
    d = np.linalg.norm(np.cross(e[:, 0], -e[:, 2]), axis=1)
    return s / np.maximum(np.sqrt(3.0) * d, 1e-300)
