"""Optimal seams between image sources on a pixel grid: alpha-expansion graph cuts (Boykov,
Veksler and Zabih 2001) with the texture seam cost of Kwatra et al. (2003).

Every pixel takes its colour from one of ``L`` sources, all defined over the whole grid. Two
4-neighbours ``p, q`` labelled ``a`` and ``b`` pay

    V_pq(a, b) = |C_a(p) - C_b(p)| + |C_a(q) - C_b(q)| + penalty * [a != b]

(Euclidean norm over channels): what an observer sees change across the seam. For each pair
of pixels this is a metric on labels, so each expansion move ("keep your label or take
``alpha``") is a submodular binary problem, solved exactly by one max-flow (PyMaxflow). Each
pixel may be restricted to a subset of labels (forced regions: edge bands, corners).
"""

from __future__ import annotations

import numpy as np

from ..tolerances import GRAPHCUT_INFINITY

_RIGHT = np.array([[0, 0, 0], [0, 0, 1], [0, 0, 0]])
_DOWN = np.array([[0, 0, 0], [0, 0, 0], [0, 1, 0]])


def expand_labels(colours, allowed, labels, *, cycles: int = 2, penalty: float = 0.0,
                  detail: float = 0.0):
    """Minimise the seam energy by alpha-expansion, from a labelling that obeys ``allowed``.

    Parameters
    ----------
    colours : (L, h, w, c) float
        Each source's colour at every pixel.
    allowed : (L, h, w) bool
        Which labels each pixel may take; pixels allowed no label are outside the grid (they
        keep their label and cut nothing).
    labels : (h, w) int
        The starting labelling; ``allowed[labels[p], p]`` must hold where any label is allowed.
    cycles : int
        Passes over all labels.
    penalty : float
        Extra cost of every cut edge (shortens seams).
    detail : float
        If positive, the colour part of ``V_pq(a, b)`` is scaled by ``detail / (detail + G_a +
        G_b)``, ``G_l = |C_l(p) - C_l(q)|`` (Kwatra et al.'s gradient weighting): a seam through
        busy detail costs no more than one through a flat region, so seams do not gather where
        both sources are flat.

    Returns
    -------
    labels : (h, w) int64
    energy : float
        The seam energy of the result.

    Examples
    --------
    Two sources agree on pixels 2 and 3 only; the seam moves there from pixels 0|1:

    >>> c = np.zeros((2, 1, 5, 1)); c[1, 0, [0, 1, 4]] = 1.0
    >>> ok = np.ones((2, 1, 5), bool); ok[1, :, 0] = False; ok[0, :, 4] = False
    >>> expand_labels(c, ok, np.array([[0, 1, 1, 1, 1]]))[0].tolist()
    [[0, 0, 0, 1, 1]]
    """
    colours = np.asarray(colours, dtype=np.float64)
    allowed = np.asarray(allowed, dtype=bool)
    labels = np.asarray(labels, dtype=np.int64).copy()
    n_labels = colours.shape[0]
    inside = allowed.any(axis=0)
    rows, cols = np.indices(labels.shape)
    energy = _energy(colours, labels, inside, penalty, detail)
    for _ in range(cycles):
        improved = False
        for alpha in range(n_labels):
            if not allowed[alpha].any():
                continue
            cur = colours[labels, rows, cols]  # (h, w, c) current colours
            take = _expansion(colours, (labels, cur), alpha, allowed[alpha] & inside,
                              (inside, penalty, detail))
            if not take.any():
                continue
            trial = np.where(take, alpha, labels)
            e_trial = _energy(colours, trial, inside, penalty, detail)
            if e_trial < energy - 1e-9:
                labels, energy, improved = trial, e_trial, True
        if not improved:
            break
    return labels, energy


def seam_mask(labels, inside) -> np.ndarray:
    """(h, w) bool: pixels of ``inside`` with a 4-neighbour in ``inside`` labelled otherwise."""
    out = np.zeros(labels.shape, dtype=bool)
    for axis in (0, 1):
        p, q = _pair_slices(axis)
        cut = (labels[p] != labels[q]) & inside[p] & inside[q]
        out[p] |= cut
        out[q] |= cut
    return out


def _pair_slices(axis: int):
    if axis == 1:
        return (slice(None), slice(None, -1)), (slice(None), slice(1, None))
    return (slice(None, -1), slice(None)), (slice(1, None), slice(None))


