"""Pairs of fluents no plan step can make true together: layered h^2 reachability (Haslum and Geffner 2000;
Graphplan's fact mutexes without action mutexes), for the planner's redundant constraints.

The task is the planner's ground relaxed task of the relevant actions: each action with the fluents its
preconditions need true (a subset of its preconditions), the fluents it may add (conditional adds taken as
unconditional, a superset) and those it surely makes false (unconditional deletes it does not also add, a
subset). Each of these only lets more pairs be reached, so a pair found unreachable at layer k is false
together in every state a sequence of k actions reaches, whatever the rules' other conditions say.

Layer k holds the pairs (and single fluents, the diagonal) that some state after at most k steps may hold:
layer 0 the initial state's, layer k+1 adds for every action applicable in layer k (its preconditions
pairwise in layer k) each pair of two of its adds, and each pair of an add p with a fluent q that it may
keep (q not surely deleted, q with each precondition in layer k). Dense boolean matrices, one matrix
product per layer.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

import numpy as np

NEVER = -1  # the layer of a pair that no number of steps makes true together

# above this many cells a layer (actions x fluents x their precondition and add slots) the pairs are not
# computed: the constraints would cost more to find than they save
MAX_WORK = 5e7


def too_big(actions: int, fluents: int, slots: int = 4) -> bool:
    """Whether a task of this many actions and fluents (each action with `slots` preconditions and adds)
    is past MAX_WORK."""
    return actions * fluents * slots > MAX_WORK


def first_layers(
    init: Iterable[str],
    pre: Mapping[str, Sequence[str]],
    add: Mapping[str, Sequence[str]],
    deletes: Mapping[str, Sequence[str]],
    max_work: float = MAX_WORK,
) -> dict[tuple[str, str], int] | None:
    """For each pair (p, q), p < q, of fluents each reachable alone that are not true together in the
    initial state: the first layer that may hold both, or NEVER. None when the task is too big."""
    found = _pairs(init, pre, add, deletes, max_work, lambda layers: layers != 0)
    if found is None:
        return None
    fluents, layers, pairs = found
    return {(fluents[i], fluents[j]): int(layers[i, j]) for i, j in pairs}


def never(
    init: Iterable[str],
    pre: Mapping[str, Sequence[str]],
    add: Mapping[str, Sequence[str]],
    deletes: Mapping[str, Sequence[str]],
    max_work: float = MAX_WORK,
) -> list[tuple[str, str]] | None:
    """The pairs of first_layers that no layer reaches, sorted; None when the task is too big."""
    found = _pairs(init, pre, add, deletes, max_work, lambda layers: layers == NEVER)
    if found is None:
        return None
    fluents, _, pairs = found
    return [(fluents[i], fluents[j]) for i, j in pairs]


def _pairs(init, pre, add, deletes, max_work, which):
    """(fluents, their pairs' first layers, the index pairs i < j of fluents each reachable alone whose
    layer `which` picks), or None past max_work."""
    found = _pair_layers(init, pre, add, deletes, max_work)
    if found is None:
        return None
    fluents, layers, single = found
    rows, columns = np.nonzero(np.triu(which(layers), 1) & single[:, None] & single[None, :])
    return fluents, layers, list(zip(rows.tolist(), columns.tolist(), strict=True))


def _pair_layers(init, pre, add, deletes, max_work):
    """(fluents, their pairs' first layers, which are reachable alone), or None past max_work."""
    actions = sorted(set(pre) | set(add))
    init = set(init)
    fluents = sorted(init | {f for a in actions for f in (*pre.get(a, ()), *add.get(a, ()))})
    index = {f: i for i, f in enumerate(fluents)}
    pres, adds = (_slots(actions, index, m) for m in (pre, add))
    if not actions or len(actions) * len(fluents) * (pres.shape[1] + adds.shape[1]) > max_work:
        return None
    dels = np.zeros((len(actions), len(fluents) + 1), dtype=bool)
    for a, name in enumerate(actions):
        dels[a, [index[f] for f in deletes.get(name, ()) if f in index]] = True
    start = np.zeros(len(fluents), dtype=bool)
    start[[index[f] for f in init]] = True
    layers = _layers(start, pres, adds, dels[:, :-1])
    return fluents, layers, np.diag(layers) != NEVER


def _slots(actions: list[str], index: dict[str, int], rows: Mapping[str, Sequence[str]]) -> np.ndarray:
    """Each action's fluents as a row of indices, padded with len(index) (a fluent always true)."""
    width = max((len(rows.get(a, ())) for a in actions), default=0)
    m = np.full((len(actions), max(width, 1)), len(index), dtype=np.intp)
    for a, name in enumerate(actions):
        row = sorted({index[f] for f in rows.get(name, ())})
        m[a, : len(row)] = row
    return m


def _layers(start: np.ndarray, pres: np.ndarray, adds: np.ndarray, dels: np.ndarray) -> np.ndarray:
    """The first layer of every pair (the diagonal: every fluent), NEVER for those never reached."""
    n = len(start)
    reached = np.outer(start, start)
    layers = np.where(reached, 0, NEVER)
    added = np.zeros((len(adds), n + 1), dtype=bool)
    np.put_along_axis(added, adds, True, axis=1)
    added = added[:, :n]
    # the (fluent, action) pairs of the adds, by fluent, so that one reduction ORs each fluent's adders
    fluent, adder = np.nonzero(added.T)
    made_by, starts = np.unique(fluent, return_index=True)
    k = 0
    while True:
        k += 1
        padded = np.vstack([reached, np.ones((1, n), dtype=bool)])
        # compatible[a, q]: q is reachable, and reachable with each precondition of a
        compatible = padded[pres].all(axis=1) & np.diag(reached)[None, :]
        always = np.ones((len(pres), 1), dtype=bool)
        applicable = np.take_along_axis(np.hstack([compatible, always]), pres, 1).all(axis=1, keepdims=True)
        # an applicable action adds each of its adds with each fluent it keeps and each other add
        made = ((compatible & ~dels) | added) & applicable
        grown = np.zeros((n, n), dtype=bool)
        if len(adder):
            grown[made_by] = np.logical_or.reduceat(made[adder], starts, axis=0)
        grown |= reached | grown.T
        if (grown == reached).all():
            return layers
        layers[grown & ~reached] = k
        reached = grown


def groups(pairs: Iterable[tuple[str, str]]) -> list[list[str]]:
    """The pairs as groups of fluents of which at most one holds (a greedy clique cover): each pair in at
    least one group, each group sorted, the groups in the order they were found."""
    near: dict[str, set[str]] = {}
    for p, q in pairs:
        near.setdefault(p, set()).add(q)
        near.setdefault(q, set()).add(p)
    covered: set[tuple[str, str]] = set()
    out = []
    for p in sorted(near):
        for q in sorted(near[p]):
            if q < p or (p, q) in covered:
                continue
            group, open_ = [p, q], near[p] & near[q]
            while open_:
                best = max(sorted(open_), key=lambda f: len(near[f] & open_))
                group.append(best)
                open_ &= near[best]
            group.sort()
            covered.update((a, b) for i, a in enumerate(group) for b in group[i + 1 :])
            out.append(group)
    return out
