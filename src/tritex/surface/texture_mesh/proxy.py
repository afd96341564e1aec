"""A coarser copy of a very fine component, for the remesher to start from.

Botsch-Kobbelt remeshing spends almost all of its time in its first pass over the input. A
texture mesh needs the input only to within a fraction of ``L``, so a component with
many more faces than ``PROXY_FACES_PER_TRIANGLE`` per texture triangle is first decimated to
that many; the remesh runs on the copy and its vertices are then projected onto the input
itself, like every texture vertex.

Decimation is by quadric edge collapses (``fast_simplification``, about three times faster than
libigl's shortest-edge collapses; docs/decisions.md, proxy). Quadric collapses do not
promise to keep the topology, so a closed copy that is not a closed, consistently oriented
manifold of the input's Euler characteristic is discarded for libigl's, which does keep it.

A component with boundary loops (a scan) is decimated with its loops held
(``preserve_border``: no collapse touches a loop vertex), so that they are resampled on the
input's own boundary polyline as before, and with its faces near the loops and on thin parts
kept as they are (:func:`_open_copy`); where those alone hold more than the copy's share of
faces (a coarse scale), the input is remeshed itself. A copy that does not have the input's
Euler characteristic and loops is dropped for the input.

The remesher splits only edges between two vertices that are neither on a boundary nor
features (gpytoolbox's ``split_edges_until_bound``), so a CAD part's few long faces, every vertex
of which is on its boundary, would come out as they went in (fans of slivers), and the denser
remesh of a thin part (whose rim it keeps) could have no face to remesh at all. So the source is
split, red-green, until no edge is longer than ``SOURCE_MAX_EDGE x L``
(:func:`split_long_edges`; docs/decisions.md, proxy). A scan's or a sculpt's faces, shorter than
``L``, are left as they are.
"""

from __future__ import annotations

import numpy as np

from ...mesh import Mesh
from ...mesh.topology import (
    boundary_loops,
    edge_topology,
    index_of,
    red_green_closure,
    split_triangles,
    unique_rows,
)
from .options import TextureMeshOptions
from .thickness import thin_vertices


def remesh_source(part: Mesh, length: float,
                  options: TextureMeshOptions = TextureMeshOptions()
                  ) -> tuple[np.ndarray, np.ndarray]:
    """The mesh to remesh ``part`` from at edge length ``length``: ``part`` or a decimated copy.

    Parameters
    ----------
    part : Mesh
        One connected component of the input.
    length : float
        Target texture edge length ``L``.
    options : TextureMeshOptions
        Its ``proxy``, ``remesh.source_max_edge`` and ``thin``.

    Returns
    -------
    vertices : (n, 3) float64
    faces : (m, 3) int64
        ``part``'s own arrays, edges longer than ``source_max_edge x length`` split; or a
        copy with ``faces_per_triangle`` faces per texture triangle when ``part`` has
        at least twice that many and at least ``min_faces`` (closed) or
        ``open_min_faces`` (with boundary loops), and the copy keeps its topology.
    """
    triangles = part.area / (np.sqrt(3) / 4 * length * length)
    o = options.proxy
    n_faces = int(o.faces_per_triangle * triangles)
    if part.boundary_loops:
        if len(part.faces) >= max(o.open_min_faces, 2 * n_faces):
            copy = _open_copy(part, length, n_faces, options)
            if copy is not None:
                return copy
    elif len(part.faces) >= max(o.min_faces, 2 * n_faces):
        return _closed_copy(part, n_faces)
    return split_long_edges(part.vertices, part.faces, options.remesh.source_max_edge * length)


def _closed_copy(part: Mesh, n_faces: int):
    """``(vertices, faces)``: closed ``part`` decimated to about ``n_faces`` faces by quadric
    collapses, or by libigl's when those break its topology; ``part``'s own arrays when both
    do."""
    import fast_simplification
    import gpytoolbox

    u, g = fast_simplification.simplify(part.vertices, part.faces,
                                        target_reduction=1.0 - n_faces / len(part.faces))
    if _is_closed_manifold(u, g, _euler(part)):
        return np.asarray(u, np.float64), np.asarray(g, np.int64)
    u, g, _, _ = gpytoolbox.decimate(part.vertices, part.faces, num_faces=n_faces)
    if _is_closed_manifold(u, g, _euler(part)):
        return np.asarray(u, np.float64), np.asarray(g, np.int64)
    return part.vertices, part.faces


