"""A lower bound on the plan length: LM-cut (Helmert and Domshlak 2009) on the delete relaxation.

The relaxed task is what the planner's base program grounds: the relevant actions, each with the fluents
its preconditions need true and the fluents it may add (conditional adds taken as unconditional, other
preconditions dropped: every such change only relaxes further, so the bound stays admissible). Every
action costs one step. Pure Python, on plain data.
"""

from __future__ import annotations

import heapq
from collections.abc import Iterable, Mapping

_INIT, _GOAL = ("__init",), ("__goal",)  # fluents of the construction, not of any task


def lm_cut(
    state: Iterable, goal: Iterable, pre: Mapping[str, Iterable], add: Mapping[str, Iterable]
) -> int | None:
    """The LM-cut value from `state` to `goal` (None when the relaxed goal is unreachable).

    `pre` and `add` map each action to its precondition and add fluents (any hashable values)."""
    actions = sorted(set(pre) | set(add))
    pres = [tuple(pre.get(a, ())) or (_INIT,) for a in actions] + [tuple(goal) or (_INIT,)]
    adds = [tuple(add.get(a, ())) for a in actions] + [(_GOAL,)]
    costs = [1] * len(actions) + [0]
    init = {*state, _INIT}
    users: dict = {}
    for index, fluents in enumerate(pres):
        for f in set(fluents):
            users.setdefault(f, []).append(index)
    total = 0
    while True:
        hmax, chosen = _hmax(init, pres, adds, costs, users)
        if _GOAL not in hmax:
            return None
        if hmax[_GOAL] == 0:
            return total
        cut = _cut(init, pres, adds, costs, chosen)
        step = min(costs[i] for i in cut)
        total += step
        for i in cut:
            costs[i] -= step


def _hmax(init, pres, adds, costs, users):
    """h^max of every reachable fluent, and each reached action's precondition of highest h^max."""
    hmax: dict = {}
    waiting = [len(set(p)) for p in pres]
    chosen: dict[int, object] = {}
    queue = [(0, n, f) for n, f in enumerate(sorted(init, key=repr))]
    heapq.heapify(queue)
    counter = len(queue)
    while queue:
        value, _, fluent = heapq.heappop(queue)
        if fluent in hmax:
            continue
        hmax[fluent] = value
        for index in users.get(fluent, ()):
            waiting[index] -= 1
            if waiting[index] == 0:
                chosen[index] = fluent  # popped last, so of the highest h^max
                for added in adds[index]:
                    if added not in hmax:
                        counter += 1
                        heapq.heappush(queue, (value + costs[index], counter, added))
    return hmax, chosen


def _cut(init, pres, adds, costs, chosen) -> list[int]:
    """The actions of the cut between the goal zone (the fluents that reach the goal through zero-cost
    actions) and what the initial state reaches without entering it."""
    into: dict = {}
    for index in chosen:
        for added in adds[index]:
            into.setdefault(added, []).append(index)
    zone, stack = {_GOAL}, [_GOAL]
    while stack:
        for index in into.get(stack.pop(), ()):
            if costs[index] == 0 and chosen[index] not in zone:
                zone.add(chosen[index])
                stack.append(chosen[index])
    out_of: dict = {}
    for index, fluent in chosen.items():
        out_of.setdefault(fluent, []).append(index)
    seen, stack = set(init), list(init)
    cut = set()
    while stack:
        for index in out_of.get(stack.pop(), ()):
            for added in adds[index]:
                if added in zone:
                    cut.add(index)
                elif added not in seen:
                    seen.add(added)
                    stack.append(added)
    return sorted(cut)
