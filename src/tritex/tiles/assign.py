"""The three-step stochastic assignment of tiles to texture triangles (paper section 2.3).

1. a material per texture vertex; 2. a condition label per texture edge, among those whose end
materials match its two vertices; 3. a tile and a rotation per triangle, uniformly among every
``(tile, rotation)`` whose signature fits the triangle's three sides (shared/DESIGN.md section 2:
patch corner ``j`` maps to tile corner ``(j + r) % 3``). Works on any triangle graph: any
valence, boundaries, several components.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, TileSetError
from .conditions import canonical


@dataclass(frozen=True)
class Assignment:
    """Which tile, turned how, each texture triangle shows.

    Attributes
    ----------
    tile : (t,) int64
        Index into the tile set's tiles, per triangle.
    rotation : (t,) int64
        In {0, 1, 2}: triangle corner ``j`` shows tile corner ``(j + rotation) % 3``.
    edges : (e, 2) int64
        Unique texture edges, rows sorted (the order of :attr:`edge_label`).
    edge_label : (e,) int64
        Label seen by a triangle whose side runs from ``edges[:, 0]`` to ``edges[:, 1]``; the
        triangle on the other side sees its complement.
    triangle_labels : (t, 3) int64
        Label of each triangle's side ``j`` (corner ``j`` to corner ``j + 1``).
    vertex_material : (v,) int64
        Material of each texture vertex (index into the condition set's materials).
    """

    tile: np.ndarray
    rotation: np.ndarray
    edges: np.ndarray
    edge_label: np.ndarray
    triangle_labels: np.ndarray
    vertex_material: np.ndarray


def assign(texture_mesh, tileset, *, seed, materials=None) -> Assignment:
    """Assign a tile and rotation to every triangle of ``texture_mesh``.

    Parameters
    ----------
    texture_mesh : object with ``triangles`` (t, 3) int
        Counter-clockwise triangles; a :class:`tritex.TextureMesh` or any object with that
        attribute (edges are derived from the triangles).
    tileset : TileSet
        Or any object with ``conditions`` (ConditionSet) and ``signatures`` (k, 3) int64.
    seed : int
        Random seed; the result is a deterministic function of it.
    materials : None, (v,) int or (v, m) float, optional
        Step 1's choice: None draws every vertex's material uniformly; a (v,) integer array
        fixes them; a (v, m) array of non-negative weights draws each vertex's material with
        those probabilities.

    Returns
    -------
    Assignment

    Raises
    ------
    TileSetError
        The tile set lacks a signature its conditions need (the message lists them).
    ParameterError
        Malformed triangles or materials.
    """
    tris = _triangles(texture_mesh)
    cs = tileset.conditions
    sigs = np.asarray(tileset.signatures, dtype=np.int64).reshape(-1, 3)
    check_complete(cs, sigs)
    rng = np.random.default_rng(seed)
    n_vertices = max(int(tris.max(initial=-1)) + 1, len(getattr(texture_mesh, "bary", ())))
    vmat = _vertex_materials(materials, n_vertices, len(cs.materials), rng)

    directed = tris[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    edges, side_edge = np.unique(np.sort(directed, axis=1), axis=0, return_inverse=True)
    side_edge = side_edge.reshape(-1, 3)
    label = _edge_labels(cs, vmat[edges[:, 0]], vmat[edges[:, 1]], rng)

    forward = directed[:, 0] < directed[:, 1]
    tri_labels = label[side_edge.reshape(-1)]
    tri_labels = np.where(forward, tri_labels, cs.complement[tri_labels]).reshape(-1, 3)
    tile, rotation = _pick_tiles(sigs, cs.count, tri_labels, rng)
    return Assignment(tile, rotation, edges, label, tri_labels, vmat)


def check_complete(conditions, signatures) -> None:
    """Raise TileSetError naming every needed signature that ``signatures`` lacks.

    Parameters
    ----------
    conditions : ConditionSet
    signatures : (k, 3) int
        The tile set's signatures, in any rotation.
    """
    need = {tuple(s) for s in conditions.signatures().tolist()}
    have = {tuple(s) for s in canonical(signatures).tolist()} if len(signatures) else set()
    missing = sorted(need - have)
    if missing:
        names = ", ".join(
            "(" + ", ".join(conditions.label_name(c) for c in s) + ")" for s in missing
        )
        raise TileSetError(
            f"the tile set is incomplete: {len(missing)} of {len(need)} signatures have no tile "
            f"({names}); generate it again with these signatures or fewer conditions"
        )


def _triangles(texture_mesh) -> np.ndarray:
    tris = np.asarray(getattr(texture_mesh, "triangles", None))
    if tris.ndim != 2 or tris.shape[1] != 3 or not np.issubdtype(tris.dtype, np.integer):
        raise ParameterError(
            f"parameter 'texture_mesh' - triangles of shape {tris.shape} and dtype {tris.dtype} "
            "must be a (t, 3) integer array"
        )
    if len(tris) and tris.min() < 0:
        raise ParameterError("parameter 'texture_mesh' - triangles hold a negative index")
    return tris.astype(np.int64, copy=False)


def _vertex_materials(materials, n_vertices: int, n_materials: int, rng) -> np.ndarray:
    """(v,) int64 step 1: each texture vertex's material."""
    if materials is None:
        return rng.integers(0, n_materials, size=n_vertices).astype(np.int64)
    m = np.asarray(materials)
    if m.ndim == 1 and np.issubdtype(m.dtype, np.integer):
        if m.shape[0] != n_vertices or (len(m) and (m.min() < 0 or m.max() >= n_materials)):
            raise ParameterError(
                f"parameter 'materials' - {m.shape[0]} labels for {n_vertices} vertices must "
                f"each be in 0-{n_materials - 1}"
            )
        return m.astype(np.int64)
    if m.shape != (n_vertices, n_materials) or not np.all(np.isfinite(m)) or np.any(m < 0):
        raise ParameterError(
            f"parameter 'materials' - weights of shape {m.shape} must be ({n_vertices}, "
            f"{n_materials}), finite and non-negative"
        )
    total = m.sum(axis=1)
    if np.any(total <= 0):
        raise ParameterError("parameter 'materials' - a vertex has all-zero material weights")
    cdf = np.cumsum(m / total[:, None], axis=1)
    u = rng.random(n_vertices)[:, None]
    return np.minimum((u >= cdf).sum(axis=1), n_materials - 1).astype(np.int64)


def _edge_labels(conditions, m_start, m_end, rng) -> np.ndarray:
    """(e,) int64 step 2: a label per edge among those joining its end materials."""
    n_mat = len(conditions.materials)
    pair = m_start * n_mat + m_end
    label = np.zeros(len(pair), dtype=np.int64)
    u = rng.random(len(pair))
    for p in np.unique(pair):
        choices = conditions.labels_between(p // n_mat, p % n_mat)
        if len(choices) == 0:  # ConditionSet.with_materials always provides one
            raise TileSetError(
                f"no edge condition joins materials '{conditions.materials[p // n_mat]}' and "
                f"'{conditions.materials[p % n_mat]}'"
            )
        hit = pair == p
        label[hit] = choices[(u[hit] * len(choices)).astype(np.int64)]
    return label


def _pick_tiles(sigs, n: int, tri_labels, rng):
    """Step 3: a uniformly random ``(tile, rotation)`` fitting each triangle's labels."""
    tiles = np.repeat(np.arange(len(sigs), dtype=np.int64), 3)
    rots = np.tile(np.arange(3, dtype=np.int64), len(sigs))
    # Tile t with rotation r fits patch labels p iff p[j] == s[(j + r) % 3].
    fit = sigs[tiles[:, None], (np.arange(3)[None, :] + rots[:, None]) % 3]
    keys = fit @ np.array([n * n, n, 1])
    order = np.argsort(keys, kind="stable")
    keys, tiles, rots = keys[order], tiles[order], rots[order]
    want = tri_labels @ np.array([n * n, n, 1])
    start = np.searchsorted(keys, want, side="left")
    count = np.searchsorted(keys, want, side="right") - start
    pick = start + (rng.random(len(want)) * count).astype(np.int64)
    return tiles[pick], rots[pick]
