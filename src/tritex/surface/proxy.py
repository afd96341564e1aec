"""A coarser copy of a very fine closed component, for the remesher to start from.

Botsch-Kobbelt remeshing spends almost all of its time in its first pass over the input: on
the armadillo subdivided to 400k faces, one pass at scale 0.01 takes 8.9 s of the 9.8 s of
three. A texture mesh needs the input only to within a fraction of ``L``, so a component with
many more faces than ``PROXY_FACES_PER_TRIANGLE`` per texture triangle is first decimated
(libigl shortest-edge collapses, which keep the topology) to that many; the remesh runs on the
copy and its vertices are then projected onto the input itself, like every texture vertex.
Components with boundary keep the input: their loops are resampled on the input's own
boundary polyline.
"""

from __future__ import annotations

import numpy as np

from .. import tolerances as tol
from ..mesh import Mesh
from ..mesh.topology import edge_topology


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
        ``part``'s own arrays, or a copy with ``PROXY_FACES_PER_TRIANGLE`` faces per texture
        triangle when ``part`` is closed, has at least ``PROXY_MIN_FACES`` faces and at least
        twice that many, and the copy keeps its Euler characteristic.
    """
    import gpytoolbox

    triangles = part.area / (np.sqrt(3) / 4 * length * length)
    n_faces = int(tol.PROXY_FACES_PER_TRIANGLE * triangles)
    if part.boundary_loops or len(part.faces) < max(tol.PROXY_MIN_FACES, 2 * n_faces):
        return part.vertices, part.faces
    u, g, _, _ = gpytoolbox.decimate(part.vertices, part.faces, num_faces=n_faces)
    g = np.asarray(g, np.int64)
    euler = len(part.vertices) - len(part.edges) + len(part.faces)
    if len(u) - len(edge_topology(g)[0]) + len(g) != euler:
        return part.vertices, part.faces
    return np.asarray(u, np.float64), g
