"""A first plan by greedy best-first search with the FF heuristic, over the planner's ground task.

The anytime search needs a first plan fast to shorten; on big tasks clingo may find none at the horizons
it tries. The ground task (restore.GroundTask) is a relaxation of the rules, so the search runs only on
tasks where it is exact about effects (`exact`), and the planner checks every plan it finds against the
rules before it uses it. The search is lazy (a state inherits its parent's estimate until expanded) and
tries the helpful actions of the parent's relaxed plan first; ties break by insertion order, and it stops
after a number of expansions and of steps of work, never after a time, so the same task gives the same
plan. Each plan found is shortened by dropping steps it does without (as envs/reference_planner.py), and
weighted A* searches then look for shorter ones while the work limit lasts (the first plan of a greedy
search takes detours; the anytime search is left less to shorten).
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Iterable, Sequence

from nesyc_cli.planning.restore import GroundTask

MAX_EXPANSIONS = 20_000  # of each search
MAX_WORK = 2.5e6  # actions and fluents visited by the heuristic and the successors, in all (about 1 s here)
# greedy first, then weighted A* for shorter plans: on issue #17's table (plan lengths) sokoban 51 -> 43,
# blocks 10 26 -> 20, blocks 12 32 -> 28, gripper prob03 29 -> 23, miconic 20 -> 17, within 0.6-1.1 CPU s
WEIGHTS = (0, 3, 2, 1)
_UNREACHABLE = -1


def exact(task: GroundTask) -> bool:
    """Whether the task's needs are all the preconditions and its sure effects all the effects: no fluent
    is needed false (a negative precondition, which the task does not give per action, or a condition of
    an effect), and every add and delete of every action is sure (a delete that the action also surely
    adds is no delete: the add wins, as in PDDL). Measured: household's negative preconditions made the
    search's plans fail the rules (8 steps where the shortest has 11)."""
    if task.needed_false:
        return False
    for a in task.actions:
        adds = set(task.adds.get(a, ()))
        if adds != set(task.sure_adds.get(a, ())):
            return False
        if set(task.deletes.get(a, ())) - adds != set(task.sure_deletes.get(a, ())):
            return False
    return True


class _Task:
    """The ground task over fluent numbers: preconditions, adds and deletes per action."""

    def __init__(self, task: GroundTask, goal: Iterable[str]):
        self.names = list(task.actions)
        ids: dict[str, int] = {}

        def number(fluents: Iterable[str]) -> frozenset[int]:
            return frozenset(ids.setdefault(f, len(ids)) for f in fluents)

        self.init = number(sorted(task.init))
        self.goal = number(sorted(goal))
        self.pre = [number(task.needs.get(a, ())) for a in self.names]
        self.add = [number(task.sure_adds.get(a, ())) for a in self.names]
        self.delete = [number(task.sure_deletes.get(a, ())) for a in self.names]
        self.by_pre: list[list[int]] = [[] for _ in ids]
        for i, pre in enumerate(self.pre):
            for f in pre:
                self.by_pre[f].append(i)
        self.no_pre = [i for i, pre in enumerate(self.pre) if not pre]
        # successors: each action under its precondition fewest actions share
        self.first: list[list[int]] = [[] for _ in ids]
        for i, pre in enumerate(self.pre):
            if pre:
                self.first[min(pre, key=lambda f: (len(self.by_pre[f]), f))].append(i)
        self.work = 0

    def applicable(self, state: frozenset[int]) -> list[int]:
        found = [i for f in state for i in self.first[f] if self.pre[i] <= state] + self.no_pre
        self.work += len(found) + len(state)
        return sorted(found)

    def relaxed_plan(self, state: frozenset[int]) -> tuple[int, list[int]]:
        """The FF estimate (the length of a relaxed plan) and its helpful actions (those applicable in
        `state`); _UNREACHABLE when the relaxation reaches no goal."""
        missing = set(self.goal - state)
        if not missing:
            return 0, []
        level = dict.fromkeys(state, 0)
        supporter: dict[int, int] = {}
        counts = [len(pre) for pre in self.pre]
        frontier, ready, depth = sorted(state), list(self.no_pre), 0
        while missing:
            for f in frontier:
                self.work += len(self.by_pre[f])
                for i in self.by_pre[f]:
                    counts[i] -= 1
                    if counts[i] == 0:
                        ready.append(i)
            if not ready:
                return _UNREACHABLE, []
            depth, frontier = depth + 1, []
            for i in ready:
                for f in sorted(self.add[i]):
                    if f not in level:
                        level[f], supporter[f] = depth, i
                        frontier.append(f)
                        missing.discard(f)
            ready = []
        return self._extract(level, supporter)

    def _extract(self, level: dict[int, int], supporter: dict[int, int]) -> tuple[int, list[int]]:
        chosen: set[int] = set()
        agenda = sorted((g for g in self.goal if level[g] > 0), key=lambda f: (-level[f], f))
        seen = set(agenda)
        while agenda:
            i = supporter[agenda.pop()]
            if i in chosen:
                continue
            chosen.add(i)
            for p in sorted(self.pre[i]):
                if level[p] > 0 and p not in seen:
                    seen.add(p)
                    agenda.append(p)
        return len(chosen), sorted(i for i in chosen if all(level[p] == 0 for p in self.pre[i]))

    def apply(self, i: int, state: frozenset[int]) -> frozenset[int]:
        return (state - self.delete[i]) | self.add[i]

    def reaches(self, steps: Sequence[int]) -> bool:
        """Whether `steps` apply one after another from the init and end in a goal state."""
        state = self.init
        for i in steps:
            if not self.pre[i] <= state:
                return False
            state = self.apply(i, state)
        return self.goal <= state

    def shorten(self, steps: list[int]) -> list[int]:
        """Drop single steps, then pairs of neighbours, whose removal keeps the plan a plan (greedy plans
        take detours)."""
        for width in (1, 2):
            i = 0
            while i + width <= len(steps):
                candidate = steps[:i] + steps[i + width :]
                if self.reaches(candidate):
                    steps = candidate
                else:
                    i += 1
        return steps


