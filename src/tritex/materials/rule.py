"""Material rules over surface properties, e.g. ``"ground: slope > 35 or height > 0.7; forest:
else"``, evaluated softly so that materials change over a margin rather than at a line.

Grammar (case-insensitive)::

    rule      := clause (";" clause)*
    clause    := NAME ":" ( "else" | condition ( ("and" | "or") condition )* )
    condition := VARIABLE (">" | "<") NUMBER
    VARIABLE  := "height" | "slope" | "curvature"

``height`` is the position along the up axis scaled to [0, 1] over the mesh; ``slope`` the angle
in degrees between the surface normal and the up axis; ``curvature`` the mean curvature times
the bounding-box diagonal (positive on bumps). ``and`` binds tighter than ``or``. A vertex's
weight for a clause is a smooth step of each comparison (width :data:`MARGINS`), ``and`` the
minimum, ``or`` the maximum; ``else`` takes what the other clauses leave, ``1 - max``. Clauses
earlier in the rule win where several hold.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError

VARIABLES = ("height", "slope", "curvature")
# Soft margin of each variable: a comparison goes from 0 to 1 over this width.
MARGINS = {"height": 0.05, "slope": 5.0, "curvature": 0.5}
_CONDITION = re.compile(r"^\s*([a-z]+)\s*([<>])\s*(-?[0-9]*\.?[0-9]+)\s*$")


@dataclass(frozen=True)
class MaterialRule:
    """A parsed rule.

    Attributes
    ----------
    clauses : tuple of (str, tuple)
        ``(material, disjunction)``; a disjunction is a tuple of conjunctions, each a tuple of
        ``(variable, op, threshold)``; an empty disjunction means ``else``.
    """

    clauses: tuple

    @property
    def materials(self) -> tuple[str, ...]:
        """Material names in the order of the rule."""
        return tuple(name for name, _ in self.clauses)

    def weights(self, properties: dict) -> np.ndarray:
        """(n, m) float64 probabilities per vertex and material (rows sum to 1).

        Parameters
        ----------
        properties : dict of str to (n,) float
            ``height``, ``slope`` and ``curvature`` per vertex.
        """
        n = len(next(iter(properties.values())))
        out = np.zeros((n, len(self.clauses)))
        taken = np.zeros(n)
        for j, (_, disjunction) in enumerate(self.clauses):
            if not disjunction:
                w = np.ones(n)
            else:
                w = np.max([np.min([_soft(properties[v], op, t, MARGINS[v]) for v, op, t in conj],
                                   axis=0) for conj in disjunction], axis=0)
            out[:, j] = np.minimum(w, 1.0 - taken)
            taken += out[:, j]
        total = out.sum(axis=1, keepdims=True)
        # Where no clause holds (no "else"), every material is equally likely.
        return np.where(total > 0, out / np.maximum(total, 1e-300), 1.0 / len(self.clauses))


def _soft(x, op, threshold, margin):
    z = (x - threshold) / margin
    if op == "<":
        z = -z
    return 0.5 * (1.0 + np.tanh(2.0 * z))


def parse_material_rule(text: str) -> MaterialRule:
    """Parse a rule such as ``"ground: slope > 35 or height > 0.7; forest: else"``.

    Raises
    ------
    ParameterError
        A malformed rule, naming the clause and what is wrong in it.
    """
    clauses, names = [], set()
    for raw in [c for c in text.split(";") if c.strip()]:
        if ":" not in raw:
            raise ParameterError(
                f"parameter 'material_rule' - clause '{raw.strip()}' has no 'name:'; write "
                "e.g. 'ground: slope > 35; forest: else'"
            )
        name, body = (part.strip() for part in raw.split(":", 1))
        if not name or name in names:
            raise ParameterError(
                f"parameter 'material_rule' - material name '{name}' is empty or repeated"
            )
        names.add(name)
        clauses.append((name, _disjunction(body.lower(), raw.strip())))
    if not clauses:
        raise ParameterError("parameter 'material_rule' - the rule is empty")
    return MaterialRule(tuple(clauses))


def _disjunction(body: str, clause: str) -> tuple:
    if body == "else":
        return ()
    out = []
    for part in re.split(r"\bor\b", body):
        conj = []
        for cond in re.split(r"\band\b", part):
            m = _CONDITION.match(cond)
            if not m or m.group(1) not in VARIABLES:
                raise ParameterError(
                    f"parameter 'material_rule' - '{cond.strip()}' in clause '{clause}' is not "
                    f"'VARIABLE > NUMBER' or 'VARIABLE < NUMBER' with VARIABLE one of "
                    f"{', '.join(VARIABLES)}"
                )
            conj.append((m.group(1), m.group(2), float(m.group(3))))
        out.append(tuple(conj))
    return tuple(out)
