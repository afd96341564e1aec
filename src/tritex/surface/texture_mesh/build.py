"""The texture mesh laid over a surface at a chosen scale (paper sections 2.1 and 3.1 step 1;
shared/DESIGN.md section 1, step 2): the size controls resolved, then the remesher."""

from __future__ import annotations

import numpy as np

from ...errors import ParameterError, check_range
from ...mesh import Mesh
from .options import TextureMeshOptions
from .remesh import remesh_texture_mesh
from .triangulation import TextureMesh


def resolve_edge_length(mesh: Mesh, *, edge_length=None, scale=None, patches=None) -> float:
    """The target edge length ``L`` from exactly one of the three size controls.

    Parameters
    ----------
    mesh : Mesh
    edge_length : float, optional
        ``L`` in mesh units.
    scale : float, optional
        ``L`` as a fraction of the bounding-box diagonal, in (0, 1].
    patches : int, optional
        Target number of texture triangles, ``L = sqrt(area / (patches * sqrt(3) / 4))``.

    Returns
    -------
    float
        ``L`` in mesh units.
    """
    controls = (("edge_length", edge_length), ("scale", scale), ("patches", patches))
    given = {k: v for k, v in controls if v is not None}
    if len(given) != 1:
        names = ", ".join(given) or "none"
        raise ParameterError(
            f"give exactly one of 'edge_length', 'scale', 'patches' (got {names})"
        )
    if scale is not None:
        return check_range("scale", scale, 1e-4, 1.0) * mesh.diagonal
    if edge_length is not None:
        check_range("edge_length", edge_length, 1e-4 * mesh.diagonal, mesh.diagonal)
        return float(edge_length)
    check_range("patches", patches, 4, 10_000_000, integer=True)
    return float(np.sqrt(mesh.area / (patches * np.sqrt(3) / 4)))


def texture_mesh(
    mesh: Mesh, *, edge_length=None, scale=None, patches=None, seed: int = 0,
    refine_thin: bool = False, options: TextureMeshOptions | None = None,
) -> TextureMesh:
    """Lay a near-equilateral texture mesh over ``mesh``.

    Parameters
    ----------
    mesh : Mesh
        The input, from :func:`tritex.load_mesh`.
    edge_length, scale, patches :
        Exactly one size control; see :func:`resolve_edge_length`.
    seed : int
        Random seed (the result is deterministic given it).
    refine_thin : bool
        Make closed components denser (edge ``L / refine``) on parts thinner than
        ``thickness x L`` (:class:`ThinPartOptions`: fingers, ears), where geodesics between
        texture vertices ``L`` apart would cut across the limb; the texture there is finer
        than asked.
    options : TextureMeshOptions, optional
        The stage's knobs (defaults when not given).

    Returns
    -------
    TextureMesh
        With the topology of each component of ``mesh`` (Euler characteristic and boundary
        loops), boundary vertices on the input's boundary loops, every vertex on the surface.

    Raises
    ------
    ParameterError
        A size control out of range.
    MeshError
        The scale is too coarse for a component (the message gives the coarsest that works).
    """
    length = resolve_edge_length(mesh, edge_length=edge_length, scale=scale, patches=patches)
    check_range("seed", seed, 0, 2**32 - 1, integer=True)
    return remesh_texture_mesh(mesh, length, seed, refine_thin=bool(refine_thin),
                               options=options or TextureMeshOptions())
