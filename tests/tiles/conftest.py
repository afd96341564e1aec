"""Tile sets and triangle graphs shared by the tile tests (small, built once per session)."""

from __future__ import annotations

from functools import cache
from types import SimpleNamespace

import numpy as np

from tritex.tiles import generate_tileset
from tritex.tiles.sheets import hexagon_lattice

# Small tiles keep the tests fast: 64 px with a 4 px gutter (band 6.5 px, a tenth of the edge).
SMALL = {"tile_size": 64, "gutter": 4}


@cache
def small_tileset(kind="worley", preset=None, conditions=2, variants=1, materials=None, seed=0):
    return generate_tileset(kind, preset, conditions=conditions, variants=variants,
                            materials=materials, seed=seed, **SMALL)


def graph(triangles) -> SimpleNamespace:
    """A plain object with only ``triangles``, as :func:`tritex.tiles.assign` accepts."""
    return SimpleNamespace(triangles=np.asarray(triangles, dtype=np.int64))


@cache
def triangle_graphs():
    """Named triangle graphs: a planar hexagon patch, a closed icosphere, a fan of valence 9
    with a boundary, and two components of which one is a single triangle."""
    import trimesh

    _, hexagon, _ = hexagon_lattice(3)
    sphere = trimesh.creation.icosphere(subdivisions=2).faces
    fan = np.array([[0, 1 + k, 1 + (k + 1) % 9] for k in range(9)])
    two = np.vstack([hexagon_lattice(1)[1], [[100, 101, 102]]])
    return {"hexagon": hexagon, "sphere": sphere, "fan9": fan, "two_components": two}


def fake_tileset(conditions, variants: int = 1):
    sigs = np.repeat(conditions.signatures(), variants, axis=0)
    mats = np.stack([conditions.corner_materials(s) for s in sigs])
    return SimpleNamespace(conditions=conditions, signatures=sigs, corner_materials=mats)


def meeting_edges(conditions, signatures):
    """Every pair of tile edges that may meet: ``(a, b, (A_a, b_a), (A_b, b_b))``, tile indices
    and the maps laying a strip-frame point on edge i of tile a and edge j of tile b."""
    from tritex.tiles.frames import strip_transform

    for a, sa in enumerate(signatures):
        for b, sb in enumerate(signatures):
            for i in range(3):
                for j in range(3):
                    if conditions.complement[sa[i]] == sb[j]:
                        yield (a, b, strip_transform(i, conditions.flipped[sa[i]]),
                               strip_transform(j, conditions.flipped[sb[j]]))
