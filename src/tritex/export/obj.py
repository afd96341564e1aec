"""Wavefront OBJ + MTL + PNG of a textured mesh."""

from __future__ import annotations

from pathlib import Path

from ..io_atomic import atomic_path
from .textured_mesh import TexturedMesh, png_bytes


def write_obj(tm: TexturedMesh, path) -> list[Path]:
    """Write ``path`` (.obj), its ``.mtl`` and ``.png`` beside it, each atomically.

    OBJ texture coordinates have v up from the bottom of the image, so ``vt`` is ``1 - v``.

    Returns
    -------
    list of pathlib.Path
        The three files written.
    """
    obj = Path(path)
    mtl, png = obj.with_suffix(".mtl"), obj.with_suffix(".png")
    lines = [f"# tritex\nmtllib {mtl.name}\nusemtl tritex\n"]
    lines.append("".join(f"v {x:.17g} {y:.17g} {z:.17g}\n" for x, y, z in tm.positions))
    lines.append("".join(f"vt {u:.9g} {1.0 - v:.9g}\n" for u, v in tm.uv))
    lines.append("".join(f"vn {x:.7g} {y:.7g} {z:.7g}\n" for x, y, z in tm.normals))
    t = tm.triangles + 1
    lines.append("".join(
        f"f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}\n" for a, b, c in t.tolist()
    ))
    with atomic_path(png) as tmp:
        tmp.write_bytes(png_bytes(tm.atlas))
    with atomic_path(mtl) as tmp:
        tmp.write_text(
            f"newmtl tritex\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd {png.name}\n"
        )
    with atomic_path(obj) as tmp:
        tmp.write_text("".join(lines))
    return [obj, mtl, png]
