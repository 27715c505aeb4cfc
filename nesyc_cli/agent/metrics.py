"""Episode metrics shared by the agent and the benchmarks (paper §4.1: SR, GC, Step)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence, Set


def goal_conditions(goal: Iterable[str], facts: Iterable[str]) -> tuple[int, int]:
    """(met, total): how many goal atoms hold among `facts`."""
    goal, facts = list(dict.fromkeys(goal)), set(facts)
    return sum(g in facts for g in goal), len(goal)


def step_match(actions: Sequence[str], reference: Sequence[str], searching: Set[int] = frozenset()) -> float:
    """Share of the reference plan that the action sequence matches from the start.

    Under partial observability the agent must search where the omniscient reference never does: a
    search step (its index in `searching`) that is not the reference's next action is passed over,
    not a deviation; one that is (going where the thing is) counts as matched."""
    if not reference:
        return 1.0
    matched = 0
    for index, done in enumerate(actions):
        if matched == len(reference):
            break
        if done == reference[matched]:
            matched += 1
        elif index not in searching:
            break
    return matched / len(reference)
