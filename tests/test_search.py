"""The precondition search over its candidates × examples matrix chooses what a plain loop over the
candidates chooses: the reference below scores one candidate at a time, as the search did before."""

import math
import random

import numpy as np
import pytest

from nesyc_cli.formats.records import Example
from nesyc_cli.induction.lifting import Unit
from nesyc_cli.induction.pool import Candidate
from nesyc_cli.induction.search import (
    EPSILON,
    Objective,
    SearchSettings,
    _kind,
    _sort_text,
    fisher_p,
    rule_set_value,
    select,
)
from nesyc_cli.logic.rules import Literal, holds
from nesyc_cli.logic.terms import Term


def _reference(units, objective, members, settings, start):
    labels = objective.labels
    pool = [u for u in units if (u.covers & members & ~labels).any()]
    impure = [u for u in pool if (u.covers & members & labels).any()]
    impure.sort(key=lambda u: (-int((u.covers & members & ~labels).sum()), u.body))
    impure = impure[: settings.max_pair_pool]
    for i, a in enumerate(impure):
        for b in impure[i + 1 :]:
            both = a.covers & b.covers
            fewer = (both & members & labels).sum() < min(
                (a.covers & members & labels).sum(), (b.covers & members & labels).sum()
            )
            if (both & members & ~labels).any() and fewer:
                pool.append(Candidate(a.body + b.body, both, parts=(a, b)))
    kinds = [_kind(c) for c in pool]
    tests = {k: kinds.count(k) for k in set(kinds)}

    def significant(c, unexplained, new):
        if (new & ~labels & objective.memory).any():
            return True
        fired, failures = c.covers & unexplained, unexplained & ~labels
        level = settings.significance / math.sqrt(max(tests.get(_kind(c), 1), 1))
        n, total = int(failures.sum()), int(unexplained.sum())
        if _kind(c) == "fluent" and fisher_p(n, n, n, total) > level:
            return True
        return fisher_p(int((fired & failures).sum()), int(fired.sum()), n, total) <= level

    def needs_both(c, unexplained):
        inside = c.covers & unexplained
        for part in c.parts:
            extra = part.covers & unexplained & ~c.covers
            union = inside | extra
            p = fisher_p(
                int((extra & labels).sum()), int(extra.sum()), int((union & labels).sum()), int(union.sum())
            )
            if p > settings.significance:
                return False
        return True

    def greedy(pool, chosen):
        blocked = np.zeros_like(members)
        for rule in chosen:
            blocked |= rule.covers & members
        while True:
            best, best_key = None, None
            for c in pool:
                new = c.covers & members & ~blocked
                hits = int((new & ~labels).sum())
                fresh = members & ~blocked & ~labels & objective.memory
                fired = int(new.sum())
                # explains every fresh failure and blocks no success M saw: T's successes are old news
                if fresh.any() and not (fresh & ~new).any() and not (new & labels & objective.memory).any():
                    fired -= int((new & labels & ~objective.memory).sum())
                if hits < settings.min_support + (len(c.body) > 1) or hits < settings.min_purity * fired:
                    continue
                gain = objective.gain(new)
                if gain <= EPSILON or not significant(c, members & ~blocked, new):
                    continue
                if c.parts and not needs_both(c, members & ~blocked):
                    continue
                key = (
                    round(gain, 12),
                    -c.size,
                    -sum(u.existentials for u in c.body),
                    int((c.covers & members & ~labels).sum()),
                    _sort_text(c),
                )
                if best_key is None or key > best_key:
                    best, best_key = c, key
            if best is None:
                break
            chosen.append(best)
            blocked |= best.covers & members
        kept = list(chosen)
        for rule in reversed(chosen):
            others = np.zeros_like(members)
            for other in kept:
                if other is not rule:
                    others |= other.covers & members
            gain = objective.gain(rule.covers & members & ~others)
            if gain < -EPSILON if rule.old else gain <= EPSILON:
                kept.remove(rule)
        return kept

    best = greedy(pool, list(start))
    value = rule_set_value(best, objective, members)
    for _ in range(3):
        improved = False
        for rule in list(best):
            # a rule carried over is replaced only when it blocks a success, and then from the start too
            if rule.old and not (rule.covers & members & labels).any():
                continue
            rest = [c for c in pool if not np.array_equal(c.covers & members, rule.covers & members)]
            kept = [s for s in start if s is not rule]
            alternative = greedy(rest, list(kept))
            if rule_set_value(alternative, objective, members) > value:
                best, value, pool, start, improved = (
                    alternative,
                    rule_set_value(alternative, objective, members),
                    rest,
                    kept,
                    True,
                )
                break
        if not improved:
            break
    return best


