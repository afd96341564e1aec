"""A UV layout for a mesh that has none, by xatlas (its charting and packing)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import MeshError


@dataclass(frozen=True, eq=False)
class Unwrap:
    """An automatic UV layout.

    Attributes
    ----------
    vertex : (k,) int64
        Input vertex of each output vertex (vertices are split along chart seams).
    triangles : (m, 3) int64
        The input's triangles, in order, over the output vertices.
    uv : (k, 2) float64
        glTF convention (v down), in [0, 1].
    texels_per_unit : float
        Texel density packed (texels of the ``size`` image per mesh unit).
    charts : int
    """

    vertex: np.ndarray
    triangles: np.ndarray
    uv: np.ndarray
    texels_per_unit: float
    charts: int


def unwrap(positions: np.ndarray, triangles: np.ndarray, size: int, texels_per_unit: float,
           padding: int, name: str = "<mesh>") -> Unwrap:
    """Chart and pack ``positions`` (n, 3) / ``triangles`` (m, 3) into one ``size`` image.

    The density asked, ``texels_per_unit``, is lowered until the charts fit in one image (by
    the surface area first, then by 10% steps, charting again, while xatlas needs a second
    image).

    Parameters
    ----------
    positions : (n, 3) float
    triangles : (m, 3) int
    size : int
        Image edge in texels.
    texels_per_unit : float
        Wanted density.
    padding : int
        Texels kept between charts (the bake dilates into them).
    name : str
        Named in errors.

    Returns
    -------
    Unwrap
    """
    import xatlas

    v = np.ascontiguousarray(positions, np.float32)
    f = np.ascontiguousarray(triangles, np.uint32)
    p = positions[triangles]
    area = 0.5 * float(np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]),
                                      axis=1).sum())
    if not area > 0:
        raise MeshError(f"{name}: the mesh has no area; give a surface mesh.")
    # Charts fill about half the image once packed with gutters.
    density = min(texels_per_unit, np.sqrt(0.5 * size * size / area))
    atlas = xatlas.Atlas()
    atlas.add_mesh(v, f)
    for _ in range(12):
        pack = xatlas.PackOptions()
        pack.resolution = size
        pack.texels_per_unit = float(density)
        pack.padding = int(max(padding, 1))
        pack.bilinear = True
        atlas.generate(xatlas.ChartOptions(), pack)
        if atlas.atlas_count <= 1:
            break
        density *= 0.9
    else:
        raise MeshError(f"{name}: the automatic unwrap did not fit one {size} px image; give "
                        "a larger --size.")
    vmap, idx, uv = atlas[0]
    # Read as glTF UVs (v down) and written back as such: the image follows the layout.
    vertex, tris = np.asarray(vmap, np.int64), np.asarray(idx, np.int64).reshape(-1, 3)
    # xatlas leaves some charts mirrored (fix_winding or not); turning them over in place
    # would overlap their packed neighbours, so they are reported like a user's.
    uv = np.asarray(uv, np.float64)
    return Unwrap(vertex, tris, uv, float(density), int(atlas.chart_count))

