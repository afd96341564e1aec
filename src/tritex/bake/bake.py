"""The whole bake: tile an internal copy of the user's mesh, then paint the result into the
user's own UV layout (or one made for it), the mesh itself untouched.

    result = tritex.bake("spot.obj", "cells", size=1024, seed=0)
    result = tritex.bake("spot.obj", look=Look(edge_length=0.05, conditions=3))
    result.save("spot-baked.glb")
    result.report["bake"]
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..progress import Stages
from .look import checked_look
from .options import BakeOptions, check_uv_mode


@dataclass(frozen=True, eq=False)
class BakeResult:
    """What :func:`bake` made.

    Attributes
    ----------
    mesh : UserMesh
        The user's mesh as read (with the automatic layout when ``uv="auto"``).
    image : (size, size, 3) uint8
        The baked base-colour texture, row 0 at the top (glTF v = 0).
    uv_mode : {"existing", "auto"}
        Which layout was baked into.
    tiled : Result
        The internal tiling (:func:`tritex.texture` on the validated copy).
    report : dict
        The tiling's report (shared/DESIGN.md section 4) with a ``bake`` block: size,
        padding, uv mode, faces in and out, texel counts, shells, timings.
    notes : tuple of str
        Sentences the user should read (mirrored or overlapping shells, a lowered density).
    """

    mesh: object
    image: np.ndarray
    uv_mode: str
    tiled: object
    report: dict
    notes: tuple = ()

    def save(self, path) -> list[Path]:
        """Write the mesh with the baked texture: ``.glb`` (a glTF input keeps every node,
        accessor, skin, morph target and animation), ``.obj`` (+ ``.mtl``, ``.png``; OBJ input
        only), or ``.png`` (the image alone). Each file is written atomically, after all of
        them are encoded.

        Returns the files written.
        """
        from .write import encode_outputs, write_all

        return write_all(encode_outputs(self, Path(path)))

    def textured(self):
        """The baked mesh as a :class:`~tritex.export.textured_mesh.TexturedMesh` (for
        renders)."""
        from ..export.textured_mesh import TexturedMesh
        from ..mesh.mesh import vertex_normals

        m = self.mesh
        normals = m.normals if m.normals is not None else vertex_normals(m.positions,
                                                                         m.triangles)
        return TexturedMesh(m.positions, normals, m.uv, np.zeros(len(m.positions), np.int64),
                            m.triangles, self.image)

    def render(self, path, *, size: int = 512, views=None) -> Path:
        """A PNG contact sheet of the baked mesh (as :meth:`tritex.Result.render`)."""
        from ..render.contact_sheet import FOUR_VIEWS, render_contact_sheet

        return render_contact_sheet(self.textured(), path, size=size, views=views or FOUR_VIEWS)


def bake(mesh, tiles=None, *, uv=None, size=None, padding=None, scale=None, seed=None,
         look=None, options=None, stages=None) -> BakeResult:
    """Texture ``mesh`` as :func:`tritex.texture` does and bake the result into its UVs.

    Parameters
    ----------
    mesh : str, os.PathLike or UserMesh
        A .glb, .gltf or .obj file, or a ``UserMesh``
        (``tritex.bake.user_mesh.arrays_user_mesh`` makes one of arrays).
    tiles : TileSet, str or os.PathLike, optional
        As for :func:`tritex.texture` (None: its default).
    uv : {"existing", "auto"}, optional
        Bake into the mesh's UVs (glTF TEXCOORD_0, OBJ ``vt``; the default when it has them)
        or into a layout made by xatlas (the default otherwise).
    size, padding : int, optional
        Override :attr:`BakeOptions.size` and :attr:`BakeOptions.padding`.
    scale, seed : optional
        Override :attr:`Look.scale` and :attr:`Look.seed`.
    look : Look, optional
        The rest of what :func:`tritex.texture` takes (size controls, conditions, tile size,
        materials, material map, stage options).
    options : BakeOptions, optional
    stages : Stages, optional
        Progress display and timings.

    Returns
    -------
    BakeResult

    Raises
    ------
    MeshError
        A file that cannot be read, or a mesh with no surface (point cloud, zero area).
    ParameterError
        A parameter out of range, or ``uv="existing"`` on a mesh without UVs.
    """
    from ..mesh import mesh_from_arrays
    from ..pipeline import texture
    from .image import bake_image

    options = _checked_options(options, size=size, padding=padding)
    look = checked_look(look, scale=scale, seed=seed)
    check_uv_mode(uv)
    stages = stages or Stages(quiet=True)
    user, mode = _read(mesh, uv, stages)
    with stages.stage("validate", "validating a copy to tile"):
        copy = mesh_from_arrays(user.positions, user.triangles, user.name)
    extra = {} if tiles is None else {"tiles": tiles}
    tiled = texture(mesh=copy, stages=stages, **extra, **look.texture_arguments())
    notes = list(tiled.notes)
    if mode == "auto":
        user, note = _unwrapped(user, tiled, options, stages)
        notes += [note] if note else []
    with stages.stage("bake", f"baking {options.size} x {options.size} texels"):
        baked = bake_image(tiled, user.positions, user.triangles, user.uv, options, user.name)
    sentence = shells_sentence(user.name, baked.figures)
    notes += [sentence] if sentence else []
    report = dict(tiled.report)
    report["bake"] = {"size": options.size, "padding": options.padding, "uv": mode,
                      "samples": options.samples, "faces_in": int(user.faces),
                      "faces_out": int(user.faces), **baked.figures,
                      "timings_s": {k: round(float(stages.timings.get(k, 0.0)), 4)
                                    for k in ("read", "validate", "unwrap", "bake")}}
    return BakeResult(user, baked.image, mode, tiled, report, tuple(notes))


def _checked_options(options, **overrides) -> BakeOptions:
    """``options`` (None: the defaults) with the ``overrides`` that are not None, validated
    again."""
    options = options or BakeOptions()
    if not isinstance(options, BakeOptions):
        raise ParameterError(f"parameter 'options' - value '{options!r}' is not a BakeOptions")
    changes = {k: v for k, v in overrides.items() if v is not None}
    return dataclasses.replace(options, **changes)  # validated again by __post_init__


def _read(mesh, uv, stages):
    """The :class:`UserMesh` and the uv mode it is baked with."""
    from .user_mesh import UserMesh, read_user_mesh

    with stages.stage("read", "reading the mesh and its UVs"):
        user = mesh if isinstance(mesh, UserMesh) else read_user_mesh(mesh)
    mode = uv or ("existing" if user.uv is not None else "auto")
    if mode == "existing" and user.uv is None:
        raise ParameterError(
            f"parameter 'uv' - value 'existing' but {user.name} has no UVs (no TEXCOORD_0 / vt); "
            "bake with --uv auto"
        )
    return user, mode


def _unwrapped(user, tiled, options, stages):
    """``user`` laid out by xatlas at the tile atlas's density (or what fits), and a note
    when the density had to be lowered."""
    from .unwrap import unwrap

    wanted = options.auto_density * tiled.tileset.tile_size_px / tiled.texture_mesh.edge_length
    with stages.stage("unwrap", "unwrapping (xatlas)"):
        layout = unwrap(user.positions, user.triangles, options.size, wanted, options.padding,
                        user.name)
    note = None
    if layout.texels_per_unit < 0.95 * wanted:
        note = (f"{user.name}: the automatic layout holds {layout.texels_per_unit / wanted:.0%} "
                f"of the tile atlas's texel density at {options.size} px (features softer than "
                f"in the atlas); a --size of "
                f"{_power_of_two(options.size * wanted / layout.texels_per_unit)} keeps them")
    return user.with_unwrap(layout), note


def _power_of_two(x: float) -> int:
    return int(2 ** np.ceil(np.log2(max(x, 1.0))))


def shells_sentence(name: str, figures: dict) -> str | None:
    """One sentence on mirrored and overlapping UV shells, or None when there are none."""
    mirrored, overlapping = figures["mirrored_shells"], figures["overlapping_shells"]
    if not mirrored and not overlapping:
        return None
    parts = []
    if mirrored:
        parts.append(f"{mirrored} are mirrored (their texture shows mirrored)")
    if overlapping:
        parts.append(f"{overlapping} overlap another (sharing {figures['shared_texels']:,} "
                     "texels, which show the same colour on both)")
    return (f"{name}: of {figures['shells']} UV shells, {' and '.join(parts)}; baked as they "
            "are")
