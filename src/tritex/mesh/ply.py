"""Read the geometry of a PLY file: vertex positions, polygon faces and triangle strips.

trimesh's PLY reader ignores ``element tristrips`` (how many Stanford and Cyberware scans are
stored) and refuses binary files whose lists vary in length (a binary mesh mixing triangles and
quads), so tritex reads PLY itself: ASCII and binary little/big endian, any element order,
elements it does not use skipped. Faces are fan-triangulated; strips are triangulated with
alternating winding, restarted at each -1 and at each list, degenerate triangles dropped.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import MeshError

# PLY type names (the 1.0 spec's and the sized aliases found in the wild) as numpy type codes.
_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}
_FORMATS = {"ascii": "", "binary_little_endian": "<", "binary_big_endian": ">"}
_INDEX_NAMES = ("vertex_indices", "vertex_index")


@dataclass(frozen=True)
class _Property:
    name: str
    dtype: str  # numpy code of the value (of each item, for a list)
    count_dtype: str | None = None  # numpy code of a list's length; None for a scalar


@dataclass(frozen=True)
class _Element:
    name: str
    count: int
    properties: tuple[_Property, ...]


def read_ply(path) -> tuple[np.ndarray, np.ndarray]:
    """Read the vertices and the triangles of a PLY file.

    Parameters
    ----------
    path : str or os.PathLike
        A PLY file, ASCII or binary (either byte order), with an ``element vertex`` (``x``,
        ``y``, ``z``) and ``element face`` and/or ``element tristrips`` (a ``vertex_indices``
        or ``vertex_index`` list).

    Returns
    -------
    vertices : (n, 3) float64
    faces : (m, 3) int64
        The faces' fans first, then the strips' triangles, in file order.

    Raises
    ------
    MeshError
        A malformed header, a truncated body, or a strip index outside the vertices.
    """
    name = str(path)
    data = Path(path).read_bytes()
    endian, elements, start = _parse_header(data, name)
    body = _Ascii(data[start:], name) if endian == "" else _Binary(data, start, endian, name)
    wanted = {"vertex", "face", "tristrips"}
    found: dict[str, dict] = {}
    for element in elements:
        if not wanted - set(found):
            break  # later elements are not read
        found[element.name] = body.read(element)
    vertex = found.get("vertex", {})
    if not {"x", "y", "z"} <= set(vertex):
        raise MeshError(f"{name}: the PLY file has no vertex x, y, z; give a surface mesh.")
    vertices = np.column_stack([vertex[c] for c in "xyz"]).astype(np.float64)
    faces = [fan_triangles(*_indices(found.get("face", {})))]
    if "tristrips" in found:
        faces.append(strip_triangles(*_indices(found["tristrips"]), len(vertices), name))
    return vertices, np.concatenate(faces)


def fan_triangles(flat, lengths) -> np.ndarray:
    """Triangulate polygons as fans around their first vertex.

    Parameters
    ----------
    flat : (k,) int
        The polygons' vertex indices, one polygon after the other.
    lengths : (p,) int
        The number of vertices of each polygon; polygons of fewer than 3 are dropped.

    Returns
    -------
    (t, 3) int64
        ``(v0, v[j], v[j + 1])`` for ``j = 1 .. n - 2`` of each polygon, in order.
    """
    flat, lengths = np.asarray(flat, np.int64), np.asarray(lengths, np.int64)
    if (lengths == 3).all():
        return flat.reshape(-1, 3)
    n_tri = np.maximum(lengths - 2, 0)
    first = np.repeat(np.cumsum(lengths) - lengths, n_tri)
    j = ranks(n_tri) + 1
    return np.column_stack([flat[first], flat[first + j], flat[first + j + 1]])


def strip_triangles(flat, lengths, n_vertices: int, name: str = "<strips>") -> np.ndarray:
    """Triangulate triangle strips.

    Triangle ``i`` of a strip ``s`` is ``(s[i], s[i+1], s[i+2])`` for even ``i`` and
    ``(s[i+1], s[i], s[i+2])`` for odd ``i``, so all keep the first one's winding. A strip
    restarts at each list and after each -1; triangles that repeat a vertex (the stitches
    that join strips) are dropped.

    Parameters
    ----------
    flat : (k,) int
        The strips' vertex indices, one list after the other, -1 for a restart.
    lengths : (p,) int
        The length of each list.
    n_vertices : int
        Indices must lie in ``[0, n_vertices)``.
    name : str
        Named in error messages.

    Returns
    -------
    (t, 3) int64

    Raises
    ------
    MeshError
        An index below -1 or at least ``n_vertices``.
    """
    s, lengths = np.asarray(flat, np.int64), np.asarray(lengths, np.int64)
    bad = (s < -1) | (s >= n_vertices)
    if bad.any():
        raise MeshError(
            f"{name}: a triangle strip refers to vertex {s[bad][0]} but the file has "
            f"{n_vertices} vertices (indices 0-{n_vertices - 1}, -1 to restart); the file is "
            "corrupt, export it again."
        )
    pos = np.arange(len(s))
    run_start = np.zeros(len(s), bool)
    run_start[(np.cumsum(lengths) - lengths)[lengths > 0]] = True
    run_start[1:] |= s[:-1] == -1
    # Position within its run of every entry: distance to the latest run start at or before it.
    local = pos - np.maximum.accumulate(np.where(run_start, pos, 0))
    end = pos[(s >= 0) & (local >= 2)]
    odd = (local[end] % 2).astype(bool)
    a, b, c = s[end - 2], s[end - 1], s[end]
    tri = np.column_stack([np.where(odd, b, a), np.where(odd, a, b), c])
    keep = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
    return tri[keep]


def ranks(lengths) -> np.ndarray:
    """Rank of each item within its group, for groups of the given lengths laid end to end.

    Parameters
    ----------
    lengths : (p,) int

    Returns
    -------
    (lengths.sum(),) int64
        ``0 .. lengths[0] - 1, 0 .. lengths[1] - 1, ...``
    """
    lengths = np.asarray(lengths, np.int64)
    return np.arange(lengths.sum()) - np.repeat(np.cumsum(lengths) - lengths, lengths)


def _indices(values: dict) -> tuple[np.ndarray, np.ndarray]:
    """The (flat, lengths) vertex-index list of a face or strip element; empty if absent."""
    for key in _INDEX_NAMES:
        if key in values:
            return values[key]
    return np.zeros(0, np.int64), np.zeros(0, np.int64)


def _parse_header(data: bytes, name: str) -> tuple[str, list[_Element], int]:
    """Return the byte order ('' for ASCII), the elements and the offset of the body."""
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise MeshError(f"{name}: not a PLY file (no 'ply' ... 'end_header'); check the file.")
    newline = data.find(b"\n", end)
    start = newline + 1 if newline >= 0 else len(data)
    endian, elements = None, []
    for line in data[:end].decode("ascii", "replace").splitlines()[1:]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format" and len(words) >= 2 and words[1] in _FORMATS:
            endian = _FORMATS[words[1]]
        elif words[0] == "element" and len(words) == 3 and words[2].isdigit():
            elements.append(_Element(words[1], int(words[2]), ()))
        elif words[0] == "property" and elements:
            prop = _parse_property(words, name)
            last = elements[-1]
            elements[-1] = _Element(last.name, last.count, (*last.properties, prop))
        else:
            raise MeshError(f"{name}: unreadable PLY header line '{line}'; fix the header.")
    if endian is None:
        raise MeshError(f"{name}: the PLY header gives no known format; fix the header.")
    return endian, elements, start


def _parse_property(words: list[str], name: str) -> _Property:
    """A ``property TYPE NAME`` or ``property list COUNT_TYPE TYPE NAME`` header line."""
    if len(words) == 5 and words[1] == "list" and {words[2], words[3]} <= set(_TYPES):
        return _Property(words[4], _TYPES[words[3]], _TYPES[words[2]])
    if len(words) == 3 and words[1] in _TYPES:
        return _Property(words[2], _TYPES[words[1]])
    raise MeshError(f"{name}: unreadable PLY property '{' '.join(words)}'; use the PLY 1.0 types.")


class _Body:
    """A PLY body read element by element: a flat buffer of units (tokens or bytes).

    Each element is read as fixed-size rows when every list in it has the length of its first
    row (one vectorised read) and row by row otherwise. Scalars come back as ``(count,)``
    arrays, lists as ``(flat values, lengths)``.
    """

    def __init__(self, n_units: int, name: str):
        self.pos, self.n_units, self.name = 0, n_units, name

    def size(self, dtype: str) -> int:
        raise NotImplementedError

    def count_at(self, positions, dtype: str) -> np.ndarray:
        return self.take(positions, dtype).astype(np.int64)

    def count_one(self, position: int, dtype: str) -> int:
        raise NotImplementedError

    def take(self, positions, dtype: str) -> np.ndarray:
        raise NotImplementedError

    def read(self, element: _Element) -> dict:
        """Read one element at the current position and move past it."""
        if element.count == 0:
            return {}
        layout, row = self._row_layout(element, self.pos)
        starts = self.pos + row * np.arange(element.count, dtype=np.int64)
        if self.pos + row * element.count > self.n_units or not all(
            (self.count_at(starts + off, p.count_dtype) == n).all()
            for p, off, n in layout if p.count_dtype is not None
        ):
            return self._read_rows(element)
        values = self._fixed_rows(layout, starts)
        self.pos += row * element.count
        return values

    def _fixed_rows(self, layout: list, starts: np.ndarray) -> dict:
        """Read rows of the same layout that start at ``starts``."""
        values = {}
        for p, off, n in layout:
            if p.count_dtype is None:
                values[p.name] = self.take(starts + off, p.dtype)
                continue
            first = starts + off + self.size(p.count_dtype)
            items = first[:, None] + self.size(p.dtype) * np.arange(n)
            values[p.name] = (self.take(items.ravel(), p.dtype), np.full(len(starts), n))
        return values

    def _row_layout(self, element: _Element, at: int) -> tuple[list, int]:
        """``(property, offset in row, list length)`` of the row at ``at``, and its size."""
        layout, off = [], 0
        for p in element.properties:
            if p.count_dtype is None:
                layout.append((p, off, 0))
                off += self.size(p.dtype)
                continue
            self._check(at + off + self.size(p.count_dtype))
            n = self.count_one(at + off, p.count_dtype)
            layout.append((p, off, n))
            off += self.size(p.count_dtype) + n * self.size(p.dtype)
        return layout, off

    def _read_rows(self, element: _Element) -> dict:
        """Read an element whose lists vary in length, one row at a time."""
        first = {p.name: [] for p in element.properties}
        counts = {p.name: [] for p in element.properties}
        for _ in range(element.count):
            layout, row = self._row_layout(element, self.pos)
            for p, off, n in layout:
                first[p.name].append(self.pos + off + (self.size(p.count_dtype) if n else 0))
                counts[p.name].append(n)
            self.pos += row
        self._check(self.pos)
        values = {}
        for p in element.properties:
            at, n = np.array(first[p.name], np.int64), np.array(counts[p.name], np.int64)
            if p.count_dtype is None:
                values[p.name] = self.take(at, p.dtype)
            else:
                items = np.repeat(at, n) + self.size(p.dtype) * ranks(n)
                values[p.name] = (self.take(items, p.dtype), n)
        return values

    def _check(self, end: int) -> None:
        if end > self.n_units:
            raise MeshError(
                f"{self.name}: the PLY body ends before the header's elements do; the file is "
                "truncated, copy or export it again."
            )


class _Ascii(_Body):
    """An ASCII body: one unit per whitespace-separated number."""

    def __init__(self, text: bytes, name: str):
        try:
            self.tokens = np.array(text.split(), dtype=np.float64)
        except ValueError:
            raise MeshError(
                f"{name}: the ASCII PLY body holds something other than numbers; fix the file."
            ) from None
        super().__init__(len(self.tokens), name)

    def size(self, dtype: str) -> int:
        return 1

    def count_one(self, position: int, dtype: str) -> int:
        return int(self.tokens[position])

    def take(self, positions, dtype: str) -> np.ndarray:
        self._check(int(positions.max()) + 1 if len(positions) else 0)
        return self.tokens[positions].astype(dtype)


class _Binary(_Body):
    """A binary body: one unit per byte, values in the file's byte order."""

    def __init__(self, data: bytes, start: int, endian: str, name: str):
        self.bytes, self.endian = np.frombuffer(data, np.uint8, offset=start), endian
        super().__init__(len(self.bytes), name)

    def size(self, dtype: str) -> int:
        return np.dtype(dtype).itemsize

    def _fixed_rows(self, layout: list, starts: np.ndarray) -> dict:
        # One structured view of the rows: a gather per byte is 20 times slower on large meshes.
        e, fields = self.endian, []
        for p, _, n in layout:
            if p.count_dtype is not None:
                fields.append((f"{p.name} count", e + p.count_dtype))
            fields.append((p.name, e + p.dtype) if p.count_dtype is None else
                          (p.name, e + p.dtype, (n,)))
        rows = np.frombuffer(self.bytes, np.dtype(fields), len(starts), int(starts[0]))
        return {
            p.name: rows[p.name].astype(p.dtype) if p.count_dtype is None
            else (rows[p.name].astype(p.dtype).ravel(), np.full(len(starts), n))
            for p, off, n in layout
        }

    def count_one(self, position: int, dtype: str) -> int:
        # Plain bytes: a numpy read per row would make the row-by-row path several times slower.
        raw = self.bytes[position:position + self.size(dtype)].tobytes()
        order = "little" if self.endian == "<" else "big"
        return int.from_bytes(raw, order, signed=dtype.startswith("i"))

    def take(self, positions, dtype: str) -> np.ndarray:
        width = self.size(dtype)
        self._check(int(positions.max()) + width if len(positions) else 0)
        raw = self.bytes[np.asarray(positions)[:, None] + np.arange(width)]
        return raw.view(np.dtype(self.endian + dtype)).ravel().astype(dtype)