def _open_copy(part: Mesh, length: float, n_faces: int, options: TextureMeshOptions):
    """``(vertices, faces)``: ``part``, which has boundary loops, decimated by quadric
    collapses to about ``n_faces`` faces in all, but for the faces on parts thinner than
    ``thickness x L`` and within ``open_rim x L`` of a loop, which are kept as they are; None
    when that would not halve the others or breaks the topology.

    The kept faces are cut off first, so that their rim is a border too: the collapses
    (``preserve_border``) then move no vertex of theirs or of the loops, and the copy shares
    those vertices, bit for bit, with ``part``. Quadric collapses leave valence 3-11 vertices
    and, next to a border they may not touch, fans of slivers. Remeshed from those, thin tips
    keep slivers that relaxation does not mend and flat parts round holes fold.
    """
    import fast_simplification
    from scipy.spatial import cKDTree

    rim = cKDTree(part.vertices[np.concatenate(part.boundary_loops)])
    near_rim = np.isfinite(rim.query(part.vertices,
                                     distance_upper_bound=options.proxy.open_rim * length)[0])
    if near_rim[part.faces].any(axis=1).sum() >= n_faces:  # before the rays, which cost more
        return None
    kept = (thin_vertices(part, length, options.thin) | near_rim)[part.faces].any(axis=1)
    target = n_faces - int(kept.sum())
    if target <= 0 or 2 * target > len(part.faces) - kept.sum():
        return None
    used, local = np.unique(part.faces[~kept], return_inverse=True)
    u, g = fast_simplification.simplify(part.vertices[used], local.reshape(-1, 3),
                                        target_count=target, preserve_border=True)
    u = np.vstack([np.asarray(u, np.float64), part.vertices])
    g = np.vstack([np.asarray(g, np.int64), len(u) - len(part.vertices) + part.faces[kept]])
    _, first, same = unique_rows(u.view(np.int64))  # the shared vertices, by their bits
    u, g = _without_fins(u[first], same[g])
    return (u, g) if _is_open_copy(u, g, _euler(part), part) else None


def _euler(part: Mesh) -> int:
    return len(part.vertices) - len(part.edges) + len(part.faces)


def split_long_edges(vertices: np.ndarray, faces: np.ndarray, max_length: float):
    """The mesh with every edge longer than ``max_length`` split at its midpoint, red-green,
    round after round until none is.

    Parameters
    ----------
    vertices : (n, 3) float64
    faces : (m, 3) int64
    max_length : float

    Returns
    -------
    vertices : (n', 3) float64
        The given ones first, then the midpoints.
    faces : (m', 3) int64
    """
    while True:
        edges, face_edges = edge_topology(faces)
        long_edges = np.linalg.norm(vertices[edges[:, 1]] - vertices[edges[:, 0]], axis=1)
        split = np.flatnonzero(red_green_closure(long_edges > max_length, face_edges))
        if not len(split):
            return vertices, faces
        mid = np.full(len(edges), -1, np.int64)
        mid[split] = len(vertices) + np.arange(len(split))
        vertices = np.vstack([vertices, 0.5 * vertices[edges[split]].sum(axis=1)])
        faces = split_triangles(faces, face_edges, mid)


def _is_closed_manifold(vertices: np.ndarray, faces: np.ndarray, euler: int) -> bool:
    """Whether ``faces`` ((m, 3) int) is closed and consistently oriented, with every vertex
    used and non-degenerate faces, of Euler characteristic ``euler``.

    Closed and oriented: each directed side appears once and its reverse once, so each edge
    has exactly two faces, one either way.
    """
    faces = np.asarray(faces, np.int64)
    if len(faces) == 0 or (faces[:, [0, 1, 2]] == faces[:, [1, 2, 0]]).any():
        return False
    if len(np.unique(faces)) != len(vertices):
        return False
    edges, face_edges = edge_topology(faces)
    if len(vertices) - len(edges) + len(faces) != euler:
        return False
    sides = np.stack([faces, np.roll(faces, -1, axis=1)], axis=-1).reshape(-1, 2)
    forward = sides[:, 0] < sides[:, 1]
    flat = face_edges.ravel()
    ahead = np.bincount(flat[forward], minlength=len(edges))
    back = np.bincount(flat[~forward], minlength=len(edges))
    return bool((ahead == 1).all() and (back == 1).all())


def _without_fins(vertices: np.ndarray, faces: np.ndarray):
    """``(vertices, faces)`` without pairs of faces on the same three vertices, one either
    way, and without the vertices no face uses then. Quadric collapses leave such a fin now and
    then (its edge on four faces: not a manifold).

    Parameters
    ----------
    vertices : (n, 3) float64
    faces : (m, 3) int64

    Returns
    -------
    vertices : (n', 3) float64
    faces : (m', 3) int64
    """
    _, _, inverse = unique_rows(np.sort(faces, axis=1))
    faces = faces[np.bincount(inverse)[inverse] == 1]
    used, faces = np.unique(faces, return_inverse=True)
    return vertices[used], faces.reshape(-1, 3).astype(np.int64)


def _is_open_copy(vertices: np.ndarray, faces: np.ndarray, euler: int, part: Mesh) -> bool:
    """Whether ``faces`` ((m, 3) int) is a consistently oriented manifold of Euler
    characteristic ``euler`` with ``part``'s boundary: as many loops, on the same vertex
    positions (decimation with the border preserved moves none of them).

    Oriented manifold: no directed side twice, so no edge on more than one face either way,
    and each boundary vertex starts one boundary side.
    """
    if len(faces) == 0 or (faces[:, [0, 1, 2]] == faces[:, [1, 2, 0]]).any():
        return False
    edges, _ = edge_topology(faces)
    if len(vertices) - len(edges) + len(faces) != euler:
        return False
    sides = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    if len(unique_rows(sides)[0]) != len(sides):
        return False
    n = len(vertices)
    on_boundary = index_of(sides[:, 1] * n + sides[:, 0], sides[:, 0] * n + sides[:, 1]) < 0
    starts = np.unique(sides[on_boundary, 0])
    if len(starts) != on_boundary.sum():
        return False
    loops = boundary_loops(faces, on_boundary.reshape(-1, 3))
    ours = np.unique(vertices[starts], axis=0)
    theirs = np.unique(part.vertices[np.concatenate(part.boundary_loops)], axis=0)
    return len(loops) == len(part.boundary_loops) and np.array_equal(ours, theirs)
