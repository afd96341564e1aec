"""Material probabilities per input vertex, and the materials the texture vertices take."""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from .rule import MaterialRule, parse_material_rule

MATERIAL_MODES = ("random", "probability", "argmax")
UP_AXES = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class MaterialMap:
    """Where each node material goes on the surface, and how texture vertices draw from it.

    Attributes
    ----------
    source : str, os.PathLike or MaterialRule
        ``"colors"`` (the mesh file's vertex colours), a ``.npy`` of weights per file vertex
        and material, or a rule such as ``"ground: slope > 35 or height > 0.7; forest: else"``
        (see :func:`material_probabilities`).
    mode : {"random", "probability", "argmax"}
        How a texture vertex's material is drawn (see :func:`texture_vertex_materials`).
    up : {"x", "y", "z"}
        The up axis of rules' height and slope.
    """

    source: str | PathLike | MaterialRule
    mode: str = "probability"
    up: str = "y"

    def __post_init__(self):
        _check_mode(self.mode)
        _axis(self.up)

    @staticmethod
    def of(value) -> MaterialMap | None:
        """``value`` as a :class:`MaterialMap` (a bare source takes the default mode and up
        axis); None stays None."""
        if value is None or isinstance(value, MaterialMap):
            return value
        return MaterialMap(value)


def surface_properties(mesh, up: str = "y") -> dict:
    """Per-vertex ``height`` (along ``up``, scaled to [0, 1]), ``slope`` (degrees between the
    normal and ``up``) and ``curvature`` (mean curvature x diagonal, positive on bumps).

    Returns
    -------
    dict of str to (n,) float64
    """
    import igl

    axis = _axis(up)
    v, f = mesh.vertices, mesh.faces
    h = v[:, axis]
    height = (h - h.min()) / max(float(np.ptp(h)), 1e-300)
    normals = mesh.vertex_normals
    slope = np.degrees(np.arccos(np.clip(normals[:, axis], -1.0, 1.0)))
    lap = igl.cotmatrix(v, f) @ v  # = -2 H n A per vertex
    area = np.asarray(igl.massmatrix(v, f, igl.MASSMATRIX_TYPE_VORONOI).diagonal())
    mean_curv = -0.5 * np.einsum("ij,ij->i", lap, normals) / np.maximum(area, 1e-300)
    return {"height": height, "slope": slope, "curvature": mean_curv * mesh.diagonal}


def material_probabilities(mesh, source, materials, *, key_colors=None, up: str = "y"):
    """(n, m) float64 probability of each material at each input vertex (rows sum to 1).

    Parameters
    ----------
    mesh : Mesh
        Loaded from a file (``mesh.name``) when ``source`` is ``"colors"`` or a ``.npy``.
    source : str, os.PathLike or MaterialRule
        ``"colors"`` (the file's vertex colours, each vertex going softly to the material of
        the nearest key colour), a ``.npy`` file of shape (file vertices, m) with non-negative
        weights, or a rule (see :mod:`tritex.materials.rule`) naming the materials.
    materials : sequence of str
        The tile set's material names, in its order.
    key_colors : (m, 3) float, optional
        RGB 0-255 of each material for ``"colors"``.
    up : {"x", "y", "z"}
        The up axis for rules.
    """
    names = list(materials)
    if isinstance(source, MaterialRule) or (isinstance(source, str) and ":" in source):
        rule = source if isinstance(source, MaterialRule) else parse_material_rule(source)
        unknown = [m for m in rule.materials if m not in names]
        if unknown or set(names) - set(rule.materials):
            raise ParameterError(
                f"parameter 'material_rule' - names materials {', '.join(rule.materials)} but "
                f"the tile set has {', '.join(names)}; name each material once"
            )
        w = rule.weights(surface_properties(mesh, up))
        return w[:, [rule.materials.index(m) for m in names]]
    if str(source) == "colors":
        if key_colors is None:
            raise ParameterError("parameter 'key_colors' - give one RGB colour per material")
        return _from_colors(mesh, np.asarray(key_colors, np.float64), len(names))
    path = Path(source)
    if path.suffix.lower() != ".npy" or not path.is_file():
        raise ParameterError(
            f"parameter 'material_map' - value '{source}' is not 'colors', a rule or an "
            "existing .npy file"
        )
    return _from_array(mesh, path, len(names))


