"""Boundary conditions: edge types, their labels and complements, node materials, and the
signatures a complete tile set needs (paper section 2.3; shared/DESIGN.md section 2).

A condition *label* is an integer ``0..n-1``. An oriented edge type ``k`` owns two labels,
``E_k = 2k`` and ``Ē_k = 2k + 1`` (each the other's complement); a symmetric edge type owns one
label, its own complement. Oriented types are numbered first, so ``complement(c) == c ^ 1`` for
every oriented label. Each edge type has end materials ``(m_start, m_end)`` for its ``E`` side;
``Ē`` swaps them, and a symmetric type needs ``m_start == m_end``.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, TileSetError, check_range
from .limits import TILE_MAX_CONDITIONS, TILE_MAX_MATERIALS


@dataclass(frozen=True)
class EdgeType:
    """One kind of edge strip.

    Attributes
    ----------
    symmetric : bool
        The strip is its own 180-degree rotation: one label instead of two.
    ends : tuple of int
        Materials ``(m_start, m_end)`` at the start and end of its ``E`` side.
    """

    symmetric: bool = False
    ends: tuple = (0, 0)


class ConditionSet:
    """Edge types, their labels, and the materials at their ends.

    Parameters
    ----------
    edge_types : sequence of EdgeType
        At least one; oriented types get labels first (two each), then symmetric ones.
    materials : sequence of str
        Material names, indexed by the integers in ``EdgeType.ends``.

    Attributes
    ----------
    count : int
        Number of labels ``n``.
    complement : (n,) int64
        ``complement[c]`` is the label on the other side of an edge labelled ``c``.
    label_type : (n,) int64
        The edge type owning each label.
    flipped : (n,) bool
        Whether the label is a ``Ē`` side (the strip turned 180 degrees).
    start_material, end_material : (n,) int64
        Material at the start and end of an edge carrying each label, in the direction of the
        tile edge (corner ``i`` to corner ``i + 1``).

    Examples
    --------
    >>> ConditionSet.from_count(2).signatures().tolist()
    [[0, 0, 0], [0, 0, 1], [0, 1, 1], [1, 1, 1]]
    """

    def __init__(self, edge_types, materials=("default",)):
        self.materials = tuple(str(m) for m in materials)
        self.edge_types = _ordered_types(edge_types, len(self.materials))
        labels = []  # (type, flipped)
        for k, t in enumerate(self.edge_types):
            labels.append((k, False))
            if not t.symmetric:
                labels.append((k, True))
        self.count = len(labels)
        check_range("conditions", self.count, 1, TILE_MAX_CONDITIONS, integer=True)
        self.label_type = np.array([k for k, _ in labels], dtype=np.int64)
        self.flipped = np.array([f for _, f in labels], dtype=bool)
        ends = np.array([self.edge_types[k].ends for k, _ in labels], dtype=np.int64)
        ends[self.flipped] = ends[self.flipped][:, ::-1]
        self.start_material, self.end_material = ends[:, 0].copy(), ends[:, 1].copy()
        comp = np.arange(self.count, dtype=np.int64)
        oriented = ~np.array([self.edge_types[k].symmetric for k, _ in labels])
        comp[oriented] ^= 1
        self.complement = comp

    # -- constructors -------------------------------------------------------------------------

    @classmethod
    def from_count(cls, n: int) -> ConditionSet:
        """``n`` labels and no materials: ``n // 2`` oriented types, plus one symmetric if odd.

        Parameters
        ----------
        n : int
            Number of labels, 1 to ``TILE_MAX_CONDITIONS``.
        """
        check_range("conditions", n, 1, TILE_MAX_CONDITIONS, integer=True)
        return cls(_types_for(n, 0, 0))

    @classmethod
    def with_materials(cls, materials, n: int = 1) -> ConditionSet:
        """Node materials: ``n`` labels between two nodes of one material, and for every pair of
        different materials ``max(1, n // 2)`` oriented types (one label per direction).

        With 2 materials and ``n = 1`` (one symmetric condition per material) this is the
        paper's forest-and-ground set of 4 tiles (section 2.3, Figure 5).

        Parameters
        ----------
        materials : sequence of str
            Material names, 1 to ``TILE_MAX_MATERIALS`` of them, distinct.
        n : int
            Labels per single-material edge, at least 1.
        """
        materials = [str(m) for m in materials]
        check_range("materials", len(materials), 1, TILE_MAX_MATERIALS, integer=True)
        if len(set(materials)) != len(materials):
            raise ParameterError(f"parameter 'materials' - value '{materials}' repeats a name")
        check_range("conditions", n, 1, TILE_MAX_CONDITIONS, integer=True)
        types = []
        for a in range(len(materials)):
            types += _types_for(n, a, a)
        for a, b in itertools.combinations(range(len(materials)), 2):
            types += [EdgeType(False, (a, b))] * max(1, n // 2)
        return cls(types, materials)

    # -- queries ------------------------------------------------------------------------------

    def signatures(self) -> np.ndarray:
        """Every consistent signature up to rotation, each in canonical form.

        Returns
        -------
        (s, 3) int64
            Lexicographically smallest rotation of each signature, rows sorted. Without
            materials ``s = (n³ + 2n) / 3``.
        """
        n = self.count
        sig = np.array(list(itertools.product(range(n), repeat=3)), dtype=np.int64)
        ok = np.ones(len(sig), dtype=bool)
        for i in range(3):  # edge i ends where edge i+1 starts: corner i+1's material
            ok &= self.end_material[sig[:, i]] == self.start_material[sig[:, (i + 1) % 3]]
        return np.unique(canonical(sig[ok]), axis=0)

    def corner_materials(self, signature) -> np.ndarray:
        """(3,) int64 material of tile corners 0, 1, 2 (corner i starts edge i)."""
        sig = self.check_signature(signature)
        return self.start_material[sig]

    def check_signature(self, signature) -> np.ndarray:
        """``signature`` as a (3,) int64 array, or TileSetError if not a consistent one."""
        sig = np.asarray(signature, dtype=np.int64).reshape(-1)
        if sig.shape != (3,) or sig.min() < 0 or sig.max() >= self.count:
            raise TileSetError(
                f"signature {list(signature)} needs 3 labels in 0-{self.count - 1}"
            )
        for i in range(3):
            if self.end_material[sig[i]] != self.start_material[sig[(i + 1) % 3]]:
                raise TileSetError(
                    f"signature {sig.tolist()} is inconsistent: edge {i} ends on material "
                    f"'{self.materials[self.end_material[sig[i]]]}' but edge {(i + 1) % 3} "
                    f"starts on '{self.materials[self.start_material[sig[(i + 1) % 3]]]}'"
                )
        return sig

    def labels_between(self, m_start: int, m_end: int) -> np.ndarray:
        """(k,) int64 labels an edge may carry from a node of ``m_start`` to one of ``m_end``."""
        hit = (self.start_material == m_start) & (self.end_material == m_end)
        return np.flatnonzero(hit).astype(np.int64)

    def label_name(self, c: int) -> str:
        """Short name of label ``c``: ``E0``, ``Ē0`` written ``E0'``, or ``S1`` (symmetric)."""
        k = int(self.label_type[c])
        if self.edge_types[k].symmetric:
            return f"S{k}"
        return f"E{k}'" if self.flipped[c] else f"E{k}"

    # -- serialisation ------------------------------------------------------------------------

    def to_json(self) -> dict:
        """The ``conditions`` block of ``tileset.json`` (``count`` and ``complement`` as in
        shared/DESIGN.md section 3, plus the edge types needed to rebuild the set)."""
        return {
            "count": self.count,
            "complement": self.complement.tolist(),
            "types": [
                {"symmetric": t.symmetric, "ends": list(t.ends)} for t in self.edge_types
            ],
        }

    @classmethod
    def from_json(cls, block: dict, materials) -> ConditionSet:
        """Rebuild from a ``conditions`` block; without ``types``, from ``complement`` alone."""
        try:
            count = int(block["count"])
            comp = [int(c) for c in block["complement"]]
        except (KeyError, TypeError, ValueError) as exc:
            raise TileSetError(f"tileset.json 'conditions' is malformed: {exc}") from None
        if "types" in block:
            types = [EdgeType(bool(t["symmetric"]), tuple(int(e) for e in t["ends"]))
                     for t in block["types"]]
        else:
            types = _types_from_complement(comp)
        cs = cls(types, materials)
        if cs.count != count or cs.complement.tolist() != comp:
            raise TileSetError(
                f"tileset.json 'conditions' is inconsistent: count {count} and complement "
                f"{comp} do not match its edge types"
            )
        return cs

    def __eq__(self, other):
        return (isinstance(other, ConditionSet) and self.materials == other.materials
                and self.edge_types == other.edge_types)

    def __hash__(self):
        return hash((self.materials, self.edge_types))

    def __repr__(self):
        return f"ConditionSet(count={self.count}, materials={list(self.materials)})"


def canonical(signatures) -> np.ndarray:
    """Lexicographically smallest rotation of each signature.

    Parameters
    ----------
    signatures : (s, 3) int

    Returns
    -------
    (s, 3) int64
    """
    sig = np.asarray(signatures, dtype=np.int64).reshape(-1, 3)
    rots = np.stack([np.roll(sig, -r, axis=1) for r in range(3)], axis=1)  # (s, 3, 3)
    n = int(sig.max(initial=0)) + 1
    keys = (rots * np.array([n * n, n, 1])).sum(axis=2)
    return rots[np.arange(len(sig)), keys.argmin(axis=1)]


def _types_for(n: int, a: int, b: int) -> list:
    """``n`` labels between materials a and b: oriented types, then a symmetric one if odd."""
    types = [EdgeType(False, (a, b))] * (n // 2)
    if n % 2:
        types.append(EdgeType(True, (a, b)))
    return types


def _ordered_types(edge_types, n_materials: int) -> tuple:
    types = tuple(edge_types)
    if not types:
        raise ParameterError("parameter 'edge_types' - value '()' needs at least one edge type")
    for t in types:
        if len(t.ends) != 2 or not all(0 <= int(e) < n_materials for e in t.ends):
            raise ParameterError(
                f"parameter 'edge_types' - ends {t.ends} must be materials in 0-{n_materials - 1}"
            )
        if t.symmetric and t.ends[0] != t.ends[1]:
            raise ParameterError(
                f"parameter 'edge_types' - a symmetric edge type cannot join two materials "
                f"{t.ends}: make it oriented"
            )
    # Oriented types first, so oriented labels are 2k, 2k+1 (shared/DESIGN.md section 2).
    return tuple(t for t in types if not t.symmetric) + tuple(t for t in types if t.symmetric)


def _types_from_complement(comp) -> list:
    types, c = [], 0
    while c < len(comp):
        if comp[c] == c:
            types.append(EdgeType(True))
            c += 1
        else:
            types.append(EdgeType(False))
            c += 2
    return types