def _units(rng, n):
    """Fluent, static and existential literals over O: the search's three kinds of single units."""
    out = []
    for i in range(n):
        shape = rng.randrange(3)
        if shape == 0:
            out.append(Unit.of([holds(Term(f"f{i}", (Term("O"),)), negated=rng.random() < 0.5)]))
        elif shape == 1:
            out.append(Unit.of([Literal(Term(f"s{i}", (Term("O"),)), rng.random() < 0.5)]))
        else:
            out.append(Unit.of([holds(Term(f"at{i}", (Term("O"), Term("Y1"))))], 1))
    return out


def _problem(seed):
    rng = random.Random(seed)
    n = rng.randrange(20, 120)
    examples = [
        Example(
            id=f"e{i}",
            label=int(rng.random() < 0.45),
            action="a(o)",
            state=[],
            statics=[],
            source="M" if rng.random() < 0.1 else "T",
            weight=rng.choice([1.0, 1.0, 0.3, 1 / 3, 0.7]),  # weights whose sums round differently by order
        )
        for i in range(n)
    ]
    members = np.array([rng.random() < 0.8 for _ in range(n)])
    objective = Objective(examples, 0.5, 0.5, [list(np.flatnonzero(members)), list(np.flatnonzero(~members))])
    patterns = [np.array([rng.random() < 0.3 for _ in range(n)]) for _ in range(6)]
    labels = objective.labels
    candidates = []
    for unit in _units(rng, rng.randrange(5, 40)):
        kind = rng.random()
        if kind < 0.3:  # shared coverage: ties that only the tie-breaks decide
            covers = rng.choice(patterns).copy()
        elif kind < 0.6:  # a nearly pure rule
            covers = ~labels & np.array([rng.random() < 0.5 for _ in range(n)])
            covers |= labels & np.array([rng.random() < 0.05 for _ in range(n)])
        else:
            covers = np.array([rng.random() < rng.random() for _ in range(n)])
        candidates.append(Candidate((unit,), covers))
    start = [Candidate(c.body, c.covers, old=True) for c in candidates[:1]] if rng.random() < 0.3 else []
    settings = SearchSettings(
        min_support=rng.choice([1, 2]),
        significance=rng.choice([0.05, 0.5]),
        max_pair_pool=rng.choice([5, 400]),
    )
    return candidates, objective, members, settings, start


@pytest.mark.parametrize("seed", range(60))
def test_the_matrix_search_chooses_what_the_candidate_loop_chooses(seed):
    units, objective, members, settings, start = _problem(seed)
    expected = [c.body for c in _reference(units, objective, members, settings, start)]
    assert [c.body for c in select(units, objective, members, settings, start)] == expected


def test_the_problems_exercise_the_search():
    """Most problems choose something, some a conjunction, and some tie on gain: the comparison means something."""
    chosen = [select(*_problem(seed)) for seed in range(60)]
    assert sum(bool(c) for c in chosen) >= 40
    assert any(len(rule.body) > 1 for rules in chosen for rule in rules)
    assert sum(len(rules) for rules in chosen) >= 100
