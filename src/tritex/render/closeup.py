"""A close-up camera: a flat-ish, fully covered part of the surface seen straight on at about one
atlas texel per screen pixel, so that a render shows what the texture looks like, not a tint."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..metrics.distortion import weighted_percentile

# How many surface points are tried as the close-up's centre (a seeded, area-weighted draw).
CLOSEUP_CANDIDATES = 256
# The view's region may not be wider than this fraction of the object's bounding radius (a small
# object or a coarse atlas is then seen magnified rather than with the whole object in view).
CLOSEUP_MAX_RADIUS = 0.3
# The projected area of the surface within the view's circle over the circle's: under this the
# view would show background.
CLOSEUP_MIN_COVER = 0.9


@dataclass(frozen=True)
class Closeup:
    """Where the close-up looks.

    Attributes
    ----------
    centre : (3,) float64
        The surface point at the middle of the view.
    normal : (3,) float64
        Unit direction from the surface towards the camera (the region's mean normal).
    half_width : float
        Half the view's width, in mesh units.
    texels_per_pixel : float
        Atlas texels per screen pixel at the region's median texel density (1 unless the
        object is too small for the view).
    flatness : float
        Length of the region's area-weighted mean unit normal, in [0, 1] (1: a plane).
    """

    centre: np.ndarray
    normal: np.ndarray
    half_width: float
    texels_per_pixel: float
    flatness: float


def texel_density(tm) -> float:
    """Area-weighted median of atlas texels per mesh unit (linear) over the faces of ``tm``.

    Parameters
    ----------
    tm : TexturedMesh
        ``positions`` (n, 3) float, ``uv`` (n, 2) float, ``triangles`` (m, 3) int and ``atlas``
        (h, w, 3) uint8.

    Returns
    -------
    float
    """
    faces = _Faces.of(tm)
    return weighted_percentile(faces.density, faces.area, 50)


@dataclass(frozen=True)
class _Faces:
    """The faces of positive area: (k,) area, (k, 3) unit normal, (k, 3) centroid, (k,) texels
    per unit length."""

    area: np.ndarray
    normal: np.ndarray
    centroid: np.ndarray
    density: np.ndarray

    @staticmethod
    def of(tm) -> _Faces:
        h, w = tm.atlas.shape[:2]
        p = tm.positions[tm.triangles]
        q = tm.uv[tm.triangles] * np.array([w, h], np.float64)
        cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        area = 0.5 * np.linalg.norm(cross, axis=1)
        e1, e2 = q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]
        texels = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
        ok = (area > 0) & (texels > 0)
        return _Faces(area=area[ok], normal=cross[ok] / (2.0 * area[ok, None]),
                      centroid=p[ok].mean(axis=1), density=np.sqrt(texels[ok] / area[ok]))


def closeup_view(tm, size: int) -> Closeup:
    """The flattest fully covered region of ``tm`` that a ``size``-pixel view shows at one
    atlas texel per pixel.

    Parameters
    ----------
    tm : TexturedMesh
    size : int
        Pixel width of the square view.

    Returns
    -------
    Closeup
    """
    from scipy.spatial import cKDTree

    faces = _Faces.of(tm)
    bound = float(np.linalg.norm(tm.positions - tm.positions.mean(axis=0), axis=1).max())
    widest = CLOSEUP_MAX_RADIUS * bound / np.sqrt(2.0)
    half = min(0.5 * size / weighted_percentile(faces.density, faces.area, 50), widest)
    radius = half * np.sqrt(2.0)  # the circle round the square view
    rng = np.random.default_rng(0)
    picks = rng.choice(len(faces.area), size=min(CLOSEUP_CANDIDATES, len(faces.area)),
                       replace=False, p=faces.area / faces.area.sum())
    tree = cKDTree(faces.centroid)
    best = None
    for pick, near in zip(picks, tree.query_ball_point(faces.centroid[picks], radius),
                          strict=True):
        weighted = (faces.area[near, None] * faces.normal[near]).sum(axis=0)
        flat = float(np.linalg.norm(weighted) / faces.area[near].sum())
        cover = float(np.linalg.norm(weighted) / (np.pi * radius * radius))
        score = (min(cover, CLOSEUP_MIN_COVER), flat)
        if best is None or score > best[0]:
            best = (score, pick, weighted / max(np.linalg.norm(weighted), 1e-300), flat, near)
    _, pick, direction, flat, near = best
    # One texel per pixel where the view looks, not on average over the object.
    density = weighted_percentile(faces.density[near], faces.area[near], 50)
    half = min(0.5 * size / density, widest)
    return Closeup(centre=faces.centroid[pick], normal=direction, half_width=half,
                   texels_per_pixel=2.0 * half * density / size, flatness=flat)


def closeup_camera(view: Closeup) -> tuple[np.ndarray, np.ndarray]:
    """(4, 4) orthographic view-projection looking at ``view.centre`` along ``-view.normal``,
    and the light direction (a headlight from slightly above left, so the region is well lit).

    Depth is clipped to the view's circle round the centre, so farther parts of the object
    never hide the region.
    """
    f = -view.normal
    up = np.array([0.0, 1.0, 0.0]) if abs(f[1]) < 0.9 else np.array([0.0, 0.0, -1.0])
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    depth = view.half_width * np.sqrt(2.0)
    mat = np.eye(4)
    mat[0, :3], mat[1, :3], mat[2, :3] = r, u, -f
    mat[:3, 3] = -mat[:3, :3] @ view.centre
    s = 1.0 / view.half_width
    proj = np.diag([s, s, -1.0 / depth, 1.0])
    light = -f + 0.25 * (u - r)
    return proj @ mat, light / np.linalg.norm(light)
