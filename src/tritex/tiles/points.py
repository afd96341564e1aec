"""Feature points with attributes, and blue-noise sampling of them.

Point-based textures (Worley cells) place their feature points in three kinds of region: a
corner configuration shared by every tile around a vertex, a strip shared by the two tiles of an
edge, and each tile's own interior (see :mod:`tritex.tiles.worley` for the rules that keep
them apart).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._numba import njit


@dataclass(frozen=True)
class Features:
    """Feature points and their attributes.

    Attributes
    ----------
    xy : (k, 2) float64
        Positions.
    value : (k,) float64
        A random scalar per point in [0, 1) (a cell's shade); does not turn with the frame.
    """

    xy: np.ndarray
    value: np.ndarray

    @staticmethod
    def empty() -> Features:
        return Features(np.zeros((0, 2)), np.zeros(0))

    def __len__(self) -> int:
        return len(self.xy)

    def transformed(self, a, b) -> Features:
        """The points mapped by ``p -> a @ p + b`` ((2, 2) and (2,) float)."""
        return Features(self.xy @ np.asarray(a).T + np.asarray(b), self.value)

    def subset(self, keep) -> Features:
        """The points where ``keep`` ((k,) bool) is true."""
        return Features(self.xy[keep], self.value[keep])

    @staticmethod
    def concat(parts) -> Features:
        parts = [p for p in parts if len(p)]
        if not parts:
            return Features.empty()
        return Features(np.concatenate([p.xy for p in parts]),
                        np.concatenate([p.value for p in parts]))


def dart_throw(candidates, seeds, r_min: float, copies=None, *, seed_radius=None,
               copy_radius=None) -> np.ndarray:
    """Accept candidates in order, each at least ``r_min`` from every accepted point and seed.

    Parameters
    ----------
    candidates : (m, 2) float
        Random candidate positions (uniform over the region: the result is Poisson-disk).
    seeds : (s, 2) float
        Points already placed, which candidates must keep clear of but which are not returned.
    r_min : float
        Minimum distance.
    copies : (c, 2, 3) float, optional
        Rigid affine maps ``p -> M[:, :2] @ p + M[:, 2]`` (identity excluded, closed under
        inverses) laying a copy of the set beside itself: each accepted candidate also inserts
        its images, and keeps its distance from every point and image placed so far and from
        its own images. The set together with any one of its copies is then blue noise.
    seed_radius : (s,) float, optional
        Distance to keep from each seed instead of ``r_min``.
    copy_radius : float, optional
        Distance to keep from images instead of ``r_min`` (a copy that may or may not be there
        can be held to a looser spacing).

    Returns
    -------
    (m,) bool
        Accepted candidates (their images are implied).
    """
    cand = np.ascontiguousarray(candidates, dtype=np.float64).reshape(-1, 2)
    seeds = np.ascontiguousarray(seeds, dtype=np.float64).reshape(-1, 2)
    maps = np.zeros((0, 2, 3)) if copies is None else np.asarray(copies, dtype=np.float64)
    identity = np.array([[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]])
    maps = np.ascontiguousarray(np.concatenate([identity, maps.reshape(-1, 2, 3)]))
    seed_r = np.full(len(seeds), float(r_min)) if seed_radius is None else seed_radius
    copy_r = float(r_min if copy_radius is None else copy_radius)
    return njit(_dart_throw)(cand, seeds, np.ascontiguousarray(seed_r, dtype=np.float64),
                             float(r_min), copy_r, maps)


def images(points, copies) -> np.ndarray:
    """(c, k, 2) float64 images of ``points`` ((k, 2)) under each map of ``copies``."""
    m = np.asarray(copies, dtype=np.float64).reshape(-1, 2, 3)
    return np.einsum("cij,kj->cki", m[:, :, :2], points) + m[:, None, :, 2]


def _dart_throw(cand, seeds, seed_r, r_min, copy_r, maps):
    m, s, c = cand.shape[0], seeds.shape[0], maps.shape[0]
    pts = np.zeros((s + c * m, 2))
    rad2 = np.zeros(s + c * m)
    pts[:s] = seeds
    rad2[:s] = seed_r**2
    n = s
    ok = np.zeros(m, dtype=np.bool_)
    img = np.zeros((c, 2))
    for i in range(m):
        for k in range(c):
            img[k, 0] = maps[k, 0, 0] * cand[i, 0] + maps[k, 0, 1] * cand[i, 1] + maps[k, 0, 2]
            img[k, 1] = maps[k, 1, 0] * cand[i, 0] + maps[k, 1, 1] * cand[i, 1] + maps[k, 1, 2]
        # The maps are rigid and closed under inverses, so checking the candidate alone
        # against every point and image placed so far, and against its own images, keeps each
        # (set, copy) pair blue noise.
        good = True
        for k in range(1, c):
            if (img[k, 0] - img[0, 0]) ** 2 + (img[k, 1] - img[0, 1]) ** 2 < copy_r**2:
                good = False
        for j in range(n):
            if not good:
                break
            if (pts[j, 0] - img[0, 0]) ** 2 + (pts[j, 1] - img[0, 1]) ** 2 < rad2[j]:
                good = False
        if not good:
            continue
        ok[i] = True
        for k in range(c):
            pts[n] = img[k]
            rad2[n] = r_min**2 if k == 0 else copy_r**2
            n += 1
    return ok


def kth_distance(points, queries, k: int) -> np.ndarray:
    """Distance from each query to its ``k``-th nearest point (inf if fewer than k points).

    Parameters
    ----------
    points : (p, 2) float
    queries : (q, 2) float
    k : int
        1 for the nearest.

    Returns
    -------
    (q,) float64
    """
    from scipy.spatial import cKDTree

    if len(points) < k:
        return np.full(len(queries), np.inf)
    d, _ = cKDTree(points).query(queries, k=[k])
    return d[:, 0]


def keep_out(points, band, reach, margin: float) -> np.ndarray:
    """Which points lie inside the reach of a band: ``|q - p| < reach(p) + margin`` for some p.

    Parameters
    ----------
    points : (q, 2) float
    band : (b, 2) float
        Samples of the band.
    reach : (b,) float
        Radius each band sample depends on (its k-th nearest shared point).
    margin : float
        Added to every reach: covers the gaps between band samples.

    Returns
    -------
    (q,) bool
    """
    from scipy.spatial import cKDTree

    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    hit = np.zeros(len(points), dtype=bool)
    if not len(points) or not len(band):
        return hit
    big = float(np.max(reach, initial=0.0)) + margin
    pairs = cKDTree(points).sparse_distance_matrix(cKDTree(band), big, output_type="ndarray")
    close = pairs["v"] < reach[pairs["j"]] + margin
    hit[pairs["i"][close]] = True
    # The sparse matrix leaves out zero distances: a point on a sample is inside its reach.
    hit |= cKDTree(band).query(points, k=1)[0] == 0.0
    return hit