def plan(
    task: GroundTask,
    goal: Sequence[str],
    max_expansions: int = MAX_EXPANSIONS,
    max_work: float = MAX_WORK,
    weights: Sequence[int] = WEIGHTS,
) -> list[str] | None:
    """A plan (action atoms) from the task's init to a state with every `goal` fluent: greedy best-first
    search with FF (weight 0), then weighted A* searches (f = g + weight * h) for shorter ones while the
    work lasts; None when none is found within the limits (or the goal is unreachable). Only the actions'
    needs count as preconditions, so the caller checks the plan against the rules."""
    t = _Task(task, goal)
    best: list[int] | None = None
    for weight in weights:
        if t.work >= max_work:
            break
        found = _search(t, weight, max_expansions, max_work, len(best) if best is not None else None)
        best = best if found is None else t.shorten(found)
    return None if best is None else [t.names[i] for i in best]


def _search(
    t: _Task, weight: int, max_expansions: int, max_work: float, bound: int | None
) -> list[int] | None:
    """One best-first search (greedy with weight 0) for a plan shorter than `bound`."""
    tie = itertools.count()
    parents: dict[frozenset[int], tuple[frozenset[int] | None, int]] = {t.init: (None, -1)}
    queue: list[tuple[int, int, int, int, frozenset[int]]] = [(0, 0, next(tie), 0, t.init)]
    expansions = 0
    while queue and expansions < max_expansions and t.work < max_work:
        _, _, _, g, state = heapq.heappop(queue)
        if t.goal <= state:
            return _trace(parents, state)
        h, helpful = t.relaxed_plan(state)
        expansions += 1
        if h == _UNREACHABLE or (bound is not None and g + 1 >= bound):  # FF may overestimate
            continue
        preferred = set(helpful)
        for i in t.applicable(state):
            child = t.apply(i, state)
            if child not in parents:
                parents[child] = (state, i)
                f = g + 1 + weight * h if weight else h
                heapq.heappush(queue, (f, 0 if i in preferred else 1, next(tie), g + 1, child))
    return None


def _trace(
    parents: dict[frozenset[int], tuple[frozenset[int] | None, int]], state: frozenset[int]
) -> list[int]:
    out: list[int] = []
    parent, i = parents[state]
    while parent is not None:
        out.append(i)
        state = parent
        parent, i = parents[state]
    return out[::-1]


def holds(solver, base: str, step: str, check: str, actions: Sequence[str], timeout: float | None) -> bool:
    """Whether the plan `actions` reaches the goal under the rules: one solve of `solver` (an empty
    asp.Solver) over `base` and `step` (the planner's parts, step parameter t, which may take any of the
    plan's actions) with every step's action fixed, and the goal `check`ed at the end; False when the
    solve runs out of time."""
    solver.add(base, "base", origin="<forward plan>")
    solver.add(check, "check", ["t"], origin="<forward plan>")
    solver.add(step, "step", ["t"], origin="<forward plan>")
    fixed = "".join(f":- not action({a},{t}).\n" for t, a in enumerate(actions))
    solver.add(fixed, "fixed", origin="<forward plan>")
    parts = [("base", []), ("check", [0])]
    parts += [(name, [t]) for t in range(1, len(actions) + 1) for name in ("step", "check")]
    solver.ground([*parts, ("fixed", [])], origin="<forward plan>")
    solver.set_external(f"query({len(actions)})", True)
    outcome = solver.solve(models=1, timeout=timeout)
    return bool(outcome.satisfiable) and not outcome.timed_out
