"""Split the faces whose three corners all lie on one patch side, which no UV map can open.

Each patch side is mapped onto a straight tile edge (``uv_boundary``, ``uv_sides``), so a face
whose three vertices are consecutive points of one side (an ear of the input's boundary that a
boundary side runs around, or a geodesic that turns at a vertex along two sides of one face)
gets a UV triangle of zero area: a flipped face for any interior method. Splitting its uncut
edge at the midpoint gives both halves a free interior vertex. The midpoint lies on the segment
joining two points of one input face, so it is on the input surface, and both split faces stay
inside their input faces.
"""

from __future__ import annotations

import numpy as np

from .patch_mesh import PatchMesh


def split_flat_faces(mesh: PatchMesh, face_source: np.ndarray, is_cut: np.ndarray,
                     flat: np.ndarray) -> tuple[PatchMesh, np.ndarray]:
    """Split the uncut longest edge of each flat face (and the face across it) at its midpoint.

    Parameters
    ----------
    mesh : PatchMesh
        The cut surface, ``f`` faces.
    face_source : (f,) int64
        Input face each output face lies in.
    is_cut : (f, 3) bool
        Whether side ``j`` of each face (corner j to j+1) lies on a patch side.
    flat : (f,) bool
        Faces to open up.

    Returns
    -------
    mesh : PatchMesh
        One midpoint appended per split edge; each split face (h in all) replaced in place by
        its first half, second halves appended, with their patches.
    face_source : (f + h,) int64
        Of the new face list.
    """
    vertices, faces, face_patch = mesh.vertices, mesh.faces, mesh.face_patch
    nv = len(vertices)
    nxt = faces[:, [1, 2, 0]]
    edge_len = np.linalg.norm(vertices[nxt] - vertices[faces], axis=2)
    edge_len[is_cut] = -1.0
    rows = np.flatnonzero(flat & (edge_len.max(axis=1) > 0))
    side = np.argmax(edge_len[rows], axis=1)
    side_key = np.minimum(faces, nxt) * nv + np.maximum(faces, nxt)  # (f, 3)
    chosen = np.unique(side_key[rows, side])
    hit = np.isin(side_key, chosen)
    # A face with two chosen edges keeps the first (least key) and the other edge waits for
    # the next call: the least key of a clash always goes, so every call splits something (two
    # flat faces across one edge, each choosing another edge, once waited for ever: a scan's
    # ragged hole, a flipped face left).
    twice = np.flatnonzero(hit.sum(axis=1) > 1)
    keys = np.where(hit[twice], side_key[twice], np.iinfo(np.int64).max)
    later = hit[twice] & (keys > keys.min(axis=1, keepdims=True))
    chosen = np.setdiff1d(chosen, side_key[twice][later])
    hit = np.isin(side_key, chosen)
    f, j = np.nonzero(hit)
    mid = nv + np.searchsorted(chosen, side_key[f, j])
    u, w, x = faces[f, j], nxt[f, j], faces[f, (j + 2) % 3]
    out = faces.copy()
    out[f] = np.c_[u, mid, x]
    mids = 0.5 * (vertices[chosen // nv] + vertices[chosen % nv])
    split = PatchMesh(np.concatenate([vertices, mids]), np.concatenate([out, np.c_[mid, w, x]]),
                      np.r_[face_patch, face_patch[f]])
    return split, np.r_[face_source, face_source[f]]
