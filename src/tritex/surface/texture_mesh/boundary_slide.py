"""Slide texture boundary vertices along the input's boundary loops, to the positions that make
their triangles closest to equilateral (the conformal relaxation's energy,
:func:`tritex.surface.texture_mesh.conformal_relax.mips_energy`, searched over a few positions)."""

from __future__ import annotations

import numpy as np

from ...mesh.closest import closest_surface_points
from ...mesh.surface_point import surface_positions
from .conformal_relax import undo_folds
from .draft import Draft
from .options import SlideOptions, TextureMeshOptions


def slide_boundary(draft: Draft, boundary, length: float,
                   options: TextureMeshOptions = TextureMeshOptions()) -> Draft:
    """Slide texture boundary vertices along the input's boundary polylines, each to the best
    of ``2 candidates + 1`` positions ``step x length`` apart (:class:`SlideOptions`) by the
    MIPS energy of its star.

    Vertices alternate in two (three on odd loops) sets along each texture loop, so that no
    two neighbours on a loop move at once; a position must keep every star triangle facing
    along the surface and above ``RelaxOptions.area_floor`` of its area.

    Parameters
    ----------
    draft : Draft
    boundary : tuple
        ``(loops, path)``: the texture mesh's boundary loops (list of (n,) int64) and the
        input's, a :class:`BoundaryPath`.
    length : float
        Target edge length ``L``.
    options : TextureMeshOptions
        Its ``slides`` and the relaxation's ``area_floor``.

    Returns
    -------
    Draft
        Boundary vertices moved along the input boundary.
    """
    part, faces, bary, triangles = draft.part, draft.host_face, draft.bary, draft.triangles
    loops, path = boundary
    o = options.slides
    for phase in range(3):
        x = surface_positions(part, faces, bary)
        pick = [_phase_of(len(lp)) == phase for lp in loops]
        movers = np.concatenate([lp[k] for lp, k in zip(loops, pick, strict=True)])
        if len(movers) == 0:
            continue
        ends = np.concatenate([np.stack([np.roll(lp, 1)[k], np.roll(lp, -1)[k]], 1)
                               for lp, k in zip(loops, pick, strict=True)])
        seg, along = path.locate(x[movers])
        offsets = o.step * length * np.arange(-o.candidates, o.candidates + 1)
        cand = path.points(seg[:, None], along[:, None] + offsets[None, :])  # (b, c, 3)
        # A boundary edge stays within edge_range x L, or gets no further out of it.
        now = np.linalg.norm(x[ends] - x[movers, None], axis=2)[:, None]
        lo, hi = (r * length for r in o.edge_range)
        edge = np.linalg.norm(cand[:, :, None] - x[ends][:, None], axis=3)
        keeps = ((edge >= np.minimum(now, lo)) & (edge <= np.maximum(now, hi))).all(axis=2)
        # Along outlines, nor may the boundary between it and a neighbour bulge away from their
        # edge more than max_arc_ratio (or than it does): slides cut tips off otherwise.
        # Holes are exempt: held there, small holes no longer tiled (docs/decisions.md).
        end_seg, end_along = path.locate(x[ends].reshape(-1, 3))
        arc = path.arc_between(seg[:, None, None], along[:, None, None] + offsets[None, :, None],
                               end_seg.reshape(-1, 1, 2), end_along.reshape(-1, 1, 2))
        ratio = arc / np.maximum(edge, 1e-300)
        mid = ratio[:, o.candidates][:, None]
        bulges = (ratio > np.maximum(mid, o.max_arc_ratio)).any(axis=2)
        keeps &= ~bulges | path.on_hole[seg][:, None]
        best = _best_candidates(x, triangles, movers, cand, part.face_normals[faces], keeps,
                                options.relax.area_floor)
        f2, b2, _ = closest_surface_points(part, cand[np.arange(len(movers)), best])
        new_faces, new_bary = faces.copy(), bary.copy()
        new_faces[movers], new_bary[movers] = f2, b2
        faces, bary = undo_folds(part, (faces, bary), (new_faces, new_bary), triangles)
    return draft.moved(faces, bary)


def _phase_of(n: int) -> np.ndarray:
    """(n,) int64 set of each vertex of a loop of ``n``: alternating 0, 1, the last 2 if odd."""
    phase = np.arange(n) % 2
    if n % 2:
        phase[-1] = 2
    return phase


