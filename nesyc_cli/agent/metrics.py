"""Episode metrics shared by the agent and the benchmarks (paper §4.1: SR, GC, Step)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence


def goal_conditions(goal: Iterable[str], facts: Iterable[str]) -> tuple[int, int]:
    """(met, total): how many goal atoms hold among `facts`."""
    goal, facts = list(dict.fromkeys(goal)), set(facts)
    return sum(g in facts for g in goal), len(goal)


def step_match(actions: Sequence[str], reference: Sequence[str]) -> float:
    """Share of the reference plan that the action sequence matches from the start."""
    if not reference:
        return 1.0
    matched = 0
    for done, expected in zip(actions, reference, strict=False):
        if done != expected:
            break
        matched += 1
    return matched / len(reference)
