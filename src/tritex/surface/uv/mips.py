"""Every patch's UVs refined by the MIPS energy (Hormann & Greiner 2000), point by point, the
shared sides gliding along their tile edges.

The mean-value map (``uv_harmonic``) is as distorted as a patch's flat triangle once its
sides are fixed, the sides' parameters (``uv_sides``) are the mean of two patches' separate
least-squares conformal maps, and the free sides' LSCM (``uv_free_side``) minimises the squared
conformal residual, which weighs a face by its area times ``(s1 - s2)^2``: strongly stretched
faces at a boundary kink (slit ends, toe tips) cost it little, and
they are the tail that the conformal p95 measures. MIPS weighs each face by its area times
``s1 / s2 + s2 / s1``, the distortion measure itself plus its inverse, and grows without bound
as a UV triangle degenerates, so lowering it never flips a face.

It is minimised by Gauss-Seidel Newton over units: an interior point or a free-side point (its
own two coordinates, kept inside the tile: the atlas holds no texels beyond a tile's edges),
or a shared side's inner point, whose one parameter both its patches read (``s`` and
``1 - s``), so that it glides along the tile edge in each and the seam stays exact. Each unit
takes one Newton step per sweep on the energy of the faces around its points (an exact
gradient and Hessian of a sum of quadratic-over-linear terms, convex where the UV area is
positive), halved until the energy falls and every face keeps at least ``MIPS_AREA_FLOOR`` of
its area at the start of the sweep. Corners never move.

It runs once, on the tiling that the repair, tip and relaxation rounds kept: they compare the
maps before it, so the texture mesh and the cut are what they were, and the cost is paid once.
Only patches with a face distorted above ``MIPS_PATCH_ACTIVE`` (1.5, the figure's bar) are set
up at all: every patch gives slightly lower figures for several times the time. Most of the
gain is the sides' glide (docs/decisions.md, MIPS).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numba import njit

from ... import tolerances as tol
from ...mesh.topology import csr_row_ids, grouped, index_of
from ...metrics.distortion import face_distortion
from ..cut.patch_mesh import PatchMesh
from .boundary import TILE_CORNERS, SideParameters, side_point_uv, side_points
from .free_side import free_side_points, uv_face_defects
from .options import MipsOptions


def mips_points(positions: np.ndarray, corner: np.ndarray, points: np.ndarray,
                free: np.ndarray, glides=None, options: MipsOptions = MipsOptions()) -> tuple:
    """Tile-space points moved to lower the MIPS energy.

    Parameters
    ----------
    positions : (f, 3, 3) float64
        3D corners of each face.
    corner : (f, 3) int64
        Point of each face corner; every face counter-clockwise in ``points`` (positive area).
    points : (n, 2) float64
        Tile-space UV of each point, at the start.
    free : (n,) bool
        Points that move on their own, anywhere inside the tile.
    glides : tuple, optional
        ``(ptr, point, direction)``: groups of points that move together, glide ``g`` being
        points ``point[ptr[g]:ptr[g + 1]]`` (k,) int64, each by the same multiple of its
        ``direction`` (k, 2) float64 (a shared side's point as its two patches see it). Points
        in neither stay exactly where they are.
    options : MipsOptions
        At most ``sweeps`` Gauss-Seidel sweeps, fewer once a sweep lowers the energy by under
        ``sweep_gain`` of it; the steps' backtracking, area floor and activity bar.

    Returns
    -------
    points : (n, 2) float64
        Every face still counter-clockwise, every free point inside the tile.
    shift : (g,) float64
        How far each glide moved, in multiples of its directions.
    """
    p = np.asarray(positions, np.float64)
    cot = np.zeros((len(p), 3))
    for i in range(3):
        a, b = p[:, (i + 1) % 3] - p[:, i], p[:, (i + 2) % 3] - p[:, i]
        cot[:, i] = np.einsum("ij,ij->i", a, b) / np.linalg.norm(np.cross(a, b), axis=1)
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    ptr, order = grouped(corner.ravel(), len(points))
    alone = np.flatnonzero(free)
    if glides is None:
        glides = (np.zeros(1, np.int64), np.zeros(0, np.int64), np.zeros((0, 2)))
    g_ptr, g_point, g_dir = glides
    # Units: each free point alone (two unknowns), then each glide (one).
    unit_ptr = np.r_[np.arange(len(alone) + 1), len(alone) + np.asarray(g_ptr[1:], np.int64)]
    unit_point = np.r_[alone, np.asarray(g_point, np.int64)]
    unit_dir = np.r_[np.zeros((len(alone), 2)), np.asarray(g_dir, np.float64).reshape(-1, 2)]
    out = np.array(points, np.float64, copy=True)
    shift = np.zeros(len(unit_ptr) - 1)
    mesh = (np.ascontiguousarray(corner, np.int64), ptr, order, area, cot)
    units = (unit_ptr, unit_point, unit_dir, len(alone))
    o = options
    settings = (o.sweeps, o.area_floor, o.backtracks, o.decrement, o.active + 1.0 / o.active,
                o.sweep_gain)
    _mips_kernel(out, shift, mesh, units, settings)
    return out, shift[len(alone):]


@njit(cache=True)
def _mips_kernel(uv, shift, mesh, units, settings):
    """Gauss-Seidel sweeps of Newton steps on the MIPS energy, each unit (a point alone, or a
    glide's points) in turn; ``uv`` and ``shift`` are updated in place.

    ``mesh`` is ``(corner, ptr, order, area, cot)``, ``units`` ``(unit_ptr, unit_point,
    unit_dir, n_alone)``, ``settings`` ``(sweeps, floor_fraction, backtracks, decrement, active,
    sweep_gain)``.
    """
    corner = mesh[0]
    unit_ptr = units[0]
    sweeps, floor_fraction, active, sweep_gain = settings[0], settings[1], settings[4], settings[5]
    floor = np.zeros(len(corner))
    energy = np.zeros(len(corner))  # per unit area: s1 / s2 + s2 / s1
    changed = np.ones(len(corner), np.bool_)  # a corner moved in the last sweep
    moved = np.zeros(len(uv), np.bool_)
    for _ in range(sweeps):
        total = _face_energies(uv, mesh, floor, energy, floor_fraction)
        gain = 0.0
        for u in range(len(unit_ptr) - 1):
            if _unit_due(u, units, mesh, energy, changed, active):
                gain += _newton_move(uv, shift, u, mesh, units, floor, settings, moved)
        if gain <= sweep_gain * total:
            break
        for f in range(len(corner)):
            changed[f] = moved[corner[f, 0]] or moved[corner[f, 1]] or moved[corner[f, 2]]
        moved[:] = False


@njit(cache=True)
def _face_energies(uv, mesh, floor, energy, floor_fraction):
    """Each face's energy per unit area and least doubled area (written into ``energy`` and
    ``floor``); returns the area-weighted total."""
    corner, area, cot = mesh[0], mesh[3], mesh[4]
    total = 0.0
    for f in range(len(corner)):
        a, b, c = corner[f, 0], corner[f, 1], corner[f, 2]
        a2 = (uv[b, 0] - uv[a, 0]) * (uv[c, 1] - uv[a, 1]) \
            - (uv[b, 1] - uv[a, 1]) * (uv[c, 0] - uv[a, 0])
        floor[f] = floor_fraction * a2
        n = 0.0
        for k in range(3):
            p, q = corner[f, (k + 1) % 3], corner[f, (k + 2) % 3]
            n += cot[f, k] * ((uv[p, 0] - uv[q, 0]) ** 2 + (uv[p, 1] - uv[q, 1]) ** 2)
        energy[f] = n / a2
        total += area[f] * energy[f]
    return total


@njit(cache=True)
def _unit_due(u, units, mesh, energy, changed, active):
    """Whether unit ``u`` moves: a distorted face round it, and something moved there since it
    last settled."""
    unit_ptr, unit_point = units[0], units[1]
    ptr, order = mesh[1], mesh[2]
    worst = 0.0
    stale = False
    for k in range(unit_ptr[u], unit_ptr[u + 1]):
        for i in range(ptr[unit_point[k]], ptr[unit_point[k] + 1]):
            worst = max(worst, energy[order[i] // 3])
            stale |= changed[order[i] // 3]
    return not (worst < active or not stale)


@njit(cache=True)
def _newton_move(uv, shift, u, mesh, units, floor, settings, moved):
    """One Newton step of unit ``u`` with backtracking: try 0 evaluates the stars where they
    are, with derivatives; the others at x + t d, d the Newton step (a point's own, or the
    glide's parameter), t halved each time. Returns the energy it saved (0 when it stays)."""
    backtracks, decrement = settings[2], settings[3]
    alone = u < units[3]
    e = g0 = g1 = h00 = h01 = h11 = d0 = d1 = 0.0
    t = 2.0
    for trial in range(backtracks + 1):
        t *= 0.5
        ok, en, q0, q1, r00, r01, r11 = _unit_energy(uv, u, t, (d0, d1), trial, mesh, units,
                                                     floor)
        if trial == 0:
            if not ok:
                return 0.0
            e = en
            g0, g1, h00, h01, h11 = q0, q1, r00, r01, r11
            if alone:
                det = h00 * h11 - h01 * h01
                if not (det > 0.0 and h00 > 0.0):
                    return 0.0
                d0 = -(h11 * g0 - h01 * g1) / det
                d1 = -(h00 * g1 - h01 * g0) / det
            else:
                if not h00 > 0.0:
                    return 0.0
                d0 = -g0 / h00
            # Newton's predicted decrease: below this, rounding decides.
            if -(g0 * d0 + g1 * d1) <= decrement * e:
                return 0.0
            t = 2.0
        elif ok and en < e:
            _step(uv, u, t, d0, d1, units, moved)
            shift[u] += t * d0
            return e - en
    return 0.0


@njit(cache=True)
def _step(uv, u, t, d0, d1, units, moved):
    """Move unit ``u``'s points by ``t`` times its step."""
    unit_ptr, unit_point, unit_dir = units[0], units[1], units[2]
    for k in range(unit_ptr[u], unit_ptr[u + 1]):
        p = unit_point[k]
        if u < units[3]:
            uv[p, 0] += t * d0
            uv[p, 1] += t * d1
        else:
            uv[p, 0] += t * d0 * unit_dir[k, 0]
            uv[p, 1] += t * d0 * unit_dir[k, 1]
        moved[p] = True


@njit(cache=True)
def _unit_energy(uv, u, t, d, trial, mesh, units, floor):
    """Unit ``u``'s star energy with its points at x + t d, whether every point stays inside
    the tile and every face above its floor, and (try 0) the gradient and Hessian: a point's
    own, or a glide's along its direction (a . g and a' H a)."""
    unit_ptr, unit_point, unit_dir = units[0], units[1], units[2]
    alone = u < units[3]
    h = np.sqrt(3.0) / 2.0
    ok = True
    en = g0 = g1 = h00 = h01 = h11 = 0.0
    for k in range(unit_ptr[u], unit_ptr[u + 1]):
        p = unit_point[k]
        if alone:
            y0, y1 = uv[p, 0] + t * d[0], uv[p, 1] + t * d[1]
            # Inside the tile: signed distances to the lines of its edges.
            if trial and (y1 < 0.0 or h * (1.0 - y0) - 0.5 * y1 < 0.0
                          or h * y0 - 0.5 * y1 < 0.0):
                ok = False
                break
        else:
            y0 = uv[p, 0] + t * d[0] * unit_dir[k, 0]
            y1 = uv[p, 1] + t * d[0] * unit_dir[k, 1]
        ok, en, q0, q1, r00, r01, r11 = _star_energy(uv, p, y0, y1, trial == 0, mesh, floor, en)
        if not ok:
            break
        if trial == 0:
            if alone:
                g0, g1, h00, h01, h11 = q0, q1, r00, r01, r11
            else:
                a0, a1 = unit_dir[k, 0], unit_dir[k, 1]
                g0 += a0 * q0 + a1 * q1
                h00 += a0 * a0 * r00 + 2 * a0 * a1 * r01 + a1 * a1 * r11
    return ok, en, g0, g1, h00, h01, h11


@njit(cache=True)
def _star_energy(uv, p, y0, y1, derivatives, mesh, floor, en):
    """``en`` plus the energy of point ``p``'s star with ``p`` at ``(y0, y1)``, whether every
    face stays above its floor, and (with ``derivatives``) the star's gradient and Hessian."""
    corner, ptr, order, area, cot = mesh
    q0 = q1 = r00 = r01 = r11 = 0.0
    for i in range(ptr[p], ptr[p + 1]):
        f, c = order[i] // 3, order[i] % 3
        q, r = corner[f, (c + 1) % 3], corner[f, (c + 2) % 3]
        wq, wr = cot[f, (c + 1) % 3], cot[f, (c + 2) % 3]  # edges y-r, y-q
        dq0, dq1 = y0 - uv[q, 0], y1 - uv[q, 1]
        dr0, dr1 = y0 - uv[r, 0], y1 - uv[r, 1]
        qr0, qr1 = uv[q, 0] - uv[r, 0], uv[q, 1] - uv[r, 1]
        a2 = dq0 * dr1 - dq1 * dr0  # doubled UV area, (q - y) x (r - y)
        if a2 <= floor[f]:
            return False, en, q0, q1, r00, r01, r11
        n = cot[f, c] * (qr0 * qr0 + qr1 * qr1) + \
            wq * (dr0 * dr0 + dr1 * dr1) + wr * (dq0 * dq0 + dq1 * dq1)
        w = area[f]  # w n / a2 = area x (s1 / s2 + s2 / s1)
        en += w * n / a2
        if derivatives:  # quadratic n over linear a2: exact derivatives
            ga, gb = qr1, -qr0  # gradient of a2
            n0, n1 = 2 * (wq * dr0 + wr * dq0), 2 * (wq * dr1 + wr * dq1)
            nn = 2 * (wq + wr)
            kk = 2 * n / a2 ** 3
            q0 += w * (n0 / a2 - n * ga / a2 ** 2)
            q1 += w * (n1 / a2 - n * gb / a2 ** 2)
            r00 += w * (nn / a2 - 2 * n0 * ga / a2 ** 2 + kk * ga * ga)
            r01 += w * (-(n0 * gb + n1 * ga) / a2 ** 2 + kk * ga * gb)
            r11 += w * (nn / a2 - 2 * n1 * gb / a2 ** 2 + kk * gb * gb)
    return True, en, q0, q1, r00, r01, r11


def mips_uv(mesh: PatchMesh, uv: np.ndarray, sides: SideParameters, free: np.ndarray,
            triangles: np.ndarray, triangle_edges: np.ndarray, edges: np.ndarray,
            options: MipsOptions = MipsOptions()) -> tuple:
    """The tiling's UVs refined by MIPS: interior points and free-side points move inside
    the tile, each shared side's points glide along their tile edges (both patches reading
    one new parameter), corners stay.

    Parameters
    ----------
    mesh : PatchMesh
        The cut surface and each face's patch.
    uv : (f, 3, 2) float64
        Per-corner tile-space UV, shared sides at the parameters of ``sides``.
    sides : SideParameters
    free : (t, 3) bool
        Patch sides on the input's boundary.
    triangles, triangle_edges : (t, 3) int64
        Texture triangles and the texture edge of each of their sides.
    edges : (e, 2) int64
        Texture edges.
    options : MipsOptions

    Returns
    -------
    uv : (f, 3, 2) float64
        Patches with no face distorted above ``options.patch_active``, and those with a flat face
        or a point outside the tile, are left as they were, and so are the sides they share.
    sides : SideParameters
        With the shared sides' new parameters (free sides keep theirs).
    """

    vertices, faces, face_patch = mesh.vertices, mesh.faces, mesh.face_patch
    # Only patches with a distorted face are refined (the others' faces are not even set up).
    hot = np.bincount(face_patch, face_distortion(vertices, faces, uv, 1.0).conformal
                      > options.patch_active, len(triangles)) > 0
    sub = np.flatnonzero(hot[face_patch])
    nv = len(vertices)
    key, corner = np.unique(face_patch[sub, None] * nv + faces[sub], return_inverse=True)
    corner = corner.reshape(-1, 3)
    points = np.zeros((len(key), 2))
    points[corner] = uv[sub]
    valid = _valid_patches(uv[sub], face_patch[sub], len(triangles))[key // nv]
    pts = side_points(sides, triangles, triangle_edges, edges, nv)
    at = index_of(key, pts.key, presorted=True)  # -1: a patch not refined
    moves = np.ones(len(key), bool)  # interior points, and the free sides' (corners too)
    moves[at[at >= 0]] = False
    freed = index_of(key, free_side_points(sides, free, triangle_edges, nv)[0], presorted=True)
    moves[freed[freed >= 0]] = True
    pair = _shared_side_pairs(pts, sides, free, triangle_edges, len(edges))
    pair = pair[(at[pair] >= 0).all(axis=1)]
    pair = pair[valid[at[pair]].all(axis=1)]
    c0 = TILE_CORNERS[pts.tile_edge[pair]]
    c1 = TILE_CORNERS[(pts.tile_edge[pair] + 1) % 3]
    direction = np.where(pts.forward[pair][..., None], c1 - c0, c0 - c1)
    glides = (2 * np.arange(len(pair) + 1), at[pair].ravel(), direction.reshape(-1, 2))
    points, shift = mips_points(vertices[faces[sub]], corner, points, moves & valid, glides,
                                options)
    s = sides.s.copy()
    s[pts.index[pair[:, 0]]] += shift
    sides = replace(sides, s=s)
    # Both patches read the side's points from its one parameter, bit for bit.
    points[at[pair]] = side_point_uv(sides, pts)[pair]
    out = uv.copy()
    out[sub] = points[corner]
    return out, sides


def _shared_side_pairs(pts, sides: SideParameters, free, triangle_edges, n_edges) -> np.ndarray:
    """(g, 2) int64 entries of :func:`~tritex.surface.uv.boundary.side_points` ``pts`` that
    are one inner point of a shared side as its two patches see it, one row per side node."""
    edge_free = np.zeros(n_edges, bool)
    edge_free[triangle_edges[free]] = True
    e = csr_row_ids(sides.ptr)[pts.index]
    inner = (pts.index > sides.ptr[e]) & (pts.index < sides.ptr[e + 1] - 1) & ~edge_free[e]
    at = np.flatnonzero(inner)
    return at[np.argsort(pts.index[at], kind="stable")].reshape(-1, 2)


def _valid_patches(uv, face_patch, n_patches) -> np.ndarray:
    """(t,) bool: patches whose faces all have tile-space area and corners in the tile."""
    flat, outside = uv_face_defects(uv)
    return np.bincount(face_patch, flat | (outside > tol.FREE_SIDE_OUTSIDE), n_patches) == 0