def texture_vertex_materials(tm, probabilities: np.ndarray, mode: str):
    """What :func:`tritex.assign` takes as ``materials`` for the texture vertices of ``tm``.

    Parameters
    ----------
    tm : TextureMesh
    probabilities : (n, m) float
        Per input vertex.
    mode : {"random", "probability", "argmax"}
        ``random``: uniform (None); ``probability``: the (k, m) probabilities interpolated at
        each texture vertex; ``argmax``: the (k,) most likely material.
    """
    _check_mode(mode)
    if mode == "random":
        return None
    corners = tm.mesh.faces[tm.host_face]
    p = np.einsum("kj,kjm->km", tm.bary, probabilities[corners])
    return p if mode == "probability" else np.argmax(p, axis=1)


def _check_mode(mode: str) -> None:
    if mode not in MATERIAL_MODES:
        raise ParameterError(
            f"parameter 'material_mode' - value '{mode}' is not one of {', '.join(MATERIAL_MODES)}"
        )


def _axis(up: str) -> int:
    if up not in UP_AXES:
        raise ParameterError(f"parameter 'up' - value '{up}' is not one of x, y, z")
    return UP_AXES[up]


def _file_vertex_map(mesh):
    """(file vertices, 3) positions and each one's vertex in ``mesh`` (nearest, exact after
    the loader's weld)."""
    import trimesh
    from scipy.spatial import cKDTree

    loaded = trimesh.load(mesh.name, force="mesh", process=False)
    _, index = cKDTree(mesh.vertices).query(np.asarray(loaded.vertices))
    return loaded, index


def _scatter(mesh, index, values):
    """Average file-vertex ``values`` onto the mesh vertices they landed on."""
    out = np.zeros((len(mesh.vertices), values.shape[1]))
    count = np.zeros(len(mesh.vertices))
    np.add.at(out, index, values)
    np.add.at(count, index, 1)
    return out / np.maximum(count, 1)[:, None]


def _from_colors(mesh, keys, m):
    loaded, index = _file_vertex_map(mesh)
    colors = getattr(loaded.visual, "vertex_colors", None)
    if colors is None or len(colors) != len(loaded.vertices) or loaded.visual.kind != "vertex":
        raise ParameterError(
            f"parameter 'material_map' - '{mesh.name}' has no vertex colours; paint them, or "
            "give a .npy file or a rule"
        )
    if keys.shape != (m, 3):
        raise ParameterError(f"parameter 'key_colors' - shape {keys.shape}, expected ({m}, 3)")
    rgb = _scatter(mesh, index, np.asarray(colors, np.float64)[:, :3])
    d2 = ((rgb[:, None, :] - keys[None]) ** 2).sum(axis=2)
    # Softly nearest: a Gaussian of the distance, with a width a quarter of the closest keys'.
    gaps = [np.linalg.norm(keys[i] - keys[j]) for i in range(m) for j in range(i + 1, m)]
    sigma = 0.25 * max(min(gaps) if gaps else 255.0, 1.0)
    w = np.exp(-(d2 - d2.min(axis=1, keepdims=True)) / (2 * sigma * sigma))
    return w / w.sum(axis=1, keepdims=True)


def _from_array(mesh, path, m):
    try:
        a = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise ParameterError(
            f"parameter 'material_map' - '{path}' is not a readable .npy file ({exc})"
        ) from None
    loaded, index = _file_vertex_map(mesh)
    if a.ndim != 2 or a.shape != (len(loaded.vertices), m) or not np.isfinite(a).all() \
            or (a < 0).any():
        raise ParameterError(
            f"parameter 'material_map' - '{path}' holds shape {a.shape}; expected finite, "
            f"non-negative weights of shape ({len(loaded.vertices)}, {m}): one row per vertex "
            f"of {mesh.name}, one column per material"
        )
    w = _scatter(mesh, index, a.astype(np.float64))
    total = w.sum(axis=1, keepdims=True)
    return np.where(total > 0, w / np.maximum(total, 1e-300), 1.0 / m)
