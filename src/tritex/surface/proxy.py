"""A coarser copy of a very fine closed component, for the remesher to start from.

Botsch-Kobbelt remeshing spends almost all of its time in its first pass over the input: on
the armadillo subdivided to 400k faces, one pass at scale 0.01 takes 8.9 s of the 9.8 s of
three. A texture mesh needs the input only to within a fraction of ``L``, so a component with
many more faces than ``PROXY_FACES_PER_TRIANGLE`` per texture triangle is first decimated to
that many; the remesh runs on the copy and its vertices are then projected onto the input
itself, like every texture vertex.

Decimation is by quadric edge collapses (``fast_simplification``): 4.8 s on the armadillo at
1.6M faces, against 15.5 s for libigl's shortest-edge collapses. Quadric collapses do not
promise to keep the topology, so a copy that is not a closed, consistently oriented manifold
of the input's Euler characteristic is discarded for libigl's, which does keep it.
Components with boundary keep the input: their loops are resampled on the input's own
boundary polyline.

The remesher splits only edges between two vertices that are neither on a boundary nor
features (gpytoolbox's ``split_edges_until_bound``), so a CAD part's few long faces, every vertex
of which is on its boundary, came out as they went in (a flat hexagon of 6 faces: 60 texture
triangles fanned from its centre, conformal p50 7 at L = radius / 10), and the denser remesh of
a thin part (whose rim it keeps) had no face to remesh on a disc 1 across and L / 3 thick: the
remesher crashed. So the source is split, red-green, until no edge is longer than
``SOURCE_MAX_EDGE x L`` (:func:`split_long_edges`; measured choices in ``tolerances``). A scan's
or a sculpt's faces, shorter than ``L``, are left as they are.
"""

from __future__ import annotations

import numpy as np

from .. import tolerances as tol
from ..mesh import Mesh
from ..mesh.topology import edge_topology, red_green_closure, split_triangles


def remesh_source(part: Mesh, length: float) -> tuple[np.ndarray, np.ndarray]:
    """The mesh to remesh ``part`` from at edge length ``length``: ``part`` or a decimated copy.

    Parameters
    ----------
    part : Mesh
        One connected component of the input.
    length : float
        Target texture edge length ``L``.

    Returns
    -------
    vertices : (n, 3) float64
    faces : (m, 3) int64
        ``part``'s own arrays, edges longer than ``SOURCE_MAX_EDGE x length`` split; or a
        copy with ``PROXY_FACES_PER_TRIANGLE`` faces per texture triangle when ``part`` is
        closed, has at least ``PROXY_MIN_FACES`` faces and at least twice that many, and the
        copy keeps its Euler characteristic.
    """
    triangles = part.area / (np.sqrt(3) / 4 * length * length)
    n_faces = int(tol.PROXY_FACES_PER_TRIANGLE * triangles)
    if part.boundary_loops or len(part.faces) < max(tol.PROXY_MIN_FACES, 2 * n_faces):
        return split_long_edges(part.vertices, part.faces, tol.SOURCE_MAX_EDGE * length)
    import fast_simplification
    import gpytoolbox

    euler = len(part.vertices) - len(part.edges) + len(part.faces)
    u, g = fast_simplification.simplify(part.vertices, part.faces,
                                        target_reduction=1.0 - n_faces / len(part.faces))
    if _is_closed_manifold(u, g, euler):
        return np.asarray(u, np.float64), np.asarray(g, np.int64)
    u, g, _, _ = gpytoolbox.decimate(part.vertices, part.faces, num_faces=n_faces)
    if _is_closed_manifold(u, g, euler):
        return np.asarray(u, np.float64), np.asarray(g, np.int64)
    return part.vertices, part.faces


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
