"""Read the plain form of Wavefront OBJ (triangles over ``v`` lines) in a few array passes.

trimesh parses face lines one by one in Python and importing it costs more than reading a
100k-face file, so the form that scanners and most exporters write is read here, giving the
arrays ``trimesh.load(path, process=False)`` gives; anything else is left to trimesh
(:func:`tritex.mesh.load.load_mesh` falls back to it when :func:`read_obj` returns None).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .topology import unique_rows

# Statements that do not change the geometry trimesh builds without materials: comments,
# texture coordinates and normals (only their indices on the faces matter), smoothing
# groups, object and group names, and a material library no ``usemtl`` refers to.
_IGNORED = (b"#", b"vt ", b"vn ", b"s ", b"o ", b"g ", b"s\n", b"o\n", b"g\n", b"mtllib")


def read_obj(path) -> tuple[np.ndarray, np.ndarray] | None:
    """The vertices and faces of a plain OBJ file, as trimesh reads them, or None.

    Plain means: ASCII text; every line empty or one of ``v x y z``, ``f`` with three
    corners written alike on every face line (``a``, ``a/t`` or ``a/t/n``, 1-based), or a
    statement of ``_IGNORED``; no ``usemtl``, no line continuation, no ``+e``/``-e`` in the
    text (trimesh rewrites those), every vertex index in range.

    Like trimesh, vertices no face uses are dropped, and where faces give texture or normal
    indices a vertex is repeated for each distinct (vertex, texture, normal) triple, in vertex
    order (tritex's weld merges them again and counts them, as it does for trimesh's arrays;
    the order among a vertex's copies, which trimesh leaves to an unstable sort, does not
    change the welded mesh).

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    vertices : (n, 3) float64
    faces : (m, 3) int64
        Or None (the whole result) when the file is not plain or has no vertex or no face.
    """
    data = Path(path).read_bytes()
    if b"\r" in data:
        data = data.replace(b"\r\n", b"\n")
    # A one-byte search first: a two-byte one takes tens of ms on a 16 MB file.
    if b"\r" in data or (b"\\" in data and b"\\\n" in data) or (b"u" in data and b"usemtl" in data):
        return None
    text = b"\n" + data.strip() + b"\n"
    buf = np.frombuffer(text + b"\n\n", np.uint8)
    newline = np.flatnonzero(buf[: len(text)] == 10)
    start, end = newline[:-1] + 1, newline[1:]  # line i is text[start[i]:end[i]]
    e = np.flatnonzero(buf == ord("e"))
    if len(start) == 0 or buf.max() >= 128 or np.isin(buf[e - 1], [ord("+"), ord("-")]).any():
        return None
    c0, c1 = buf[start], buf[start + 1]
    is_v = (c0 == ord("v")) & (c1 == ord(" "))
    is_f = (c0 == ord("f")) & (c1 == ord(" "))
    if not _all_ignored(text, start[~(is_v | is_f | (end == start))]):
        return None
    vertices = _vertices(text, start, end, is_v)
    corners = _corners(text, start, end, is_f)
    if vertices is None or corners is None or corners[:, :, 0].max() >= len(vertices):
        return None
    m = len(corners)
    if corners.shape[2] == 1:  # trimesh keeps the used vertices, in order
        used = np.zeros(len(vertices), bool)
        used[corners[:, :, 0]] = True
        return vertices[used], (np.cumsum(used) - 1)[corners[:, :, 0]]
    uniq, _, inverse = unique_rows(corners.reshape(3 * m, -1))
    return vertices[uniq[:, 0]], inverse.reshape(m, 3)


def _all_ignored(text: bytes, starts: np.ndarray) -> bool:
    """Whether every line starting at ``starts`` is a statement of ``_IGNORED``."""
    buf = np.frombuffer(text, np.uint8)
    c0, c1 = buf[starts], buf[np.minimum(starts + 1, len(buf) - 1)]
    c2 = buf[np.minimum(starts + 2, len(buf) - 1)]
    known = ((c0 == ord("#"))
             | ((c0 == ord("v")) & np.isin(c1, np.frombuffer(b"tn", np.uint8)) & (c2 == 32))
             | (np.isin(c0, np.frombuffer(b"sog", np.uint8)) & np.isin(c1, [10, 32])))
    return all(text.startswith(_IGNORED, int(s)) for s in starts[~known])


def _blocks(text: bytes, start, end, mask) -> tuple[bytes, int]:
    """The text of the runs of consecutive ``mask`` lines, newlines included, and how many."""
    edges = np.flatnonzero(np.diff(np.r_[0, mask.astype(np.int8), 0]))
    first, last = edges[0::2], edges[1::2] - 1
    return b"".join(text[s: e + 1] for s, e in zip(start[first].tolist(), end[last].tolist(),
                                                     strict=True)), int(mask.sum())


def _vertices(text: bytes, start, end, is_v) -> np.ndarray | None:
    """(n, 3) float64 of the ``v`` lines, or None unless each has exactly three numbers."""
    if not is_v.any():
        return None
    block, n = _blocks(text, start, end, is_v)
    # 'v' becomes NaN, a marker in front of each line's numbers that shows where lines split.
    values = _parse(block.replace(b"v", b"nan"), np.float64, b"0123456789.-+eEna \t\n")
    if values is None or len(values) != 4 * n:
        return None
    rows = values.reshape(n, 4)
    if not np.isnan(rows[:, 0]).all() or np.isnan(rows[:, 1:]).any():
        return None  # a NaN coordinate or a line of another length: trimesh decides
    return rows[:, 1:].copy()


def _corners(text: bytes, start, end, is_f) -> np.ndarray | None:
    """(m, 3, k) int64 0-based indices of the ``f`` lines' corners (k = 1: vertex; 2: vertex,
    texture; 3: vertex, texture, normal), or None unless every line is a triangle of the form
    of the first."""
    if not is_f.any():
        return None
    first = int(np.argmax(is_f))
    sample = text[start[first] + 2: end[first]].split()
    k = sample[0].count(b"/") + 1 if sample else 0
    if len(sample) != 3 or k > 3 or any(t.count(b"/") != k - 1 or b"//" in t or
                                        t.startswith(b"/") or t.endswith(b"/") for t in sample):
        return None
    block, m = _blocks(text, start, end, is_f)
    # 'f' becomes -1, a marker before each line's indices (1-based ones are all positive).
    values = _parse(block.replace(b"f", b"-1").replace(b"/", b" "), np.int64, b"0123456789- \t\n")
    if values is None or len(values) != (1 + 3 * k) * m:
        return None
    rows = values.reshape(m, 1 + 3 * k)
    if not (rows[:, 0] == -1).all() or (rows[:, 1:] < 1).any():
        return None
    return rows[:, 1:].reshape(m, 3, k) - 1


def _parse(block: bytes, dtype, alphabet: bytes) -> np.ndarray | None:
    """The whitespace-separated numbers of ``block``, or None where it has a byte outside
    ``alphabet`` or a word that does not parse (older numpy warns and stops there instead of
    raising, so the bytes are checked first)."""
    if block.translate(None, alphabet):
        return None
    try:
        return np.fromstring(block, dtype=dtype, sep=" ")
    except ValueError:  # text that is not a number
        return None