def _add_unary(cost0, cost1, where, k) -> None:
    """Add ``k * x`` (x = 1: take alpha) to the pixels ``where``, as non-negative capacities."""
    cost1[where] += np.maximum(k, 0.0)
    cost0[where] += np.maximum(-k, 0.0)


def _expansion_terms(colours, labels, cur, new, alpha, axis, inside, penalty, detail):
    """For each neighbour pair along ``axis``: V(l_p, l_q), V(l_p, alpha), V(alpha, l_q)."""
    p, q = _pair_slices(axis)
    lp, lq = labels[p], labels[q]
    rows, cols = np.indices(labels.shape)
    # Colour of q's label at p, and of p's label at q.
    cq_at_p = colours[lq, rows[p], cols[p]]
    cp_at_q = colours[lp, rows[q], cols[q]]
    both = inside[p] & inside[q]

    def norm(x):
        return np.sqrt((x * x).sum(axis=-1))

    g_p = norm(cur[p] - cp_at_q)  # each label's own step across the pair
    g_q = norm(cq_at_p - cur[q])
    g_new = norm(new[p] - new[q])
    a = (norm(cur[p] - cq_at_p) + norm(cp_at_q - cur[q])) * _weight(detail, g_p, g_q)
    b = (norm(cur[p] - new[p]) + norm(cp_at_q - new[q])) * _weight(detail, g_p, g_new)
    c = (norm(new[p] - cq_at_p) + norm(new[q] - cur[q])) * _weight(detail, g_new, g_q)
    a = a + penalty * (lp != lq)
    b = b + penalty * (lp != alpha)
    c = c + penalty * (lq != alpha)
    return a * both, b * both, c * both


def _weight(detail: float, g_a, g_b):
    """Gradient weighting of a seam's colour cost (1 when ``detail`` is 0)."""
    if detail <= 0:
        return 1.0
    return detail / (detail + g_a + g_b)


def _expansion(colours, current, alpha: int, may, seam) -> np.ndarray:
    """(h, w) bool: the pixels that take ``alpha`` in the minimum cut of one expansion move.

    ``current`` is ``(labels (h, w), their colours (h, w, c))``, ``may`` the pixels allowed
    ``alpha``, ``seam`` ``(inside, penalty, detail)`` as :func:`expand_labels`'s.
    """
    import maxflow

    labels, cur = current
    inside, penalty, detail = seam
    new = colours[alpha]
    cost1 = np.zeros(labels.shape)  # paid when a pixel takes alpha
    cost0 = np.zeros(labels.shape)  # paid when it keeps its label
    graph = maxflow.Graph[float]()
    nodes = graph.add_grid_nodes(labels.shape)
    for axis, structure in ((1, _RIGHT), (0, _DOWN)):
        # E(keep, keep), E(keep, alpha), E(alpha, keep); E(alpha, alpha) = 0
        a_, b_, c_ = _expansion_terms(colours, labels, cur, new, alpha, axis, inside, penalty,
                                      detail)
        p, q = _pair_slices(axis)
        _add_unary(cost0, cost1, p, c_ - a_)
        _add_unary(cost0, cost1, q, -c_)
        w = np.zeros(labels.shape)
        w[p] = np.maximum(b_ + c_ - a_, 0.0)  # >= 0: V is a metric
        graph.add_grid_edges(nodes, weights=w, structure=structure, symmetric=False)
    cost1[~may] = GRAPHCUT_INFINITY
    graph.add_grid_tedges(nodes, cost1, cost0)
    graph.maxflow()
    return graph.get_grid_segments(nodes) & may


def _energy(colours, labels, inside, penalty, detail) -> float:
    rows, cols = np.indices(labels.shape)
    total = 0.0

    def norm(x):
        return np.sqrt((x * x).sum(axis=-1))

    for axis in (0, 1):
        p, q = _pair_slices(axis)
        lp, lq = labels[p], labels[q]
        pp, pq = colours[lp, rows[p], cols[p]], colours[lp, rows[q], cols[q]]
        qp, qq = colours[lq, rows[p], cols[p]], colours[lq, rows[q], cols[q]]
        diff = (norm(pp - qp) + norm(pq - qq)) * _weight(detail, norm(pp - pq), norm(qp - qq))
        total += float(((diff + penalty * (lp != lq)) * (inside[p] & inside[q])).sum())
    return total
