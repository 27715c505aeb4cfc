"""Reference plans: weighted A* (f = g + 2·h) with the FF heuristic and helpful actions, on a grounded Task.

Lazy evaluation (a child inherits its parent's estimate) and helpful actions first keep the number of
heuristic calls small on the text domains. Plans are then shortened by action elimination.
Ties break by action name, so the same task always yields the same plan.
"""

from __future__ import annotations

import heapq
import itertools

from nesyc_cli.envs.pddl_engine import GroundAction, Task

INFINITY = float("inf")
WEIGHT = 2


class Relaxation:
    """Delete-relaxed unit operators: one per action and one per conditional effect."""

    def __init__(self, actions: list[GroundAction]):
        self.actions = actions
        self.units: list[tuple[int, tuple[int, ...], tuple[int, ...]]] = []
        for index, ga in enumerate(actions):
            if ga.add:
                self.units.append((index, tuple(sorted(ga.pos)), tuple(sorted(ga.add))))
            for ce in ga.cond:
                if ce.add:
                    self.units.append((index, tuple(sorted(ga.pos | ce.pos)), tuple(sorted(ce.add))))
        self.by_pre: dict[int, list[int]] = {}
        for u, (_, pre, _) in enumerate(self.units):
            for f in pre:
                self.by_pre.setdefault(f, []).append(u)
        self.no_pre = [u for u, (_, pre, _) in enumerate(self.units) if not pre]
        self.counts = [len(pre) for _, pre, _ in self.units]

    def evaluate(self, state: frozenset[int], goal: frozenset[int]) -> tuple[float, list[int]]:
        """FF estimate and the helpful actions (indices into `actions`) for one state."""
        missing = set(goal - state)
        if not missing:
            return 0, []
        level = dict.fromkeys(state, 0)
        supporter: dict[int, int] = {}
        counts = self.counts[:]
        frontier = list(state)
        ready = list(self.no_pre)
        depth = 0
        while missing:
            for f in frontier:
                for u in self.by_pre.get(f, ()):
                    counts[u] -= 1
                    if counts[u] == 0:
                        ready.append(u)
            if not ready:
                return INFINITY, []
            depth += 1
            frontier = []
            for u in ready:
                for f in self.units[u][2]:
                    if f not in level:
                        level[f] = depth
                        supporter[f] = u
                        frontier.append(f)
                        missing.discard(f)
            ready = []
        return self._extract(goal, level, supporter)

    def _extract(self, goal, level, supporter) -> tuple[float, list[int]]:
        chosen: set[int] = set()
        agenda = sorted((g for g in goal if level[g] > 0), key=lambda f: -level[f])
        seen = set(agenda)
        while agenda:
            f = agenda.pop()
            u = supporter[f]
            if u in chosen:
                continue
            chosen.add(u)
            for p in self.units[u][1]:
                if level[p] > 0 and p not in seen:
                    seen.add(p)
                    agenda.append(p)
        actions = {self.units[u][0] for u in chosen}
        helpful = sorted({self.units[u][0] for u in chosen if all(level[p] == 0 for p in self.units[u][1])})
        return len(actions), helpful


def plan(
    task: Task,
    state: frozenset[int],
    goal: frozenset[int] | None = None,
    goal_neg: frozenset[int] | None = None,
    max_expansions: int = 20000,
    relaxation: Relaxation | None = None,
) -> list[GroundAction] | None:
    """A plan from `state` to the goal, or None when none is found within the limit."""
    return search(task, state, goal, goal_neg, max_expansions, relaxation)[0]


def search(
    task: Task,
    state: frozenset[int],
    goal: frozenset[int] | None = None,
    goal_neg: frozenset[int] | None = None,
    max_expansions: int = 20000,
    relaxation: Relaxation | None = None,
) -> tuple[list[GroundAction] | None, bool]:
    """(plan or None, whether the search ran out of states rather than of expansions). A None plan with
    True means the goal is unreachable; with False, that the limit was hit."""
    goal = task.goal_ids if goal is None else goal
    goal_neg = frozenset() if goal_neg is None else goal_neg
    rel = relaxation or Relaxation(task.action_list)
    actions = rel.actions
    tie = itertools.count()
    parents: dict[frozenset[int], tuple[frozenset[int] | None, int]] = {state: (None, -1)}
    queue: list[tuple[float, int, int, int, frozenset[int]]] = [(0, 0, 0, next(tie), state)]
    expansions = 0
    while queue and expansions < max_expansions:
        _, _, g, _, current = heapq.heappop(queue)
        if task.goal_met(current, goal, goal_neg):
            return shorten(task, state, _trace(parents, current, actions), goal, goal_neg), True
        h, helpful = rel.evaluate(current, goal)
        expansions += 1
        if h == INFINITY:
            continue
        preferred = set(helpful)
        for index, ga in enumerate(actions):
            if not (ga.pos <= current and not (ga.neg & current)):
                continue
            child = task.apply(ga, current)
            if child in parents:
                continue
            parents[child] = (current, index)
            heapq.heappush(
                queue, (g + 1 + WEIGHT * h, 0 if index in preferred else 1, g + 1, next(tie), child)
            )
    return None, not queue


def _trace(parents, state, actions) -> list[GroundAction]:
    out: list[GroundAction] = []
    while True:
        parent, index = parents[state]
        if parent is None:
            return out[::-1]
        out.append(actions[index])
        state = parent


def valid(task: Task, state: frozenset[int], steps: list[GroundAction], goal, goal_neg) -> bool:
    for ga in steps:
        if not task.applicable(ga, state):
            return False
        state = task.apply(ga, state)
    return task.goal_met(state, goal, goal_neg)


def shorten(task: Task, state, steps: list[GroundAction], goal, goal_neg) -> list[GroundAction]:
    """Drop single actions, and then pairs, whose removal keeps the plan valid."""
    for width in (1, 2):
        i = 0
        while i + width <= len(steps):
            candidate = steps[:i] + steps[i + width :]
            if valid(task, state, candidate, goal, goal_neg):
                steps = candidate
            else:
                i += 1
    return steps
