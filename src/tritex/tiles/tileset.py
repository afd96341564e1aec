"""A tile set: its conditions, its tiles' signatures and corner materials, and the atlas."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._numba import njit
from ..errors import ParameterError
from .atlas import tile_frame, tile_to_px


@dataclass(frozen=True)
class TileSet:
    """Tiles packed in one atlas (shared/DESIGN.md section 3).

    Attributes
    ----------
    conditions : ConditionSet
    atlas : (h, w, 3) uint8
        The atlas image, row 0 at the top.
    corners_px : (k, 3, 2) float64
        Pixel positions (x right, y down, pixel centres at +0.5) of each tile's corners
        c0, c1, c2; a tile's content is the affine image of tile space through them.
    signatures : (k, 3) int64
        Labels of each tile's edges 0, 1, 2.
    corner_materials : (k, 3) int64
        Material of each tile's corners.
    tile_size_px : int
        Tile edge length in atlas pixels.
    gutter_px : int
        Width of the band around each tile holding the continuation of its content.
    generator : dict
        How the set was made (kind, preset, parameters, seed), written to ``tileset.json``.
    """

    conditions: object
    atlas: np.ndarray
    corners_px: np.ndarray
    signatures: np.ndarray
    corner_materials: np.ndarray
    tile_size_px: int
    gutter_px: int
    generator: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.signatures)

    def atlas_uv(self, tile, rotation, points) -> np.ndarray:
        """Atlas UVs of points given in a patch's tile space.

        A patch whose corner ``j`` sits at tile-space corner ``c_j`` shows tile ``tile`` turned
        by ``rotation``: patch corner ``j`` maps to the tile's corner ``(j + rotation) % 3``
        (shared/DESIGN.md section 2), and the point through the tile's ``corners_px``.

        Parameters
        ----------
        tile : int or (n,) int
            Tile index per point (a scalar applies to all).
        rotation : int or (n,) int
            Rotation in {0, 1, 2} per point.
        points : (n, 2) float
            Points in the patch's tile space (the corners are ``(0, 0), (1, 0),
            (1/2, sqrt(3)/2)``).

        Returns
        -------
        (n, 2) float64
            ``(u, v)`` in [0, 1]: ``u = x_px / width``, ``v = y_px / height`` (glTF: v down
            from the top of the image).
        """
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        n = len(pts)
        tile = np.broadcast_to(np.asarray(tile, dtype=np.int64), (n,))
        rot = np.broadcast_to(np.asarray(rotation, dtype=np.int64), (n,))
        if n and (tile.min() < 0 or tile.max() >= len(self)):
            raise ParameterError(
                f"parameter 'tile' - values {tile.min()}-{tile.max()} are outside the range of "
                f"0-{len(self) - 1}"
            )
        if n and (rot.min() < 0 or rot.max() > 2):
            raise ParameterError(
                f"parameter 'rotation' - values {rot.min()}-{rot.max()} are outside the range "
                "of 0-2"
            )
        h, w = self.atlas.shape[:2]
        # Patch corner j is tile corner (j + r) % 3; each (tile, rotation) is one affine map
        # of tile space, applied point by point (gathering three corners per point made
        # 480 MB of temporaries for the 10M corners of a 1.6M-face mesh).
        turned = self.corners_px[:, (np.arange(3)[None, :] + np.arange(3)[:, None]) % 3]
        maps = tile_frame(turned.reshape(-1, 3, 2) / np.array([w, h], dtype=np.float64))
        return njit(_apply_maps)(maps, np.ascontiguousarray(3 * tile + rot), pts)

    def save(self, folder):
        """Write ``tileset.json`` and ``atlas.png`` into ``folder``; returns the json path."""
        from .tileset_io import save_tileset

        return save_tileset(self, folder)

    def tile_px(self, tile: int, points) -> np.ndarray:
        """(n, 2) float64 pixel positions of tile-space points in tile ``tile`` (no rotation)."""
        return tile_to_px(self.corners_px[tile], points)


def _apply_maps(maps, which, points):
    out = np.zeros((len(points), 2))
    for i in range(len(points)):
        m = maps[which[i]]
        for d in range(2):
            out[i, d] = m[0, d] + points[i, 0] * m[1, d] + points[i, 1] * m[2, d]
    return out