def _best_candidates(x, triangles, movers, cand, up, keeps, area_floor):
    """(b,) int64 index of the candidate position (b, c, 3) of each mover giving its star the
    least MIPS energy among those ``keeps`` (b, c) allows; the current position (the middle
    one) where no other is allowed."""
    slot = -np.ones(len(x), np.int64)
    slot[movers] = np.arange(len(movers))
    tri, corner = np.nonzero(slot[triangles] >= 0)
    owner = slot[triangles[tri, corner]]
    ref = up[triangles[tri]].sum(axis=1)
    ref /= np.maximum(np.linalg.norm(ref, axis=1, keepdims=True), 1e-300)
    floor = area_floor * _twice_area(x[triangles[tri]], ref)
    energy = np.zeros(cand.shape[:2])
    allowed = keeps.copy()
    for c in range(cand.shape[1]):
        y = x[triangles[tri]]
        y[np.arange(len(tri)), corner] = cand[owner, c]
        twice_area = _twice_area(y, ref)
        e = y[:, [1, 2, 0]] - y
        s = (e * e).sum(axis=(1, 2))
        np.add.at(energy[:, c], owner, s / np.maximum(np.sqrt(3.0) * twice_area, 1e-300))
        np.logical_and.at(allowed[:, c], owner, twice_area > floor)
    allowed[:, cand.shape[1] // 2] = True
    return np.argmin(np.where(allowed, energy, np.inf), axis=1)


def _twice_area(y, ref):
    """(n,) twice the area of triangles ``y`` (n, 3, 3) signed along unit normals ``ref``."""
    return np.einsum("ij,ij->i", np.cross(y[:, 1] - y[:, 0], y[:, 2] - y[:, 0]), ref)


class BoundaryPath:
    """The input's boundary loops as one list of segments, with arc-length positions; ``holes``
    (loops,) bool, given, marks the loops that are holes (the surface outside them); ``options``
    bound the search of :meth:`locate` and the walk of :meth:`points`."""

    def __init__(self, part, holes=None, options: SlideOptions = SlideOptions()):
        from scipy.spatial import cKDTree

        loops = part.boundary_loops
        v = part.vertices
        self.a = np.concatenate([v[lp] for lp in loops])
        self.b = np.concatenate([v[np.roll(lp, -1)] for lp in loops])
        sizes = np.array([len(lp) for lp in loops])
        self.first = np.repeat(np.cumsum(sizes) - sizes, sizes)  # first segment of its loop
        self.size = np.repeat(sizes, sizes)
        self.seg_len = np.linalg.norm(self.b - self.a, axis=1)
        starts = np.cumsum(self.seg_len) - self.seg_len
        self.seg_arc = starts - starts[self.first]  # arc length from its loop's first vertex
        self.loop_len = np.repeat(np.add.reduceat(self.seg_len, np.cumsum(sizes) - sizes), sizes)
        self.on_hole = np.repeat(np.zeros(len(loops), bool) if holes is None else holes, sizes)
        self.tree = cKDTree(self.a)
        self.options = options

    def arc_between(self, seg0, along0, seg1, along1):
        """Arc length along their loop between positions ``(seg0, along0)`` and ``(seg1,
        along1)`` (broadcast together, on one loop), the shorter way round."""
        d = np.abs(self.seg_arc[seg0] + along0 - self.seg_arc[seg1] - along1) % self.loop_len[seg0]
        return np.minimum(d, self.loop_len[seg0] - d)

    def locate(self, p):
        """Segment (b,) int64 and arc length along it (b,) of points ``p`` (b, 3) on the
        boundary: the nearest of the segments starting or ending at a nearby loop vertex."""
        k = min(self.options.nearest, len(self.a))
        _, near = self.tree.query(p, k=k)
        near = near.reshape(len(p), -1)
        prev = self.first[near] + (near - self.first[near] - 1) % self.size[near]
        segs = np.concatenate([near, prev], axis=1)
        ab = self.b[segs] - self.a[segs]
        w = np.einsum("ijk,ijk->ij", p[:, None] - self.a[segs], ab)
        w = np.clip(w / np.maximum((ab * ab).sum(-1), 1e-300), 0.0, 1.0)
        d = np.linalg.norm(self.a[segs] + w[..., None] * ab - p[:, None], axis=2)
        pick = np.argmin(d, axis=1)
        rows = np.arange(len(p))
        seg = segs[rows, pick]
        return seg, w[rows, pick] * self.seg_len[seg]

    def points(self, seg, along):
        """Points at arc length ``along`` from the start of segment ``seg`` (broadcast
        together), walking on along the segment's loop (either way)."""
        seg, along = np.broadcast_arrays(seg, along)
        seg, along = seg.copy(), along.copy()
        for _ in range(self.options.max_segments):
            back = along < 0
            fwd = along > self.seg_len[seg]
            if not (back.any() or fwd.any()):
                break
            nxt = self.first[seg] + (seg - self.first[seg] + 1) % self.size[seg]
            prv = self.first[seg] + (seg - self.first[seg] - 1) % self.size[seg]
            along = np.where(fwd, along - self.seg_len[seg], along)
            seg = np.where(fwd, nxt, seg)
            seg = np.where(back, prv, seg)
            along = np.where(back, along + self.seg_len[seg], along)
        w = np.clip(along / np.maximum(self.seg_len[seg], 1e-300), 0.0, 1.0)[..., None]
        return (1 - w) * self.a[seg] + w * self.b[seg]
